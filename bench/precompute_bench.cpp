// The whole precomputation of the Foundation stages: distances, frame placement (farthest point + Lloyd with
// its default cap) and Voronoi weights with fitted gradients, on cubes of n³ inside voxels with F frames.
// Two cubes: homogeneous, and halves differing in E by 100 (the compliance metric then has real work to do).
//
//   build/bench/precompute_bench --benchmark_out=precompute.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <chrono>

#include "framesim/core/log.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"

namespace {

framesim::material::MaterialImage cube(int n, double soft_E, double stiff_E) {
  framesim::geometry::VoxelGrid grid;
  grid.dims = {n, n, n};
  grid.spacing = Eigen::Vector3d::Constant(1.0 / n);
  auto m = framesim::material::MaterialImage::empty(grid);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const auto u = static_cast<std::size_t>(v);
    const bool soft = grid.coords(v).x() < n / 2;
    m.inside[u] = 1;
    m.youngs_modulus[u] = soft ? soft_E : stiff_E;
    m.poisson_ratio[u] = 0.3;
    m.density[u] = 1000.0;
    m.label[u] = soft ? 0 : 1;
  }
  return m;
}

void precompute(benchmark::State& state, double soft_E, double stiff_E) {
  framesim::logger().set_level(spdlog::level::warn);
  const int n = static_cast<int>(state.range(0));
  const int frames = static_cast<int>(state.range(1));
  const auto material = cube(n, soft_E, stiff_E);
  framesim::placement::PlacementOptions placement;
  placement.count = frames;
  double placement_s = 0.0, weights_s = 0.0;
  int lloyd = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto placed = framesim::placement::place_frames(material, {}, placement);
    const auto t1 = std::chrono::steady_clock::now();
    const auto sf = framesim::shape_functions::build_shape_functions(material, placed.frames, {});
    const auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(sf.weights.data());
    placement_s += std::chrono::duration<double>(t1 - t0).count();
    weights_s += std::chrono::duration<double>(t2 - t1).count();
    lloyd = placed.lloyd_iterations;
  }
  const auto iterations = static_cast<double>(state.iterations());
  state.counters["voxels"] = static_cast<double>(material.grid.voxel_count());
  state.counters["placement_s"] = placement_s / iterations;
  state.counters["weights_s"] = weights_s / iterations;
  state.counters["lloyd_iterations"] = lloyd;
}

// Halves with E = 1e4 and 1e6 Pa: the compliance metric puts most frames in the soft half, and the frames
// bordering the stiff half reach all of it (it is "short"), the costly case for the weights.
void BM_PrecomputeTwoStiffness(benchmark::State& state) {
  precompute(state, 1e4, 1e6);
}
// Homogeneous cube: cells of equal size, supports of about twice a cell radius.
void BM_PrecomputeHomogeneous(benchmark::State& state) {
  precompute(state, 1e4, 1e4);
}

BENCHMARK(BM_PrecomputeHomogeneous)
    ->ArgsProduct({{32, 64, 128}, {10, 50, 200}})
    ->ArgNames({"n", "frames"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

BENCHMARK(BM_PrecomputeTwoStiffness)
    ->ArgsProduct({{32, 64, 128}, {10, 50, 200}})
    ->ArgNames({"n", "frames"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

} // namespace

BENCHMARK_MAIN();

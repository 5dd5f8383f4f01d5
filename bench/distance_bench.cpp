/// Micro-benchmarks of the distance stage: one full propagation over an n³ block, Dijkstra and fast marching,
/// Euclidean and compliance (two-material) slowness; and frame placement (farthest point + Lloyd).
#include <benchmark/benchmark.h>

#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"
#include "framesim/placement/frame_placement.hpp"

namespace {

using namespace framesim;

/// An n³ block of unit-size voxels; the half x >= n/2 is 100 times softer.
material::MaterialImage block(int n) {
  geometry::VoxelGrid grid;
  grid.dims = Eigen::Vector3i::Constant(n);
  grid.spacing = Eigen::Vector3d::Constant(1.0 / n);
  material::MaterialImage m = material::MaterialImage::empty(grid);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    m.inside[static_cast<std::size_t>(v)] = 1;
    m.youngs_modulus[static_cast<std::size_t>(v)] = grid.coords(v).x() < n / 2 ? 1e6 : 1e4;
  }
  return m;
}

void propagation(benchmark::State& state, distance::Method method, distance::Metric metric) {
  const int n = static_cast<int>(state.range(0));
  const material::MaterialImage m = block(n);
  const distance::Slowness s = distance::slowness(m, metric);
  distance::Propagator propagator(m.grid, s.values, method);
  const distance::Seed seed{m.grid.index({n / 3, n / 2, n / 2}), 0.0, 0};
  for (auto _ : state) {
    propagator.run(std::span(&seed, 1));
    benchmark::DoNotOptimize(propagator.distances().data());
  }
  state.counters["voxels/s"] =
      benchmark::Counter(static_cast<double>(m.grid.voxel_count()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_dijkstra_euclidean(benchmark::State& state) {
  propagation(state, distance::Method::DIJKSTRA, distance::Metric::EUCLIDEAN);
}
void BM_dijkstra_compliance(benchmark::State& state) {
  propagation(state, distance::Method::DIJKSTRA, distance::Metric::COMPLIANCE);
}
void BM_fast_marching_euclidean(benchmark::State& state) {
  propagation(state, distance::Method::FAST_MARCHING, distance::Metric::EUCLIDEAN);
}
void BM_fast_marching_compliance(benchmark::State& state) {
  propagation(state, distance::Method::FAST_MARCHING, distance::Metric::COMPLIANCE);
}

/// place_frames on an n³ two-material block with `frames` automatic frames and the default Lloyd cap.
void BM_place_frames(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const material::MaterialImage m = block(n);
  placement::PlacementOptions options;
  options.count = static_cast<int>(state.range(1));
  int iterations = 0;
  for (auto _ : state) {
    const placement::FramePlacement placement = placement::place_frames(m, {}, options);
    iterations = placement.lloyd_iterations;
    benchmark::DoNotOptimize(placement.frames.data());
  }
  state.counters["lloyd_iterations"] = iterations;
}

BENCHMARK(BM_dijkstra_euclidean)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_dijkstra_compliance)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_fast_marching_euclidean)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_fast_marching_compliance)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_place_frames)->Args({64, 50})->Args({128, 200})->Unit(benchmark::kMillisecond)->Iterations(1);

} // namespace

BENCHMARK_MAIN();

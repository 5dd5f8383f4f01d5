// The integration-point stage on a 64³ block with 50 frames (placement + Voronoi weights done once, untimed):
// VOXEL, REGION and ELASTON with 500 / 2000 samples beyond the REGION count.
//
//   build/bench/quadrature_bench --benchmark_out=quadrature.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include "framesim/core/log.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"

namespace {

struct Setup {
  framesim::material::MaterialImage material;
  framesim::shape_functions::ShapeFunctions sf;
  int regions = 0;
};

const Setup& setup() {
  static const Setup s = [] {
    framesim::logger().set_level(spdlog::level::warn);
    constexpr int n = 64;
    Setup out;
    framesim::geometry::VoxelGrid grid;
    grid.dims = {n, n, n};
    grid.spacing = Eigen::Vector3d::Constant(1.0 / n);
    out.material = framesim::material::MaterialImage::empty(grid);
    for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
      const auto u = static_cast<std::size_t>(v);
      const bool soft = grid.coords(v).x() < n / 2;
      out.material.inside[u] = 1;
      out.material.youngs_modulus[u] = soft ? 1e4 : 1e6;
      out.material.poisson_ratio[u] = 0.3;
      out.material.density[u] = 1000.0;
      out.material.label[u] = soft ? 0 : 1;
    }
    framesim::placement::PlacementOptions placement;
    placement.count = 50;
    const auto placed = framesim::placement::place_frames(out.material, {}, placement);
    framesim::shape_functions::ShapeFunctionOptions options;
    options.hessians = true;
    out.sf = framesim::shape_functions::build_shape_functions(out.material, placed.frames, options);
    framesim::quadrature::SampleOptions region;
    region.mode = framesim::quadrature::SampleMode::REGION;
    out.regions = framesim::quadrature::build_samples(out.material, out.sf, region).region_count;
    return out;
  }();
  return s;
}

void run(benchmark::State& state, framesim::quadrature::SampleOptions options) {
  const Setup& s = setup();
  if (options.mode == framesim::quadrature::SampleMode::ELASTON)
    options.target_count = s.regions + static_cast<int>(state.range(0));
  framesim::quadrature::Samples samples;
  for (auto _ : state) {
    samples = framesim::quadrature::build_samples(s.material, s.sf, options);
    benchmark::DoNotOptimize(samples.samples.data());
  }
  state.counters["voxels"] = static_cast<double>(s.material.inside_count());
  state.counters["samples"] = static_cast<double>(samples.size());
  state.counters["regions"] = samples.region_count;
  state.counters["max_fit_error"] = samples.max_fit_error();
}

void BM_SamplesVoxel(benchmark::State& state) {
  framesim::quadrature::SampleOptions o;
  o.mode = framesim::quadrature::SampleMode::VOXEL;
  run(state, o);
}
void BM_SamplesRegion(benchmark::State& state) {
  framesim::quadrature::SampleOptions o;
  o.mode = framesim::quadrature::SampleMode::REGION;
  run(state, o);
}
void BM_SamplesElaston(benchmark::State& state) {
  framesim::quadrature::SampleOptions o;
  o.mode = framesim::quadrature::SampleMode::ELASTON;
  run(state, o);
}

BENCHMARK(BM_SamplesVoxel)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SamplesRegion)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SamplesElaston)->Arg(500)->Arg(2000)->ArgName("extra")->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();

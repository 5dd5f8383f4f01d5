// One implicit Euler Newton iteration (corotational law, consistent mass): assemble the gradient and the Hessian
// of the total energy, factorise (symbolic analysis cached) and solve. Scenes of growing size show that the cost
// is linear in the number of samples: 10 frames / 200 samples, 50 frames / 1,000 samples, 100 frames / 2,000,
// affine frames and quadratic frames (the scene default).
// The scene is a soft beam 1 × 0.2 × 0.2 m (voxel 1 cm, 20,000 voxels) clamped at one end, under gravity;
// samples are elastons with the target count. The state is a deformed one (a few Newton steps into a swing).
//
//   build/bench/implicit_step_bench --benchmark_out=implicit_step.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <array>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "framesim/core/log.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/solve/linear_solver.hpp"

namespace {

struct Model {
  framesim::scenefile::Scene scene;
  framesim::model::Precomputation pre;
  std::unique_ptr<framesim::simulation::Simulation> sim;
};

/// `quadratic`: 0 = affine frames (12 DOFs), 1 = quadratic frames (30 DOFs, the scene default).
Model& model(int frames, int samples, int quadratic) {
  static std::map<std::array<int, 3>, std::unique_ptr<Model>> cache;
  auto& slot = cache[{frames, samples, quadratic}];
  if (!slot) {
    framesim::logger().set_level(spdlog::level::warn);
    nlohmann::json doc = nlohmann::json::parse(R"({
      "grid": {"voxel_size": 0.01, "bounds": {"min": [0, 0, 0], "max": [1.0, 0.2, 0.2]}},
      "materials": [{"name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000}],
      "shapes": [{"type": "box", "min": [0, 0, 0], "max": [1.0, 0.2, 0.2], "material": "gel"}],
      "elasticity": {"law": "corotational", "relaxation": false},
      "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.01, 0.2, 0.2]}}],
      "loads": [{"type": "gravity", "acceleration": [0, 0, -9.81]}],
      "analysis": {"type": "dynamic", "steps": 1, "time_step": 0.01}
    })");
    doc["frames"] = {{"count", frames - 1}};
    doc["samples"] = {{"mode", "elaston"}, {"target", samples}};
    doc["model"] = {{"frame_type", quadratic != 0 ? "quadratic" : "affine"}};
    slot = std::make_unique<Model>();
    slot->scene = framesim::scenefile::parse_scene(doc.dump(), "implicit_step_bench.json");
    slot->pre = framesim::pipeline::precompute(slot->scene);
    slot->sim = std::make_unique<framesim::simulation::Simulation>(slot->scene, slot->pre);
    for (int s = 0; s < 3; ++s)
      (void)slot->sim->step(); // a deformed, moving state
  }
  return *slot;
}

void BM_ImplicitNewtonIteration(benchmark::State& state) {
  Model& m =
      model(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  const framesim::energy::TotalEnergy& total = m.sim->total_energy();
  const Eigen::VectorXd q = m.sim->q();
  framesim::solve::LinearSolver solver;
  Eigen::VectorXd dq;
  for (auto _ : state) {
    const Eigen::VectorXd g = total.gradient(q);
    const Eigen::SparseMatrix<double> H = total.hessian(q);
    // Fixed DOFs: a unit diagonal keeps the full system definite without changing its pattern per iteration.
    Eigen::SparseMatrix<double> A = H;
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      if (m.sim->fixed_dofs()[static_cast<std::size_t>(i)] != 0)
        A.coeffRef(i, i) += 1.0;
    if (!solver.factorize(A) || !solver.solve(-g, dq))
      state.SkipWithError("factorisation failed");
    benchmark::DoNotOptimize(dq.data());
  }
  state.counters["frames"] = static_cast<double>(m.sim->model().rest_positions().size());
  state.counters["samples"] = static_cast<double>(m.sim->model().samples().size());
  state.counters["integration_points"] = static_cast<double>(m.sim->sample_elastic().map().point_count());
  state.counters["dofs"] = static_cast<double>(q.size());
  state.counters["seconds_per_sample"] =
      benchmark::Counter(static_cast<double>(m.sim->model().samples().size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ImplicitNewtonIteration)
    ->ArgNames({"frames", "samples", "quadratic"})
    ->Args({10, 200, 0})
    ->Args({50, 1000, 0})
    ->Args({100, 2000, 0})
    ->Args({10, 200, 1})
    ->Args({50, 1000, 1})
    ->Unit(benchmark::kMillisecond);

/// A whole implicit Euler step (Newton to convergence, typically 2–4 iterations) through Simulation::step().
void BM_ImplicitStep(benchmark::State& state) {
  Model& m =
      model(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  int iterations = 0;
  for (auto _ : state) {
    const auto report = m.sim->step();
    if (!report.ok())
      state.SkipWithError("step failed");
    iterations += report.solve.iterations;
  }
  state.counters["newton_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ImplicitStep)
    ->ArgNames({"frames", "samples", "quadratic"})
    ->Args({10, 200, 0})
    ->Args({50, 1000, 0})
    ->Args({10, 200, 1})
    ->Args({50, 1000, 1})
    ->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();

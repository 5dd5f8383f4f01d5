// The scenes of the step-rate target table (docs/performance.md), each at the thread count the target names:
//
//   scene                         law                 what                               target
//   10 frames, 200 samples        corotational        implicit Euler step, 1 iteration   >= 2,000 steps/s, 1 thread
//   10 frames, 200 samples        corotational        step converged to 1e-6 relative    >= 500 steps/s, 1 thread
//   100 frames, 2,000 samples     corotational        1 Newton iteration                 >= 150 steps/s, 1 thread
//   1,000 frames, 20,000 samples  stable Neo-Hookean  1 Newton iteration                 >= 10 steps/s, 2 threads
//   128³ voxels, 100 frames       -                   all precomputation                 <= 20 s, 2 threads
//
// plus the same scenes on the other thread count (the 2-vs-1 speed-up). Samples are elastons (the default
// moment cubature: up to 6 integration points each); the `one_point` variants integrate each elaston at its
// centre only, the cost model of the original implementation. A soft gel beam clamped at one end under gravity, voxel
// size chosen so that the samples have voxels to spare; states are a few steps into the swing.
//
//   build/bench/step_targets_bench --benchmark_out=targets.json --benchmark_out_format=json
//   build/bench/step_targets_bench --benchmark_filter=small     # only the 10- and 100-frame scenes
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "framesim/core/log.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/solve/blas_threads.hpp"
#include "framesim/solve/linear_solver.hpp"

namespace {

using framesim::model::Precomputation;
using framesim::scenefile::Scene;
using framesim::simulation::Simulation;

struct Model {
  Scene scene;
  Precomputation pre;
  std::unique_ptr<Simulation> sim;
  Eigen::VectorXd q, v; ///< the state the benchmarks start from (and return to every SWING steps)
};

/// Steps after which a run returns to the model's start state: about one swing of the beams (h = 0.01 s), so that
/// the runs measure a moving beam, not one that implicit Euler's damping has brought to rest.
constexpr int SWING = 100;

/// The truncated influences of the "truncated" rows (/samples/influence_threshold; docs/derivations/quadrature.md
/// "Truncated influences"): the threshold whose change of the validation suite stayed within its budget
/// (bench/studies/influence_truncation.py, docs/performance.md).
constexpr double TRUNCATION_THRESHOLD = 0.001;

/// A beam `length` × 0.2 × 0.2 m of voxels `voxel`, `frames` frames (affine), `samples` elastons integrated with
/// the moment cubature (`mode` "elaston"; "sample_rotation", with one rotation per elaston under the corotational
/// law; "truncated", with truncated influences) or at their centre ("one_point"), `law`.
nlohmann::json beam(int frames, int samples, const std::string& mode, const std::string& law, double length,
                    double voxel) {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "materials": [{"name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "loads": [{"type": "gravity", "acceleration": [0, 0, -9.81]}],
    "analysis": {"type": "dynamic", "steps": 1, "time_step": 0.01},
    "model": {"frame_type": "affine"}
  })");
  doc["grid"] = {{"voxel_size", voxel}, {"bounds", {{"min", {0, 0, 0}}, {"max", {length, 0.2, 0.2}}}}};
  doc["shapes"] = {{{"type", "box"}, {"min", {0, 0, 0}}, {"max", {length, 0.2, 0.2}}, {"material", "gel"}}};
  doc["boundary_conditions"] = {{{"type", "clamp"}, {"region", {{"min", {0, 0, 0}}, {"max", {voxel, 0.2, 0.2}}}}}};
  // "one_point": elastons integrated at their centre only (the original implementation's cost model).
  // The samples' energy: the step-rate targets are those of the elastons (the relaxed stiffness has its own cost
  // profile, a dense stiffness; docs/design/016-relaxed-stiffness.md).
  // "sample_rotation": the cubature with one rotation per elaston (/elasticity/rotation "sample") instead of the
  // corotational law at every point.
  // "relaxed": the relaxed stiffness corotated by parts, what /elasticity/relaxation "auto" takes for this beam
  // (the validation suite's accurate model; the samples then carry only the mass and the output).
  doc["elasticity"] = {{"law", law},
                       {"moment_integration", mode != "one_point"},
                       {"relaxation", mode == "relaxed"},
                       {"rotation", mode == "sample_rotation" ? "sample" : "point"}};
  doc["frames"] = {{"count", frames - 1}}; // the clamp adds a region frame
  doc["samples"] = {{"mode", "elaston"}, {"target", samples}};
  if (mode == "truncated")
    doc["samples"]["influence_threshold"] = TRUNCATION_THRESHOLD;
  return doc;
}

Model& model(int frames, int samples, const std::string& mode, const std::string& law) {
  static std::map<std::tuple<int, int, std::string, std::string>, std::unique_ptr<Model>> cache;
  auto& slot = cache[{frames, samples, mode, law}];
  if (!slot) {
    framesim::logger().set_level(spdlog::level::warn);
    // About 25 voxels per sample and a 5:1 beam.
    const double length = frames >= 1000 ? 2.0 : 1.0;
    const double voxel = frames >= 1000 || samples > 4000 ? 0.008 : 0.01;
    slot = std::make_unique<Model>();
    slot->scene = framesim::scenefile::parse_scene(beam(frames, samples, mode, law, length, voxel).dump(),
                                                   "step_targets_bench.json");
    slot->pre = framesim::pipeline::precompute(slot->scene);
    slot->sim = std::make_unique<Simulation>(slot->scene, slot->pre);
    for (int s = 0; s < 3; ++s)
      (void)slot->sim->step(); // a deformed, moving state
    slot->q = slot->sim->q();
    slot->v = slot->sim->velocity();
  }
  return *slot;
}

/// One implicit Euler step through Simulation::step() with Newton capped at `iterations` or converged to `tolerance`
/// (relative gradient). A one-iteration step is the real-time mode: the linearly implicit Euler step (Newton
/// starts at q_n, /analysis/start "previous") accepted after its one iteration (/analysis/accept_iteration_cap), so
/// each step starts where the last one ended, as in an interactive run. Every SWING steps the beam is put back to
/// the model's start state (for every row, so that no row measures a beam another row has brought to rest).
/// Minor page faults of the process so far (getrusage): memory the kernel had to map in, e.g. blocks that malloc
/// took from fresh mmap()ed or re-grown heap pages.
long minor_page_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

void run_steps(benchmark::State& state, int frames, int samples, const std::string& mode, const std::string& law,
               int iterations, double tolerance, int fixed_threads = 0, bool hessian_products = true) {
  const int threads = fixed_threads > 0 ? fixed_threads : static_cast<int>(state.range(0));
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  framesim::solve::set_blas_threads(threads); // CHOLMOD's OpenBLAS on as many threads as TBB
  Model& m = model(frames, samples, mode, law);
  Simulation& sim = *m.sim;
  m.scene.simulation.solver.max_iterations = iterations; // Simulation reads the options of its scene
  m.scene.simulation.solver.gradient_tolerance = tolerance;
  m.scene.simulation.analysis.start = iterations == 1 ? framesim::scenefile::AnalysisSpec::Start::PREVIOUS
                                                      : framesim::scenefile::AnalysisSpec::Start::INERTIAL;
  m.scene.simulation.analysis.accept_iteration_cap = iterations == 1;
  m.scene.simulation.solver.hessian_products = hessian_products;
  int newton = 0;
  int steps = 0;
  sim.set_state(m.q, m.v);
  const long faults_before = minor_page_faults();
  const int cg_before = sim.linear_solver().lagged_iterations();
  const int factorisations_before = sim.linear_solver().numeric_factorizations();
  for (auto _ : state) {
    if (++steps % SWING == 0)
      sim.set_state(m.q, m.v);
    const auto report = sim.step();
    newton += report.solve.iterations;
    if (!report.ok())
      state.SkipWithError("step failed");
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["newton_iterations"] =
      benchmark::Counter(static_cast<double>(newton), benchmark::Counter::kAvgIterations);
  // CG iterations on Hessian products (or on the lagged assembled Hessian) and fresh factorisations, per step.
  state.counters["cg_iterations"] = benchmark::Counter(
      static_cast<double>(sim.linear_solver().lagged_iterations() - cg_before), benchmark::Counter::kAvgIterations);
  state.counters["factorisations"] =
      benchmark::Counter(static_cast<double>(sim.linear_solver().numeric_factorizations() - factorisations_before),
                         benchmark::Counter::kAvgIterations);
  state.counters["page_faults"] =
      benchmark::Counter(static_cast<double>(minor_page_faults() - faults_before), benchmark::Counter::kAvgIterations);
  state.counters["frames"] = static_cast<double>(sim.model().rest_positions().size());
  state.counters["samples"] = static_cast<double>(sim.model().samples().size());
  state.counters["integration_points"] = static_cast<double>(sim.sample_elastic().map().point_count());
  const framesim::kinematics::LinearMap& map = sim.sample_elastic().map();
  double influences = 0.0;
  for (std::size_t j = 0; j < map.point_count(); ++j)
    influences += map.influence_count(j);
  state.counters["influences"] = influences / static_cast<double>(std::max<std::size_t>(1, map.point_count()));
  state.counters["threads"] = threads;
}

void BM_small_10f_200s_one_iteration(benchmark::State& state) {
  run_steps(state, 10, 200, "elaston", "corotational", 1, 1e-6);
}
void BM_small_10f_200s_converged(benchmark::State& state) {
  run_steps(state, 10, 200, "elaston", "corotational", 50, 1e-6);
}
void BM_small_10f_200s_one_point_one_iteration(benchmark::State& state) {
  run_steps(state, 10, 200, "one_point", "corotational", 1, 1e-6);
}
void BM_small_100f_2000s_one_iteration(benchmark::State& state) {
  run_steps(state, 100, 2000, "elaston", "corotational", 1, 1e-6);
}
void BM_small_100f_2000s_one_point_one_iteration(benchmark::State& state) {
  run_steps(state, 100, 2000, "one_point", "corotational", 1, 1e-6);
}
void BM_large_1000f_20000s_one_iteration(benchmark::State& state) {
  run_steps(state, 1000, 20000, "elaston", "stable_neo_hookean", 1, 1e-6);
}
void BM_small_10f_200s_sample_rotation_one_iteration(benchmark::State& state) {
  run_steps(state, 10, 200, "sample_rotation", "corotational", 1, 1e-6);
}
void BM_small_10f_200s_sample_rotation_converged(benchmark::State& state) {
  run_steps(state, 10, 200, "sample_rotation", "corotational", 50, 1e-6);
}
void BM_small_100f_2000s_sample_rotation_one_iteration(benchmark::State& state) {
  run_steps(state, 100, 2000, "sample_rotation", "corotational", 1, 1e-6);
}
/// The elaston rows with truncated influences.
void BM_small_10f_200s_truncated_one_iteration(benchmark::State& state) {
  run_steps(state, 10, 200, "truncated", "corotational", 1, 1e-6);
}
void BM_small_100f_2000s_truncated_one_iteration(benchmark::State& state) {
  run_steps(state, 100, 2000, "truncated", "corotational", 1, 1e-6);
}
void BM_large_1000f_20000s_truncated_one_iteration(benchmark::State& state) {
  run_steps(state, 1000, 20000, "truncated", "stable_neo_hookean", 1, 1e-6);
}
BENCHMARK(BM_small_10f_200s_truncated_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_100f_2000s_truncated_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_large_1000f_20000s_truncated_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// The 10-frame beam with the relaxed stiffness (docs/design/016-relaxed-stiffness.md): its dense 12 parts replace
/// the elastons' energy.
void BM_small_10f_200s_relaxed_one_iteration(benchmark::State& state) {
  run_steps(state, 10, 200, "relaxed", "corotational", 1, 1e-6);
}
void BM_small_10f_200s_relaxed_converged(benchmark::State& state) {
  run_steps(state, 10, 200, "relaxed", "corotational", 50, 1e-6);
}
void BM_small_10f_200s_relaxed_assembled_one_iteration(benchmark::State& state) {
  run_steps(state, 10, 200, "relaxed", "corotational", 1, 1e-6, 0, false);
}
BENCHMARK(BM_small_10f_200s_relaxed_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_10f_200s_relaxed_converged)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_10f_200s_relaxed_assembled_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// The same steps with the Hessian assembled and factorised every Newton iteration (/solver/hessian_products
/// false), the baseline of the matrix-free steps.
void BM_small_10f_200s_assembled_one_iteration(benchmark::State& state) {
  run_steps(state, 10, 200, "elaston", "corotational", 1, 1e-6, 0, false);
}
void BM_small_10f_200s_assembled_converged(benchmark::State& state) {
  run_steps(state, 10, 200, "elaston", "corotational", 50, 1e-6, 0, false);
}
void BM_small_100f_2000s_assembled_one_iteration(benchmark::State& state) {
  run_steps(state, 100, 2000, "elaston", "corotational", 1, 1e-6, 0, false);
}
void BM_large_1000f_20000s_assembled_one_iteration(benchmark::State& state) {
  run_steps(state, 1000, 20000, "elaston", "stable_neo_hookean", 1, 1e-6, 0, false);
}
BENCHMARK(BM_small_10f_200s_assembled_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_10f_200s_assembled_converged)
    ->ArgName("threads")
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_100f_2000s_assembled_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_large_1000f_20000s_assembled_one_iteration)
    ->ArgName("threads")
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_10f_200s_sample_rotation_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_10f_200s_sample_rotation_converged)
    ->ArgName("threads")
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_100f_2000s_sample_rotation_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_10f_200s_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_10f_200s_converged)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_10f_200s_one_point_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_100f_2000s_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_100f_2000s_one_point_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_large_1000f_20000s_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// The viewer's real-time examples as they are (examples/interactive_beam.json: 10 affine frames, 200 elastons, the
/// relaxed stiffness corotated by parts, a stiff ball, one Newton iteration per step; interactive_inclusions.json,
/// the same beam with six stiff balls), stepped from a few steps into the swing and put back there every SWING
/// steps, with the Hessian's products (the default) or assembled.
void example_steps(benchmark::State& state, const char* file, bool hessian_products) {
  const int threads = static_cast<int>(state.range(0));
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  framesim::solve::set_blas_threads(threads);
  static std::map<std::string, std::unique_ptr<Model>> cache;
  auto& slot = cache[file];
  if (!slot) {
    framesim::logger().set_level(spdlog::level::warn);
    slot = std::make_unique<Model>();
    slot->scene = framesim::scenefile::load_scene(std::string(FRAMESIM_EXAMPLES_DIR) + "/" + file);
    slot->pre = framesim::pipeline::precompute(slot->scene);
    slot->sim = std::make_unique<Simulation>(slot->scene, slot->pre);
    for (int s = 0; s < 3; ++s)
      (void)slot->sim->step();
    slot->q = slot->sim->q();
    slot->v = slot->sim->velocity();
  }
  Model& m = *slot;
  m.scene.simulation.solver.hessian_products = hessian_products;
  Simulation& sim = *m.sim;
  sim.set_state(m.q, m.v);
  const int cg_before = sim.linear_solver().lagged_iterations();
  int steps = 0;
  for (auto _ : state) {
    if (++steps % SWING == 0)
      sim.set_state(m.q, m.v);
    if (!sim.step().ok())
      state.SkipWithError("step failed");
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cg_iterations"] = benchmark::Counter(
      static_cast<double>(sim.linear_solver().lagged_iterations() - cg_before), benchmark::Counter::kAvgIterations);
  state.counters["free_dofs"] = static_cast<double>(sim.free_dof_count());
}
void BM_small_example_interactive_beam(benchmark::State& state) {
  example_steps(state, "interactive_beam.json", true);
}
void BM_small_example_interactive_beam_assembled(benchmark::State& state) {
  example_steps(state, "interactive_beam.json", false);
}
void BM_small_example_interactive_inclusions(benchmark::State& state) {
  example_steps(state, "interactive_inclusions.json", true);
}
BENCHMARK(BM_small_example_interactive_inclusions)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_example_interactive_beam)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_example_interactive_beam_assembled)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// Where one Newton iteration's time goes, phase by phase, on the scenes above at 1 thread (TBB and BLAS): the
/// energy, the gradient, the Hessian assembled into its fixed free-DOF pattern, the CHOLMOD factorisation and the
/// solve, each timed on its own at a fresh q (so no phase reuses another's law evaluation), in milliseconds.
void phases(benchmark::State& state, int frames, int samples, const std::string& mode, const std::string& law) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
  framesim::solve::set_blas_threads(1);
  Model& m = model(frames, samples, mode, law);
  const Simulation& sim = *m.sim;
  const framesim::energy::ReducedObjective reduced(sim.total_energy(), sim.fixed_dofs(), sim.q());
  const Eigen::VectorXd q0 = reduced.to_reduced(sim.q());
  Eigen::VectorXd g, dq;
  Eigen::SparseMatrix<double> H;
  framesim::solve::LinearSolver solver;
  reduced.hessian_into(q0, framesim::solve::Tangent::CONFIGURED, H);
  (void)solver.factorize(H); // symbolic analysis outside the timings
  std::map<std::string, double> total;
  double sink = 0.0;
  int round = 0;
  const auto timed = [&](const char* name, auto&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    total[name] += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  for (auto _ : state) {
    const auto fresh = [&] { return Eigen::VectorXd(q0.array() + 1e-9 * ++round); };
    const Eigen::VectorXd q1 = fresh(), q2 = fresh(), q3 = fresh();
    timed("value_ms", [&] { sink += reduced.value(q1); });
    timed("gradient_ms", [&] { reduced.gradient_into(q2, g); });
    timed("hessian_ms", [&] { reduced.hessian_into(q3, framesim::solve::Tangent::CONFIGURED, H); });
    timed("factorize_ms", [&] { sink += solver.factorize(H) ? 1.0 : 0.0; });
    timed("solve_ms", [&] { sink += solver.solve(g, dq) ? dq[0] : 0.0; });
  }
  benchmark::DoNotOptimize(sink);
  for (const auto& [name, ms] : total)
    state.counters[name] = ms / static_cast<double>(state.iterations());
  state.counters["free_dofs"] = static_cast<double>(reduced.size());
  state.counters["hessian_entries"] = static_cast<double>(H.nonZeros());
  state.counters["integration_points"] = static_cast<double>(sim.sample_elastic().map().point_count());
}
void BM_small_phases_10f_200s(benchmark::State& state) {
  phases(state, 10, 200, "elaston", "corotational");
}
void BM_small_phases_100f_2000s(benchmark::State& state) {
  phases(state, 100, 2000, "elaston", "corotational");
}
void BM_small_phases_100f_2000s_one_point(benchmark::State& state) {
  phases(state, 100, 2000, "one_point", "corotational");
}
void BM_large_phases_1000f_20000s(benchmark::State& state) {
  phases(state, 1000, 20000, "elaston", "stable_neo_hookean");
}
void BM_large_phases_1000f_20000s_one_point(benchmark::State& state) {
  phases(state, 1000, 20000, "one_point", "stable_neo_hookean");
}
void BM_large_1000f_20000s_one_point_one_iteration(benchmark::State& state) {
  run_steps(state, 1000, 20000, "one_point", "stable_neo_hookean", 1, 1e-6);
}
void BM_small_10f_200s_one_point_converged(benchmark::State& state) {
  run_steps(state, 10, 200, "one_point", "corotational", 50, 1e-6);
}
BENCHMARK(BM_small_10f_200s_one_point_converged)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_large_1000f_20000s_one_point_one_iteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_phases_10f_200s)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_phases_100f_2000s)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_phases_100f_2000s_one_point)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_large_phases_1000f_20000s)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_large_phases_1000f_20000s_one_point)->UseRealTime()->Unit(benchmark::kMillisecond);

/// The growth of a one-iteration step with the samples at 20 frames (400 … 3,200 elastons, one point each, so
/// that the samples are the integration points) and with the frames at 20 samples per frame (25 … 400 frames), 1
/// thread: the per-sample work is linear in the samples; the frames add the factorisation.
void BM_small_growth_samples_20f(benchmark::State& state) {
  run_steps(state, 20, static_cast<int>(state.range(0)), "one_point", "corotational", 1, 1e-6, 1);
}
void BM_small_growth_frames_20_per_frame(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  run_steps(state, frames, 20 * frames, "one_point", "corotational", 1, 1e-6, 1);
}
BENCHMARK(BM_small_growth_samples_20f)
    ->ArgName("samples")
    ->Arg(400)
    ->Arg(800)
    ->Arg(1600)
    ->Arg(3200)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_small_growth_frames_20_per_frame)
    ->ArgName("frames")
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Arg(400)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// All precomputation of a 128³-voxel cube with 100 frames: material image, distances, Lloyd placement, Voronoi
/// weights and gradients, elaston samples, and the simulation set-up (mass matrix, energy terms).
void BM_large_precompute_128_100f(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  framesim::logger().set_level(spdlog::level::warn);
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.0078125, "bounds": {"min": [0, 0, 0], "max": [1, 1, 1]}},
    "materials": [{"name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [1, 1, 1], "material": "gel"}],
    "frames": {"count": 100}, "samples": {"mode": "elaston", "target": 2000},
    "analysis": {"type": "dynamic", "steps": 1, "time_step": 0.01}
  })");
  const Scene scene = framesim::scenefile::parse_scene(doc.dump(), "precompute_128.json");
  for (auto _ : state) {
    const Precomputation pre = framesim::pipeline::precompute(scene);
    const Simulation sim(scene, pre);
    benchmark::DoNotOptimize(sim.q().data());
  }
  state.counters["voxels"] = static_cast<double>(scene.grid.voxel_count());
  state.counters["threads"] = threads;
}
BENCHMARK(BM_large_precompute_128_100f)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

} // namespace

BENCHMARK_MAIN();

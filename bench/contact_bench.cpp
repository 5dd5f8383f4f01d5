// The Contact issue's cost target: the drop scene with about 2,000 collision points and 10 affine frames per body,
// one step with contact against the same step without it. "Step": two bodies (a 0.2 × 0.2 × 0.04 m base on the
// ground and a 0.1 m cube resting on it, voxel 1 cm, voxel-boundary corner points (1,724 in all), elastons);
// "WithContact" steps the stack at rest (every step: obstacle contact of both bodies, body–body contact, CCD in every
// line search), "WithoutContact" the same bodies with no contact at all, falling (undamped, so that every step
// takes a Newton iteration, as the resting ones do). "Drop": one 0.24 × 0.24 × 0.1 m block (2,114 collision points)
// at rest on the ground, against the same block falling freely. Reported per step and, through the counters, per
// Newton iteration. "DropTerm": the settled drop block's elastic term and its contact term (ground barrier and
// friction) alone at the same state, one value, gradient or Hessian-values call each, at alternating states q and
// q + δ so that no term answers from a cache: what contact adds to each evaluation of the objective.
//
//   build/bench/contact_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <memory>
#include <numeric>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/core/log.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/world_scene.hpp"
#include "framesim/simulation/world.hpp"

namespace {

nlohmann::json box_body(const std::string& name, const std::vector<double>& min, const std::vector<double>& max,
                        double E) {
  return {{"name", name},
          {"grid", {{"voxel_size", 0.01}, {"bounds", {{"min", min}, {"max", max}}}}},
          {"materials", {{{"name", "m"}, {"E", E}, {"nu", 0.3}, {"rho", 1000}}}},
          {"shapes", {{{"type", "box"}, {"min", min}, {"max", max}, {"material", "m"}}}},
          {"frames", {{"count", 10}}},
          {"model", {{"frame_type", "affine"}}},
          {"samples", {{"mode", "elaston"}, {"target", 200}}},
          {"loads", {{{"type", "gravity"}, {"acceleration", {0, 0, -9.81}}}}}};
}

struct Model {
  framesim::scenefile::WorldScene scene;
  std::vector<std::unique_ptr<framesim::model::Precomputation>> pre;
  std::unique_ptr<framesim::simulation::World> world;
};

/// `stack`: the base and the cube (body–body and ground contact); else one 0.24 × 0.24 × 0.1 m block on the
/// ground (the drop scene, 2,114 collision points).
std::unique_ptr<Model> build(bool contact, bool stack) {
  framesim::logger().set_level(spdlog::level::warn);
  nlohmann::json bodies = nlohmann::json::array();
  if (stack) {
    bodies.push_back(box_body("base", {0, 0, 0.0005}, {0.2, 0.2, 0.0405}, 1e5));
    bodies.push_back(box_body("cube", {0.05, 0.05, 0.0415}, {0.15, 0.15, 0.1415}, 1e6));
  } else {
    bodies.push_back(box_body("block", {0, 0, 0.0005}, {0.24, 0.24, 0.1005}, 1e5));
  }
  nlohmann::json doc = {{"bodies", bodies}, {"analysis", {{"type", "dynamic"}, {"steps", 1}, {"time_step", 0.005}}}};
  // Mass damping settles the contact scenes. The free ones go without: damped, they reach terminal velocity, where
  // the start x̃ = q + h v is already the solution and steps take no Newton iteration at all.
  if (contact)
    doc["analysis"]["damping"] = {{"mass", 5.0}};
  if (contact)
    doc["contact"] = {{"friction", 0.5},
                      {"dhat", 2e-4},
                      {"points", {{"source", "boundary"}, {"subdivision", 1}}},
                      {"obstacles", {{{"type", "plane"}, {"name", "ground"}, {"normal", {0, 0, 1}}}}}};
  else
    doc["contact"] = {{"between_bodies", false}};
  auto m = std::make_unique<Model>();
  m->scene = framesim::scenefile::parse_world(doc.dump(), "contact_bench.json");
  std::vector<const framesim::model::Precomputation*> pointers;
  for (const auto& body : m->scene.bodies) {
    m->pre.push_back(std::make_unique<framesim::model::Precomputation>(framesim::pipeline::precompute(body)));
    pointers.push_back(m->pre.back().get());
  }
  m->world = std::make_unique<framesim::simulation::World>(m->scene, pointers);
  if (contact)
    for (int s = 0; s < 60; ++s) // settle: the stack at rest
      (void)m->world->step();
  return m;
}

void run(benchmark::State& state, bool contact, bool stack = true) {
  static std::unique_ptr<Model> models[4];
  auto& m = models[(contact ? 1 : 0) + (stack ? 2 : 0)];
  if (!m)
    m = build(contact, stack);
  int iterations = 0, steps = 0;
  for (auto _ : state) {
    const framesim::simulation::WorldStepReport r = m->world->step();
    if (!r.ok())
      state.SkipWithError("step failed");
    iterations += r.solve.iterations;
    ++steps;
  }
  std::size_t points = 0;
  for (std::size_t b = 0; b < m->world->body_count(); ++b)
    if (const auto* c = m->world->body(b).contact())
      points += c->points().size();
  state.counters["collision_points"] = static_cast<double>(points);
  if (const auto* c = m->world->body_contact())
    state.counters["body_pairs"] = static_cast<double>(c->active_pairs(m->world->q()).size());
  state.counters["newton_per_step"] = static_cast<double>(iterations) / std::max(1, steps);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["iterations_per_s"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate);
}

void BM_StepWithContact(benchmark::State& state) {
  run(state, true);
}
void BM_StepWithoutContact(benchmark::State& state) {
  run(state, false);
}

void BM_DropWithContact(benchmark::State& state) {
  run(state, true, false);
}
void BM_DropWithoutContact(benchmark::State& state) {
  run(state, false, false);
}

enum class Call { VALUE, GRADIENT, HESSIAN };

/// One call on the settled drop block's elastic term (`contact` false) or contact term.
void term_call(benchmark::State& state, bool contact, Call call) {
  static std::unique_ptr<Model> model;
  if (!model)
    model = build(true, false);
  const framesim::simulation::Simulation& body = model->world->body(0);
  const framesim::energy::EnergyTerm* term = &body.elastic();
  if (contact)
    term = body.contact();
  const Eigen::VectorXd states[2] = {body.q(), body.q() + Eigen::VectorXd::Constant(body.q().size(), 1e-12)};
  Eigen::VectorXd g = Eigen::VectorXd::Zero(body.q().size());
  int which = 0;
  const Eigen::SparseMatrix<double> pattern = term->hessian_pattern();
  std::vector<std::int32_t> slots(static_cast<std::size_t>(pattern.nonZeros()));
  std::iota(slots.begin(), slots.end(), 0);
  std::vector<double> values(slots.size());
  for (auto _ : state) {
    const Eigen::VectorXd& q = states[which];
    which = 1 - which;
    switch (call) {
    case Call::VALUE:
      benchmark::DoNotOptimize(term->value(q));
      break;
    case Call::GRADIENT:
      term->add_gradient(q, 1.0, g);
      break;
    case Call::HESSIAN:
      term->add_hessian_values(q, framesim::solve::Tangent::CONFIGURED, 1.0, slots, values);
      break;
    }
    benchmark::ClobberMemory();
  }
  state.counters["hessian_entries"] = static_cast<double>(slots.size());
}

BENCHMARK(BM_StepWithoutContact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepWithContact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DropWithoutContact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DropWithContact)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(term_call, DropTermElasticValue, false, Call::VALUE)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(term_call, DropTermContactValue, true, Call::VALUE)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(term_call, DropTermElasticGradient, false, Call::GRADIENT)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(term_call, DropTermContactGradient, true, Call::GRADIENT)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(term_call, DropTermElasticHessian, false, Call::HESSIAN)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(term_call, DropTermContactHessian, true, Call::HESSIAN)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();

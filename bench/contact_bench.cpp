// The Contact issue's cost target: the drop scene with about 2,000 collision points and 10 affine frames per body,
// one step with contact against the same step without it. Two worlds of two bodies each (a 0.2 × 0.2 × 0.04 m base
// on the ground and a 0.1 m cube resting on it, voxel 1 cm, voxel-boundary corner points (1,724 in all), elastons):
// "contact" steps the stack at rest (every step: obstacle contact of both bodies, body–body contact, CCD in every line
// search); "free" steps the same bodies with no contact at all, falling. Reported per step and, through the
// counters, per Newton iteration (contact steps take more iterations than free fall).
//
//   build/bench/contact_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/core/log.hpp"
#include "framesim/scene/precompute.hpp"
#include "framesim/scene/world.hpp"
#include "framesim/scene/world_scene.hpp"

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
  framesim::scene::WorldScene scene;
  std::vector<std::unique_ptr<framesim::scene::Precomputation>> pre;
  std::unique_ptr<framesim::scene::World> world;
};

std::unique_ptr<Model> build(bool contact) {
  framesim::logger().set_level(spdlog::level::warn);
  nlohmann::json doc = {
      {"bodies",
       {box_body("base", {0, 0, 0.0005}, {0.2, 0.2, 0.0405}, 1e5),
        box_body("cube", {0.05, 0.05, 0.0415}, {0.15, 0.15, 0.1415}, 1e6)}},
      {"analysis", {{"type", "dynamic"}, {"steps", 1}, {"time_step", 0.005}, {"damping", {{"mass", 5.0}}}}}};
  if (contact)
    doc["contact"] = {{"friction", 0.5},
                      {"dhat", 2e-4},
                      {"points", {{"source", "boundary"}, {"subdivision", 1}}},
                      {"obstacles", {{{"type", "plane"}, {"name", "ground"}, {"normal", {0, 0, 1}}}}}};
  else
    doc["contact"] = {{"between_bodies", false}};
  auto m = std::make_unique<Model>();
  m->scene = framesim::scene::parse_world(doc.dump(), "contact_bench.json");
  std::vector<const framesim::scene::Precomputation*> pointers;
  for (const auto& body : m->scene.bodies) {
    m->pre.push_back(std::make_unique<framesim::scene::Precomputation>(framesim::scene::precompute(body)));
    pointers.push_back(m->pre.back().get());
  }
  m->world = std::make_unique<framesim::scene::World>(m->scene, pointers);
  if (contact)
    for (int s = 0; s < 60; ++s) // settle: the stack at rest
      (void)m->world->step();
  return m;
}

void run(benchmark::State& state, bool contact) {
  static std::unique_ptr<Model> models[2];
  auto& m = models[contact ? 1 : 0];
  if (!m)
    m = build(contact);
  int iterations = 0, steps = 0;
  for (auto _ : state) {
    const framesim::scene::WorldStepReport r = m->world->step();
    if (!r.ok())
      state.SkipWithError("step failed");
    iterations += r.solve.iterations;
    ++steps;
  }
  std::size_t points = 0;
  if (const auto* c = m->world->body_contact())
    for (const auto& s : c->surfaces())
      points += s.points.size();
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

BENCHMARK(BM_StepWithoutContact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepWithContact)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();

// `framesim run world.json`: several bodies simulated together with contact between them.
#include "run_world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/output/result_writer.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene_overrides.hpp"
#include "framesim/scenefile/world_scene.hpp"
#include "framesim/simulation/world.hpp"
#include "interrupt.hpp"
#include "json_output.hpp"
#include "run_command.hpp"

namespace framesim::cli {

namespace {

/// Per body: the contact forces on it (obstacles and the other bodies) at the world's state.
nlohmann::json body_contact_json(const simulation::World& world) {
  nlohmann::json bodies = nlohmann::json::object();
  std::optional<contact::BodyContactEnergy::Forces> between;
  if (world.body_contact() != nullptr)
    between = world.body_contact()->forces(world.q());
  for (std::size_t b = 0; b < world.body_count(); ++b) {
    const simulation::Simulation& body = world.body(b);
    nlohmann::json j = nlohmann::json::object();
    if (body.contact() != nullptr) {
      const contact::ContactForces f = body.contact_forces();
      j["obstacle_normal_force"] = vector_json(f.total_normal);
      j["obstacle_friction_force"] = vector_json(f.total_friction);
    }
    if (between)
      j["body_contact_force"] = vector_json(between->totals[b]);
    if (world.body_friction() != nullptr)
      j["body_friction_force"] = vector_json(world.body_friction()->totals(world.q())[b]);
    bodies[world.scene().body_names[b]] = j;
  }
  return bodies;
}

} // namespace

bool is_world_file(const std::filesystem::path& path) {
  const nlohmann::json document = scenefile::parse_scene_text(scenefile::read_scene_file(path), path.string());
  return scenefile::is_world_document(document);
}

int run_world(const RunArguments& arguments) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json document =
      scenefile::parse_scene_text(scenefile::read_scene_file(arguments.scene), arguments.scene.string());
  std::vector<std::string> overrides = arguments.overrides;
  if (arguments.steps)
    overrides.push_back(fmt::format("analysis.steps={}", *arguments.steps));
  for (const std::string& assignment : overrides)
    try {
      scenefile::apply_override(document, assignment);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", arguments.scene.string(), e.what()));
    }
  const scenefile::WorldScene world_scene = scenefile::parse_world(document.dump(2), arguments.scene);
  std::vector<std::unique_ptr<model::Precomputation>> pre;
  std::vector<const model::Precomputation*> pointers;
  for (std::size_t b = 0; b < world_scene.bodies.size(); ++b) {
    logger().info("body \"{}\"", world_scene.body_names[b]);
    pre.push_back(std::make_unique<model::Precomputation>(pipeline::precompute(world_scene.bodies[b])));
    pointers.push_back(pre.back().get());
  }
  simulation::World world(world_scene, pointers);
  std::vector<std::unique_ptr<output::ResultWriter>> writers;
  for (std::size_t b = 0; b < world.body_count(); ++b)
    writers.push_back(
        std::make_unique<output::ResultWriter>(world.body(b), arguments.output / world_scene.body_names[b]));

  nlohmann::json stats;
  stats["scene"] = world_scene.file.string();
  stats["name"] = world_scene.name;
  stats["analysis"] = world_scene.analysis.kind == scenefile::AnalysisSpec::Kind::DYNAMIC ? "dynamic" : "static";
  stats["time_step"] = world_scene.analysis.time_step;
  nlohmann::json bodies = nlohmann::json::array();
  for (std::size_t b = 0; b < world.body_count(); ++b) {
    const simulation::Simulation& body = world.body(b);
    bodies.push_back(
        {{"name", world_scene.body_names[b]},
         {"frames", body.model().rest_positions().size()},
         {"samples", body.model().sample_count()},
         {"dofs", body.dof_count()},
         {"obstacle_collision_points", body.contact() ? body.contact()->points().size() : 0},
         {"body_collision_points", world.body_contact() ? world.body_contact()->surfaces()[b].points.size() : 0}});
  }
  stats["bodies"] = bodies;
  if (const contact::BodyContactEnergy* c = world.body_contact())
    stats["body_contact"] = {{"dhat", c->parameters().dhat}, {"stiffness", c->parameters().stiffness}};
  stats["steps"] = nlohmann::json::array();
  const auto write_all = [&] {
    for (auto& w : writers)
      w->write();
  };
  write_all();
  const int steps = world_scene.analysis.steps;
  int newton_iterations = 0;
  double solve_seconds = 0.0;
  double min_body_distance = std::numeric_limits<double>::infinity();
  double min_obstacle_distance = std::numeric_limits<double>::infinity();
  int exit_code = 0;
  const int every = world_scene.bodies.front().simulation.output.every;
  int written_step = world.step_index();
  bool stopped = false; // by SIGINT or SIGTERM, between two steps
  const InterruptGuard interrupts;
  {
    Progress progress("simulation steps", static_cast<std::size_t>(steps));
    for (int s = 0; s < steps; ++s) {
      if (InterruptGuard::interrupted()) {
        stopped = true;
        break;
      }
      const simulation::WorldStepReport report = world.step();
      newton_iterations += report.solve.iterations;
      solve_seconds += report.seconds;
      nlohmann::json step = {{"step", report.step},
                             {"time", report.time},
                             {"accepted", report.accepted},
                             {"status", std::string(solve::to_string(report.solve.status))},
                             {"newton_iterations", report.solve.iterations},
                             {"contact_substeps", report.contact_substeps},
                             {"solve_seconds", report.seconds},
                             {"min_body_distance", number(report.min_body_distance)},
                             {"body_contact_energy", number(report.body_contact_energy)}};
      double kinetic = 0.0, elastic = 0.0;
      for (const simulation::StepReport& b : report.bodies) {
        kinetic += b.kinetic_energy;
        elastic += b.elastic_energy;
        min_obstacle_distance = std::min(min_obstacle_distance, b.min_contact_distance);
      }
      step["kinetic_energy"] = number(kinetic);
      step["elastic_energy"] = number(elastic);
      if (!report.ok()) {
        stats["steps"].push_back(step);
        stats["failure"] = fmt::format("step {} (t = {:g} s): {}", report.step, report.time, report.solve.summary());
        logger().error("{}: {}; the run stops here", world_scene.file.string(), stats["failure"].get<std::string>());
        exit_code = EXIT_SOLVER_FAILED;
        break;
      }
      min_body_distance = std::min(min_body_distance, report.min_body_distance);
      step["bodies"] = body_contact_json(world);
      stats["steps"].push_back(step);
      if (report.step % every == 0 || s + 1 == steps) {
        write_all();
        written_step = report.step;
      }
      progress.advance();
    }
    if (exit_code == 0 && !stopped)
      progress.finish();
  }
  if (stopped) {
    const int signal = InterruptGuard::interrupt_signal();
    if (written_step != world.step_index()) // the series end at the last completed step
      write_all();
    stats["interrupted"] = {{"signal", signal_name(signal)}, {"last_completed_step", world.step_index()}};
    logger().warn("{}: {} received: the run stops after step {} of {}; the series and stats.json end there",
                  world_scene.file.string(), signal_name(signal), world.step_index(), steps);
    exit_code = interrupted_exit_code(signal);
  }
  stats["result"] = exit_code == 0 ? "ok" : stopped ? "interrupted" : "solver failed";
  stats["totals"] = {{"steps", world.step_index()},
                     {"newton_iterations", newton_iterations},
                     {"solve_seconds", solve_seconds},
                     {"wall_seconds", seconds_since(start)},
                     {"min_body_distance", number(min_body_distance)},
                     {"min_obstacle_distance", number(min_obstacle_distance)}};
  stats["final_contact"] = body_contact_json(world);
  write_json(arguments.output / "stats.json", stats);
  if (exit_code == 0)
    logger().info("{} bodies, {} steps, {} Newton iterations, {:.3g} s solving; results in {}", world.body_count(),
                  world.step_index(), newton_iterations, solve_seconds, arguments.output.string());
  return exit_code;
}

} // namespace framesim::cli

#include "run_command.hpp"

#include "interrupt.hpp"
#include "json_output.hpp"
#include "run_world.hpp"
#include "step_log.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <optional>
#include <span>

#include <CLI/CLI.hpp>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/output/checkpoint.hpp"
#include "framesim/output/result_writer.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::cli {

namespace {

nlohmann::json step_json(const simulation::StepReport& r, double output_seconds) {
  return {{"step", r.step},
          {"time", r.time},
          {"accepted", r.accepted},
          {"status", std::string(solve::to_string(r.solve.status))},
          {"newton_iterations", r.solve.iterations},
          {"initial_gradient_norm", number(r.solve.initial_gradient_norm)},
          {"gradient_norm", number(r.solve.gradient_norm)},
          {"step_norm", number(r.solve.step_norm)},
          {"energy", number(r.solve.energy)},
          {"elastic_energy", number(r.elastic_energy)},
          {"kinetic_energy", number(r.kinetic_energy)},
          {"line_search_backtracks", r.solve.line_search_backtracks},
          {"regularisations", r.solve.regularisations},
          {"solve_seconds", r.seconds},
          {"output_seconds", output_seconds}};
}

/// The contact forces at the simulation's state: totals on the body, per obstacle, the closest distance.
nlohmann::json contact_json(const simulation::Simulation& simulation) {
  const contact::ContactForces f = simulation.contact_forces();
  nlohmann::json obstacles = nlohmann::json::object();
  const auto& specs = simulation.spec().contact.obstacles;
  for (std::size_t o = 0; o < specs.size(); ++o)
    obstacles[specs[o].name] = vector_json(f.on_obstacle[o]);
  double closest = std::numeric_limits<double>::infinity();
  for (double d : f.distance)
    closest = std::min(closest, d);
  return {{"normal_force", vector_json(f.total_normal)},
          {"friction_force", vector_json(f.total_friction)},
          {"active_points", f.active},
          {"min_distance", number(closest)},
          {"force_on_obstacles", obstacles}};
}

} // namespace

void add_run_command(CLI::App& app, RunArguments& arguments, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "run", "Simulate a scene (static load steps or implicit Euler) and write ParaView series, probes and stats");
  cmd->add_option("scene", arguments.scene, "scene file (JSON, see docs/scene-format.md; with --resume: optional)");
  cmd->add_option("-o,--output", arguments.output, "output directory (created if needed; with --resume: optional)");
  cmd->add_option("--steps", arguments.steps, "number of steps (overrides analysis.steps)")->check(CLI::PositiveNumber);
  cmd->add_option("--set", arguments.overrides,
                  "override a scene value before parsing, e.g. --set analysis.time_step=0.005 --set frames.count=20");
  cmd->add_option("--checkpoint-every", arguments.checkpoint_every,
                  fmt::format("write DIR/checkpoint.bin at step 0 and every N steps (0: never; default {})",
                              DEFAULT_CHECKPOINT_EVERY))
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--resume", arguments.resume,
                  "continue the run in DIR from its last checkpoint, bit-identically to a run never stopped");
  cmd->callback([&] {
    if (arguments.scene.empty() && !arguments.resume)
      throw CLI::RequiredError("scene (or --resume DIR)");
    if (arguments.output.empty() && !arguments.resume)
      throw CLI::RequiredError("--output");
    exit_code = run_simulation(arguments);
  });
}

namespace {

/// The arguments of a resumed run: the checkpoint's scene, overrides, step count and interval where the command
/// line gives none; what it gives must match the checkpoint (the step count may change).
RunArguments resumed_arguments(const RunArguments& given, const output::Checkpoint& c) {
  const std::filesystem::path dir = *given.resume;
  RunArguments a = given;
  if (a.scene.empty())
    a.scene = c.scene;
  if (a.output.empty())
    a.output = dir;
  std::error_code ec;
  if (!std::filesystem::equivalent(a.output, dir, ec))
    throw InputError(fmt::format("--resume {} with --output {}: a run continues in its own directory", dir.string(),
                                 a.output.string()));
  if (a.overrides.empty())
    a.overrides = c.overrides;
  if (!a.steps)
    a.steps = c.steps;
  if (a.checkpoint_every && *a.checkpoint_every != c.every)
    throw InputError(fmt::format("--resume {}: its checkpoints are every {} steps, not {} (the steps after a "
                                 "checkpoint depend on where the checkpoints are)",
                                 dir.string(), c.every, *a.checkpoint_every));
  a.checkpoint_every = c.every;
  if (output::scene_fingerprint(a.scene, a.overrides) != c.scene_hash)
    throw InputError(fmt::format("--resume {}: the scene '{}' with overrides [{}] is not the one the run read "
                                 "('{}' with [{}]); a changed scene cannot continue its run",
                                 dir.string(), a.scene.string(), fmt::join(a.overrides, ", "), c.scene.string(),
                                 fmt::join(c.overrides, ", ")));
  return a;
}

} // namespace

int run_simulation(const RunArguments& given) {
  std::optional<output::Checkpoint> resumed;
  if (given.resume) {
    if (!given.scene.empty() && is_world_file(given.scene))
      throw InputError(
          fmt::format("{}: --resume continues scene runs; world runs keep no checkpoint", given.scene.string()));
    resumed = output::read_checkpoint(output::checkpoint_path(*given.resume));
  }
  const RunArguments arguments = resumed ? resumed_arguments(given, *resumed) : given;
  if (is_world_file(arguments.scene)) {
    if (arguments.checkpoint_every)
      logger().warn("{}: --checkpoint-every is for scene runs; a world run writes no checkpoint",
                    arguments.scene.string());
    return run_world(arguments);
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> overrides = arguments.overrides;
  if (arguments.steps)
    overrides.push_back(fmt::format("analysis.steps={}", *arguments.steps));
  const int checkpoint_every = arguments.checkpoint_every.value_or(DEFAULT_CHECKPOINT_EVERY);
  const std::uint64_t scene_hash = output::scene_fingerprint(arguments.scene, arguments.overrides);
  const scenefile::Scene scene = scenefile::load_scene(arguments.scene, overrides);
  const bool fem = scene.simulation.model.is_mesh();
  const model::Precomputation pre = pipeline::precompute(scene);
  simulation::Simulation simulation(scene, pre);
  const std::filesystem::path checkpoint_file = output::checkpoint_path(arguments.output);
  if (resumed)
    simulation.restore_run_state(resumed->state, checkpoint_file.string());
  const std::vector<output::ResultWriter::Written> continued =
      resumed ? output::ResultWriter::written_up_to(arguments.output, resumed->state.step)
              : std::vector<output::ResultWriter::Written>();
  output::ResultWriter writer(simulation, arguments.output, continued);
  const scenefile::SimulationSpec& spec = scene.simulation;

  nlohmann::json stats;
  stats["scene"] = scene.file.string();
  stats["name"] = scene.name;
  stats["analysis"] = spec.analysis.kind == scenefile::AnalysisSpec::Kind::DYNAMIC ? "dynamic" : "static";
  stats["time_step"] = spec.analysis.time_step;
  stats["model"] = std::string(scenefile::model_kind_name(spec.model.kind));
  stats["frame_type"] = std::string(kinematics::frame_type_name(simulation.model().frame_type()));
  if (fem) {
    stats["elements"] = simulation.model().hex_mesh()->elements.size();
    stats["gauss_points"] = spec.model.gauss_points;
    if (spec.model.kind == scenefile::ModelSpec::Kind::COMPOSITE_FEM) {
      stats["coarsening"] = spec.model.coarsening;
      stats["condensation"] = spec.model.condensed(spec.elasticity.law);
    } else {
      stats["subdivision"] = spec.model.subdivision;
    }
  }
  stats["law"] = std::string(constitutive::to_string(spec.elasticity.law));
  stats["frames"] = simulation.model().rest_positions().size();
  stats["samples"] = simulation.model().sample_count();
  stats["sample_mode"] = std::string(quadrature::to_string(simulation.model().sample_mode()));
  stats["integration_points"] = simulation.integration_point_count();
  stats["voxels"] = simulation.precomputation().material.inside_count();
  stats["dofs"] = simulation.dof_count();
  stats["free_dofs"] = simulation.free_dof_count();
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& t : pre.timings)
    timings[t.stage] = t.seconds;
  for (const auto& t : simulation.timings())
    timings[t.stage] = t.seconds;
  stats["precompute_seconds"] = timings;
  stats["checkpoint_every"] = checkpoint_every;

  // The counters a checkpoint carries over to the run that continues it.
  int newton_iterations = 0;
  double solve_seconds = 0.0;
  double output_seconds = 0.0;
  double min_contact_distance = std::numeric_limits<double>::infinity();
  nlohmann::json resumptions = nlohmann::json::array();
  std::optional<StepLog> step_log;
  if (resumed) {
    const nlohmann::json& so_far = resumed->stats;
    newton_iterations = so_far.value("newton_iterations", 0);
    solve_seconds = so_far.value("solve_seconds", 0.0);
    output_seconds = so_far.value("output_seconds", 0.0);
    if (so_far.contains("min_contact_distance") && so_far["min_contact_distance"].is_number())
      min_contact_distance = so_far["min_contact_distance"].get<double>();
    resumptions = so_far.value("resumed", nlohmann::json::array());
    resumptions.push_back({{"from_step", simulation.step_index()}, {"time", simulation.time()}});
    stats["resumed"] = resumptions;
    step_log.emplace(arguments.output / "steps.jsonl", simulation.step_index(), stats["steps"]);
    logger().info("{}: continuing from the checkpoint of step {} (t = {:g} s)", arguments.output.string(),
                  simulation.step_index(), simulation.time());
  } else {
    stats["steps"] = nlohmann::json::array();
    step_log.emplace(arguments.output / "steps.jsonl");
    const auto output_start = std::chrono::steady_clock::now();
    writer.write(); // the rest state, step 0
    output_seconds = seconds_since(output_start);
  }
  const auto write_checkpoint = [&] {
    // The cut: from here on the run depends on the state only, as the resumed run will.
    simulation.reset_solver_state();
    output::Checkpoint c;
    c.scene = std::filesystem::absolute(arguments.scene); // resumable from another working directory
    c.overrides = arguments.overrides;
    c.scene_hash = scene_hash;
    c.steps = spec.analysis.steps;
    c.every = checkpoint_every;
    c.state = simulation.run_state();
    c.stats = {{"newton_iterations", newton_iterations},
               {"solve_seconds", solve_seconds},
               {"output_seconds", output_seconds},
               {"min_contact_distance", number(min_contact_distance)},
               {"resumed", resumptions}};
    output::write_checkpoint(checkpoint_file, c);
  };
  if (checkpoint_every > 0 && !resumed)
    write_checkpoint();
  const int steps = spec.analysis.steps;
  int exit_code = 0;
  int written_step = writer.last_written_step();
  bool stopped = false; // by SIGINT or SIGTERM, between two steps
  const InterruptGuard interrupts;
  {
    const int first = simulation.step_index();
    Progress progress("simulation steps", static_cast<std::size_t>(std::max(steps - first, 0)));
    for (int s = first; s < steps; ++s) {
      if (InterruptGuard::interrupted()) {
        stopped = true;
        break;
      }
      const simulation::StepReport report = simulation.step();
      newton_iterations += report.solve.iterations;
      solve_seconds += report.seconds;
      double step_output = 0.0;
      if (!report.ok()) {
        stats["steps"].push_back(step_json(report, 0.0));
        step_log->append(stats["steps"].back());
        stats["failure"] = fmt::format("step {} (t = {:g} s): {}{}", report.step, report.time, report.solve.summary(),
                                       report.solve.converged() ? " but the state is not finite" : "");
        logger().error("{}: {}; the run stops here (the series ends at step {})", scene.file.string(),
                       stats["failure"].get<std::string>(), simulation.step_index());
        exit_code = EXIT_SOLVER_FAILED;
        break;
      }
      logger().debug("step {}: {}", report.step, report.solve.summary());
      if (report.step % spec.output.every == 0 || s + 1 == steps) {
        const auto output_start = std::chrono::steady_clock::now();
        writer.write();
        written_step = report.step;
        step_output = seconds_since(output_start);
        output_seconds += step_output;
      }
      nlohmann::json step = step_json(report, step_output);
      if (simulation.contact() != nullptr) {
        step["contact"] = contact_json(simulation);
        step["contact"]["energy"] = number(report.contact_energy);
        step["contact"]["substeps"] = report.contact_substeps;
        min_contact_distance = std::min(min_contact_distance, report.min_contact_distance);
      }
      stats["steps"].push_back(step);
      step_log->append(step);
      if (checkpoint_every > 0 && report.step % checkpoint_every == 0)
        write_checkpoint();
      progress.advance();
    }
    if (exit_code == 0 && !stopped)
      progress.finish();
  }
  if (stopped) {
    const int signal = InterruptGuard::interrupt_signal();
    if (written_step != simulation.step_index()) // the series ends at the last completed step
      writer.write();
    stats["interrupted"] = {
        {"signal", signal_name(signal)}, {"last_completed_step", simulation.step_index()}, {"time", simulation.time()}};
    logger().warn("{}: {} received: the run stops after step {} of {}; the series, probes and stats.json end there",
                  scene.file.string(), signal_name(signal), simulation.step_index(), steps);
    exit_code = interrupted_exit_code(signal);
  }
  if (spec.output.surface)
    writer.write_picture(arguments.output / "deformed.png");
  stats["result"] = exit_code == 0 ? "ok" : stopped ? "interrupted" : "solver failed";
  stats["totals"] = {
      {"steps", simulation.step_index()},     {"newton_iterations", newton_iterations},
      {"solve_seconds", solve_seconds},       {"output_seconds", output_seconds},
      {"wall_seconds", seconds_since(start)}, {"max_penalty_violation", simulation.max_penalty_violation()}};
  const solve::LinearSolver& solver = simulation.linear_solver();
  stats["linear_solver"] = {{"kind", std::string(solve::to_string(solver.kind()))},
                            {"factorizations", solver.numeric_factorizations()},
                            {"reused_factorizations", solver.reused_factorizations()},
                            {"cg_solves", solver.lagged_solves()},
                            {"cg_iterations", solver.lagged_iterations()}};
  if (const contact::ObstacleContactEnergy* contact = simulation.contact()) {
    const contact::ContactParameters& p = contact->parameters();
    stats["contact"] = contact_json(simulation);
    stats["contact"]["collision_points"] = contact->points().size();
    stats["contact"]["dhat"] = p.dhat;
    stats["contact"]["stiffness"] = p.stiffness;
    stats["contact"]["friction_smoothing"] = p.friction_smoothing;
    stats["contact"]["min_distance_over_run"] = number(min_contact_distance);
  }
  nlohmann::json probes = nlohmann::json::object();
  const auto u = writer.probe_displacements();
  for (std::size_t p = 0; p < u.size(); ++p)
    probes[spec.output.probes[p].name] = {u[p].x(), u[p].y(), u[p].z()};
  stats["final_probe_displacements"] = probes;
  write_json(arguments.output / "stats.json", stats);
  if (exit_code == 0)
    logger().info("{} steps, {} Newton iterations, {:.3g} s solving; results in {}", simulation.step_index(),
                  newton_iterations, solve_seconds, arguments.output.string());
  return exit_code;
}

} // namespace framesim::cli

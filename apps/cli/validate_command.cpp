// `framesim validate`: runs the reference FEM once, each --fem-coarse FEM once and the frame model once per sweep
// value, and compares them with the reference FEM.
#include "validate_command.hpp"

#include "interrupt.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/validation/model_comparison.hpp"
#include "json_output.hpp"
#include "run_command.hpp"
#include "validation_report.hpp"

namespace framesim::cli {

namespace {

/// Splits text[begin, end) at `separator` outside JSON objects, arrays and strings (JSON values hold commas and
/// colons). Pieces may be empty; InputError (naming `option` and `text`) for unbalanced quotes or brackets.
std::vector<std::string> split_top_level(const std::string& text, std::size_t begin, char separator,
                                         const std::string& option) {
  std::vector<std::string> out(1);
  int depth = 0;
  bool quoted = false;
  for (std::size_t i = begin; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      quoted = !(c == '"' && text[i - 1] != '\\');
    } else if (c == '"') {
      quoted = true;
    } else if (c == '{' || c == '[') {
      ++depth;
    } else if (c == '}' || c == ']') {
      --depth;
    } else if (c == separator && depth == 0) {
      out.emplace_back();
      continue;
    }
    out.back() += c;
  }
  if (quoted || depth != 0)
    throw InputError(fmt::format("{} '{}': unbalanced quotes or brackets", option, text));
  return out;
}

/// "key=v1,v2,..." → key and values; InputError naming the option when malformed. Commas inside JSON values
/// (objects, arrays, strings) do not split: key={"type":"hat"},{"type":"shepard"} has two values.
std::pair<std::string, std::vector<std::string>> parse_list(const std::string& text, const char* option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError(fmt::format("{} '{}': expected key=value1,value2,... (e.g. frames.count=5,10,20)", option, text));
  std::pair<std::string, std::vector<std::string>> out{text.substr(0, eq), split_top_level(text, eq + 1, ',', option)};
  for (const std::string& value : out.second)
    if (value.empty())
      throw InputError(fmt::format("{} '{}': empty value in the list", option, text));
  return out;
}

/// One --fem-coarse value: a coarser FEM of the same physical problem.
struct CoarseFem {
  std::string text;                   ///< the option's value, for messages
  std::string label;                  ///< before the first ':'
  std::vector<std::string> overrides; ///< KEY=VALUE, applied after --set and --fem-set
};

/// "LABEL:KEY=VALUE;KEY=VALUE..." → CoarseFem; InputError naming the option and the value when malformed. The label
/// ends at the first ':'; the overrides split on ';' outside JSON brackets and quotes (JSON values hold commas and
/// colons: h=0.1:grid.voxel_size=0.1;grid.bounds.min=[-0.1,0,0]).
CoarseFem parse_coarse(const std::string& text) {
  constexpr const char* EXAMPLE = "h=0.1:grid.voxel_size=0.1;grid.bounds.min=[-0.1,0,0]";
  CoarseFem out{text, {}, {}};
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0)
    throw InputError(
        fmt::format("--fem-coarse '{}': expected LABEL:KEY=VALUE;KEY=VALUE... (e.g. '{}')", text, EXAMPLE));
  out.label = text.substr(0, colon);
  out.overrides = split_top_level(text, colon + 1, ';', "--fem-coarse");
  for (const std::string& value : out.overrides) {
    if (value.empty())
      throw InputError(fmt::format("--fem-coarse '{}': empty KEY=VALUE (a ';' at the end or two in a row)", text));
    const auto eq = value.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == value.size())
      throw InputError(fmt::format("--fem-coarse '{}': '{}' is not KEY=VALUE (e.g. '{}')", text, value, EXAMPLE));
  }
  return out;
}

/// Runs every step of `run`'s analysis; false (with `run.failure` set) at the first failed step.
bool run_to_end(ModelRun& run) {
  const int steps = run.scene->simulation.analysis.steps;
  Progress progress(run.label + " steps", static_cast<std::size_t>(steps));
  for (int s = 0; s < steps; ++s) {
    if (InterruptGuard::interrupted()) {
      run.failure = fmt::format("interrupted by {} after step {} of {}",
                                signal_name(InterruptGuard::interrupt_signal()), s, steps);
      return false;
    }
    const simulation::StepReport report = run.simulation->step();
    run.newton_iterations += report.solve.iterations;
    run.solve_seconds += report.seconds;
    if (!report.ok()) {
      run.failure = fmt::format("step {} (t = {:g} s): {}", report.step, report.time, report.solve.summary());
      logger().error("{}: {}", run.label, run.failure);
      return false;
    }
    progress.advance();
  }
  progress.finish();
  run.steps = steps;
  return true;
}

/// The cache file of the FEM state for `overrides`: a hash of the scene text, the overrides and the version.
std::filesystem::path cache_file(const ValidateArguments& arguments, const std::vector<std::string>& overrides) {
  std::ifstream in(arguments.scene);
  std::string key((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string& o : overrides)
    key += '\n' + o;
  key += "\nframesim fem cache 1";
  return *arguments.fem_cache / fmt::format("fem_{:016x}.json", std::hash<std::string>{}(key));
}

/// Restores a cached FEM state into `run`; false when there is none (or it does not fit).
bool load_cached(ModelRun& run, const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto q = j.at("q").get<std::vector<double>>();
    if (static_cast<Eigen::Index>(q.size()) != run.simulation->dof_count())
      return false;
    run.simulation->set_state(Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size())),
                              Eigen::VectorXd::Zero(static_cast<Eigen::Index>(q.size())));
    run.solve_seconds = j.at("solve_seconds").get<double>();
    run.steps = j.at("steps").get<int>();
    run.newton_iterations = j.at("newton_iterations").get<int>();
  } catch (const nlohmann::json::exception& e) {
    logger().warn("{}: unreadable FEM cache ({}); solving again", file.string(), e.what());
    return false;
  }
  logger().info("FEM state from the cache {}", file.string());
  return true;
}

void store_cached(const ModelRun& run, const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  const Eigen::VectorXd& q = run.simulation->q();
  const nlohmann::json j = {{"q", std::vector<double>(q.data(), q.data() + q.size())},
                            {"solve_seconds", run.solve_seconds},
                            {"steps", run.steps},
                            {"newton_iterations", run.newton_iterations}};
  try { // renamed into place once complete: a killed run never leaves a truncated cache for the next one to read
    write_text(file, j.dump() + '\n');
  } catch (const InputError& e) {
    logger().warn("cannot write the FEM cache {}: {}", file.string(), e.what());
  }
}

ModelRun build_and_run(const ValidateArguments& arguments, const std::vector<std::string>& overrides, bool fem,
                       std::string label) {
  ModelRun run;
  run.label = std::move(label);
  run.overrides = overrides;
  const auto start = std::chrono::steady_clock::now();
  run.scene = std::make_unique<scenefile::Scene>(scenefile::load_scene(arguments.scene, overrides));
  const bool is_fem = run.scene->simulation.model.is_mesh();
  if (!fem && is_fem)
    throw InputError(fmt::format("{}: /model/kind is a FEM: validate compares the scene's frame model with the FEM, "
                                 "so the scene must describe the frame model",
                                 arguments.scene.string()));
  run.pre = std::make_unique<model::Precomputation>(pipeline::precompute(*run.scene));
  run.precompute_seconds = seconds_since(start);
  const auto build = std::chrono::steady_clock::now();
  run.simulation = std::make_unique<simulation::Simulation>(*run.scene, *run.pre);
  run.build_seconds = seconds_since(build);
  const std::optional<std::filesystem::path> cache =
      fem && arguments.fem_cache ? std::optional(cache_file(arguments, overrides)) : std::nullopt;
  if (cache && load_cached(run, *cache)) {
    run.ok = true;
    return run;
  }
  run.ok = run_to_end(run);
  if (cache && run.ok)
    store_cached(run, *cache);
  return run;
}

/// The coarse FEMs' overrides, in order: the fine FEM's, then the value's own (a value may make it the composite
/// FEM with model.kind=composite_fem; otherwise it stays the FEM). model.kind=frames is rejected: a coarse model
/// is always a FEM.
std::vector<std::string> coarse_overrides(const std::vector<std::string>& fem_overrides, const CoarseFem& coarse) {
  std::vector<std::string> out = fem_overrides;
  bool composite = false;
  for (const std::string& o : coarse.overrides) {
    if (o == "model.kind=composite_fem") {
      composite = true;
      out.erase(std::remove_if(out.begin(), out.end(),
                               [](const std::string& f) {
                                 return f.starts_with("model.subdivision=") || f.starts_with("model.gauss_points=");
                               }),
                out.end());
    } else if (o.starts_with("model.kind=") && o != "model.kind=fem") {
      throw InputError(
          fmt::format("--fem-coarse '{}': '{}': a coarse model is \"fem\" or \"composite_fem\"", coarse.text, o));
    }
  }
  // The composite FEM takes its own Gauss rule and has no subdivision: the fine FEM's values go, the value's stay.
  for (const std::string& o : coarse.overrides)
    if (!composite || !o.starts_with("model.kind="))
      out.push_back(o);
  out.emplace_back(composite ? "model.kind=composite_fem" : "model.kind=fem");
  return out;
}

/// Rethrows an InputError of `f` with the --fem-coarse value it comes from in front.
template <class F>
auto naming_coarse(const CoarseFem& coarse, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(fmt::format("--fem-coarse '{}': {}", coarse.text, e.what()));
  }
}

int validate(const ValidateArguments& arguments, const std::vector<std::string>& fem_coarse);

} // namespace

void add_validate_command(CLI::App& app, ValidateArguments& arguments, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "validate", "Compare the frame model of a scene with the reference hexahedral FEM on the same voxels (errors, "
                  "costs, plot data); optionally sweep a scene value, and compare coarser FEMs with the FEM");
  cmd->add_option("scene", arguments.scene, "scene file (JSON, see docs/scene-format.md)")->required();
  cmd->add_option("-o,--output", arguments.output, "output directory (created if needed)")->required();
  cmd->add_option("--set", arguments.overrides, "override a scene value for both models, e.g. --set frames.count=20");
  cmd->add_option("--fem-set", arguments.fem_overrides,
                  "override a scene value for the FEM only, e.g. --fem-set elasticity.law=stable_neo_hookean");
  cmd->add_option("--sweep", arguments.sweep,
                  "run the frame model once per value: key=v1,v2,... e.g. frames.count=5,10,20,40");
  cmd->add_option("--series", arguments.series,
                  "repeat the sweep for each value (one curve each): key=a,b,... e.g. "
                  "shape_functions.metric=compliance,euclidean");
  cmd->add_option("--fem-cache", arguments.fem_cache,
                  "directory keeping the FEM's solution for reuse by later validations of the same scene");
  cmd->add_option("--fem-subdivision", arguments.fem_subdivision, "FEM elements per voxel edge (1..4)")
      ->check(CLI::Range(1, 4));
  cmd->add_option("--fem-gauss-points", arguments.fem_gauss_points, "FEM Gauss points per element axis (2..4)")
      ->check(CLI::Range(2, 4));
  cmd->add_option("--fem-coarse", arguments.fem_coarse,
                  "also solve a coarser FEM and compare it with the FEM (repeatable): LABEL:KEY=VALUE;KEY=VALUE... "
                  "e.g. 'h=0.1:grid.voxel_size=0.1;grid.bounds.min=[-0.1,0,0]'");
  cmd->callback([&arguments, &exit_code] { exit_code = validate(arguments, arguments.fem_coarse); });
}

int run_validation(const ValidateArguments& arguments) {
  return validate(arguments, arguments.fem_coarse);
}

namespace {

int validate(const ValidateArguments& arguments, const std::vector<std::string>& fem_coarse) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, std::string>> sweep_values; // (key, value)
  std::vector<std::pair<std::string, std::string>> series_values;
  if (arguments.sweep) {
    const auto [key, values] = parse_list(*arguments.sweep, "--sweep");
    for (const std::string& v : values)
      sweep_values.emplace_back(key, v);
  }
  if (arguments.series) {
    const auto [key, values] = parse_list(*arguments.series, "--series");
    for (const std::string& v : values)
      series_values.emplace_back(key, v);
  }
  std::vector<CoarseFem> coarse;
  for (const std::string& text : fem_coarse) {
    coarse.push_back(parse_coarse(text));
    for (std::size_t k = 0; k + 1 < coarse.size(); ++k)
      if (coarse[k].label == coarse.back().label)
        throw InputError(fmt::format("--fem-coarse '{}': the label '{}' is already used by '{}'", text,
                                     coarse.back().label, coarse[k].text));
  }
  if (sweep_values.empty())
    sweep_values.emplace_back("", "");
  if (series_values.empty())
    series_values.emplace_back("", "");

  // Bad input first, before the (longer) FEM solve: the scene must describe the frame model.
  if (scenefile::load_scene(arguments.scene, arguments.overrides).simulation.model.is_mesh())
    throw InputError(fmt::format("{}: /model/kind is a FEM: validate compares the scene's frame model with the FEM, "
                                 "so the scene must describe the frame model",
                                 arguments.scene.string()));
  std::vector<std::string> fem_overrides = arguments.overrides;
  fem_overrides.push_back("model.kind=fem");
  fem_overrides.push_back(fmt::format("model.subdivision={}", arguments.fem_subdivision));
  fem_overrides.push_back(fmt::format("model.gauss_points={}", arguments.fem_gauss_points));
  fem_overrides.insert(fem_overrides.end(), arguments.fem_overrides.begin(), arguments.fem_overrides.end());
  for (const CoarseFem& c : coarse) // unknown keys and bad values before the solves
    naming_coarse(c, [&] { return scenefile::load_scene(arguments.scene, coarse_overrides(fem_overrides, c)); });
  // SIGINT and SIGTERM stop the validation at the next step of the current run; what was completed is written.
  const InterruptGuard interrupts;
  const auto stop_if_interrupted = [&](ValidationReport& report, const std::string& during) {
    const int signal = InterruptGuard::interrupt_signal();
    if (signal == 0)
      return false;
    report.set_interrupted(signal, during);
    report.write(arguments.output, seconds_since(start));
    logger().warn("validate {}: {} received during {}: stopped; validation.json holds the runs completed before it",
                  arguments.scene.string(), signal_name(signal), during);
    return true;
  };
  logger().info("validate {}: the reference FEM", arguments.scene.string());
  ModelRun fem = build_and_run(arguments, fem_overrides, true, "FEM");
  if (!fem.ok) {
    ValidationReport report(arguments, std::move(fem));
    if (stop_if_interrupted(report, "FEM"))
      return interrupted_exit_code(InterruptGuard::interrupt_signal());
    report.write(arguments.output, seconds_since(start));
    return EXIT_SOLVER_FAILED;
  }

  ValidationReport report(arguments, std::move(fem));
  bool all_ok = true;
  std::string last_label = "FEM";
  for (const CoarseFem& c : coarse) {
    if (stop_if_interrupted(report, "coarse FEM " + c.label))
      return interrupted_exit_code(InterruptGuard::interrupt_signal());
    logger().info("validate {}: coarse FEM {}", arguments.scene.string(), c.label);
    last_label = "coarse FEM " + c.label;
    ModelRun run = naming_coarse(
        c, [&] { return build_and_run(arguments, coarse_overrides(fem_overrides, c), true, "coarse FEM " + c.label); });
    all_ok = all_ok && run.ok;
    naming_coarse(c, [&] { report.add_fem_resolution(std::move(run), c.label, c.overrides); });
  }
  for (const auto& [series_key, series_value] : series_values) {
    for (const auto& [sweep_key, sweep_value] : sweep_values) {
      std::vector<std::string> overrides = arguments.overrides;
      std::string label;
      if (!series_key.empty()) {
        overrides.push_back(series_key + "=" + series_value);
        label = series_key + "=" + series_value;
      }
      if (!sweep_key.empty()) {
        overrides.push_back(sweep_key + "=" + sweep_value);
        label += (label.empty() ? "" : " ") + sweep_key + "=" + sweep_value;
      }
      if (label.empty())
        label = "frames";
      if (stop_if_interrupted(report, label))
        return interrupted_exit_code(InterruptGuard::interrupt_signal());
      logger().info("validate {}: frame model {}", arguments.scene.string(), label);
      last_label = label;
      ModelRun run = build_and_run(arguments, overrides, false, label);
      run.series = series_value;
      run.sweep = sweep_value;
      all_ok = all_ok && run.ok;
      const bool stopped = InterruptGuard::interrupted() && !run.ok;
      if (!stopped) // a run cut short by a signal is not a result
        report.add(std::move(run));
    }
  }
  if (stop_if_interrupted(report, last_label))
    return interrupted_exit_code(InterruptGuard::interrupt_signal());
  report.write(arguments.output, seconds_since(start));
  return all_ok ? 0 : EXIT_SOLVER_FAILED;
}

} // namespace

} // namespace framesim::cli

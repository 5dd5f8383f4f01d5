#pragma once
/// `framesim run scene.json -o DIR [--steps N] [--set key=value ...]`: a static or dynamic simulation of a scene.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace framesim::cli {

struct RunArguments {
  std::filesystem::path scene;
  std::filesystem::path output;
  std::optional<int> steps;           ///< overrides /analysis/steps
  std::vector<std::string> overrides; ///< "key.path=value", applied to the scene document before parsing
};

/// Exit status of a run whose solver failed (not converged or not finite): distinct from bad input (2).
inline constexpr int EXIT_SOLVER_FAILED = 4;

/// Registers the `run` subcommand on `app`; the callback runs it and stores its exit code in `exit_code`.
void add_run_command(CLI::App& app, RunArguments& arguments, int& exit_code);

/// Precomputes and simulates `arguments.scene`, writing the series, probes.csv and stats.json into
/// `arguments.output`. Returns 0, or EXIT_SOLVER_FAILED after writing stats.json with the failed step's report
/// (the failed state is never written to the series). Throws InputError on bad input.
int run_simulation(const RunArguments& arguments);

} // namespace framesim::cli

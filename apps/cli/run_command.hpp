#pragma once
/// `framesim run scene.json -o DIR [--steps N] [--set key=value ...] [--checkpoint-every N]`: a static or dynamic
/// simulation of a scene; `framesim run --resume DIR` continues one from its last checkpoint.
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
  /// A checkpoint (output/checkpoint.hpp) every this many steps and at step 0; 0: none. Default
  /// DEFAULT_CHECKPOINT_EVERY; a resumed run keeps its checkpoint's.
  std::optional<int> checkpoint_every;
  /// Continue the run in this directory from its last checkpoint: the scene, overrides and step count default to
  /// the checkpoint's; given, they must match (the step count may change).
  std::optional<std::filesystem::path> resume;
};

inline constexpr int DEFAULT_CHECKPOINT_EVERY = 100;

/// Exit status of a run whose solver failed (not converged or not finite): distinct from bad input (2).
inline constexpr int EXIT_SOLVER_FAILED = 4;

/// Registers the `run` subcommand on `app`; the callback runs it and stores its exit code in `exit_code`.
void add_run_command(CLI::App& app, RunArguments& arguments, int& exit_code);

/// Precomputes and simulates `arguments.scene`, writing the series, probes.csv and stats.json into
/// `arguments.output`. Returns 0, or EXIT_SOLVER_FAILED after writing stats.json with the failed step's report
/// (the failed state is never written to the series). Throws InputError on bad input.
int run_simulation(const RunArguments& arguments);

} // namespace framesim::cli

#pragma once
/// `framesim weights scene.json -o DIR`: the Foundation precomputation and its outputs.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/scene.hpp"

namespace CLI {
class App;
}

namespace framesim::cli {

struct WeightsArguments {
  std::filesystem::path scene;
  std::filesystem::path output;
  std::string slice_axis = "z";       ///< axis perpendicular to the PNG slices
  int slice_index = -1;               ///< -1: middle slice
  int frame = 0;                      ///< frame whose weight is drawn
  int max_frame_channels = 64;        ///< per-frame weight channels written when there are at most this many frames
  std::vector<std::string> overrides; ///< --set KEY=VALUE, applied to the scene before parsing
};

/// Registers the `weights` subcommand on `app`; the callback runs it and stores its exit code in `exit_code`.
void add_weights_command(CLI::App& app, WeightsArguments& arguments, int& exit_code);

/// Writes every output of run_weights() for `scene` and its precomputation `pre` into `arguments.output`
/// (`arguments.scene` is not read: the Python module writes scenes built in memory); `start` is when the
/// precomputation began (stats.json's total time). Throws InputError for a bad slice or frame, or when `pre` has
/// no frames.
void write_weights(const scenefile::Scene& scene, const model::Precomputation& pre, const WeightsArguments& arguments,
                   std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now());

/// Runs the precomputation of `arguments.scene` and writes every output into `arguments.output`.
/// Throws InputError on bad input.
void run_weights(const WeightsArguments& arguments);

} // namespace framesim::cli

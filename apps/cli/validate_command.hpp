#pragma once
/// `framesim validate scene.json -o DIR`: the frame model of a scene against the reference FEM on the same scene.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace framesim::cli {

struct ValidateArguments {
  std::filesystem::path scene;
  std::filesystem::path output;
  std::vector<std::string> overrides;     ///< --set: applied to both models
  std::vector<std::string> fem_overrides; ///< --fem-set: applied to the FEM only (e.g. model.subdivision=2)
  /// --sweep key=v1,v2,...: the frame model is run once per value (the FEM once); e.g. frames.count=5,10,20.
  std::optional<std::string> sweep;
  /// --series key=a,b,...: repeats the sweep for each value (one curve each in the sweep plots); e.g.
  /// shape_functions.metric=compliance,euclidean.
  std::optional<std::string> series;
  /// --fem-cache DIR: the FEM's final state is stored there, keyed by the scene file's text and the FEM's
  /// overrides, and reused by later validations of the same scene (the suite validates each scene several times).
  std::optional<std::filesystem::path> fem_cache;
  int fem_subdivision = 1; ///< elements per voxel edge of the FEM
  int fem_gauss_points = 3;
  /// --fem-coarse LABEL:KEY=VALUE;KEY=VALUE... (repeatable): coarser FEMs of the same problem, each solved and
  /// compared with the FEM at its voxel centres (the cost of the FEM at the frame model's accuracy).
  std::vector<std::string> fem_coarse = {};
};

/// Registers the `validate` subcommand on `app`; the callback runs it and stores its exit code in `exit_code`.
void add_validate_command(CLI::App& app, ValidateArguments& arguments, int& exit_code);

/// Runs the FEM and the frame model(s) of `arguments.scene` to the end of their analyses and writes into
/// `arguments.output`: validation.json, table.md, table.csv, centreline.csv, error_slice.png and error.vti (the
/// line plots are drawn from them by `python3 -m framesim.plot DIR`). Returns 0, or EXIT_SOLVER_FAILED (4) when a
/// solve failed (the failed runs are reported, with no errors, in validation.json). Throws InputError on bad input.
int run_validation(const ValidateArguments& arguments);

} // namespace framesim::cli

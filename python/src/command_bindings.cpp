// The CLI's commands (framesim run / validate / weights) called from Python, with the same files and numbers.
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "cli/run_command.hpp"
#include "cli/run_world.hpp"
#include "cli/validate_command.hpp"
#include "cli/weights_command.hpp"
#include "handles.hpp"

namespace framesim::python {

void bind_commands(py::module_& m) {
  m.def(
      "_run",
      [](const std::filesystem::path& scene, const std::filesystem::path& output, std::optional<int> steps,
         const std::vector<std::string>& overrides, std::optional<int> checkpoint_every, bool resume) {
        cli::RunArguments a;
        a.scene = scene;
        a.output = output;
        a.steps = steps;
        a.overrides = overrides;
        a.checkpoint_every = checkpoint_every;
        if (resume)
          a.resume = output;
        py::gil_scoped_release release;
        return !resume && cli::is_world_file(scene) ? cli::run_world(a) : cli::run_simulation(a);
      },
      py::arg("scene"), py::arg("output"), py::arg("steps"), py::arg("overrides"),
      py::arg("checkpoint_every") = py::none(), py::arg("resume") = false);
  m.def(
      "_validate",
      [](const std::filesystem::path& scene, const std::filesystem::path& output,
         const std::vector<std::string>& overrides, const std::vector<std::string>& fem_overrides,
         std::optional<std::string> sweep, std::optional<std::string> series,
         std::optional<std::filesystem::path> fem_cache, int fem_subdivision, int fem_gauss_points,
         const std::vector<std::string>& fem_coarse) {
        cli::ValidateArguments a;
        a.scene = scene;
        a.output = output;
        a.overrides = overrides;
        a.fem_overrides = fem_overrides;
        a.sweep = std::move(sweep);
        a.series = std::move(series);
        a.fem_cache = std::move(fem_cache);
        a.fem_subdivision = fem_subdivision;
        a.fem_gauss_points = fem_gauss_points;
        a.fem_coarse = fem_coarse;
        py::gil_scoped_release release;
        return cli::run_validation(a);
      },
      py::arg("scene"), py::arg("output"), py::arg("overrides"), py::arg("fem_overrides"), py::arg("sweep"),
      py::arg("series"), py::arg("fem_cache"), py::arg("fem_subdivision"), py::arg("fem_gauss_points"),
      py::arg("fem_coarse"));
  m.def(
      "_weights",
      [](const std::filesystem::path& scene, const std::filesystem::path& output, const std::string& slice_axis,
         int slice_index, int frame) {
        cli::WeightsArguments a;
        a.scene = scene;
        a.output = output;
        a.slice_axis = slice_axis;
        a.slice_index = slice_index;
        a.frame = frame;
        py::gil_scoped_release release;
        cli::run_weights(a);
      },
      py::arg("scene"), py::arg("output"), py::arg("slice_axis"), py::arg("slice_index"), py::arg("frame"));
  m.def(
      "_write_weights",
      [](const std::shared_ptr<scenefile::Scene>& scene, const std::shared_ptr<model::Precomputation>& pre,
         const std::filesystem::path& output, const std::string& slice_axis, int slice_index, int frame) {
        cli::WeightsArguments a;
        a.output = output;
        a.slice_axis = slice_axis;
        a.slice_index = slice_index;
        a.frame = frame;
        py::gil_scoped_release release;
        cli::write_weights(*scene, *pre, a);
      },
      py::arg("scene"), py::arg("pre"), py::arg("output"), py::arg("slice_axis"), py::arg("slice_index"),
      py::arg("frame"));
}

} // namespace framesim::python

// The compiled core of the Python package framesim (python/framesim/__init__.py wraps it).
#include <map>
#include <memory>
#include <string>
#include <thread>

#include <pybind11/pybind11.h>
#include <tbb/global_control.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/solve/blas_threads.hpp"
#include "handles.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_framesim, m) {
  m.doc() = "framesim: frame-based elastic models of heterogeneous solids (the compiled core; import framesim)";
  m.attr("__version__") = "0.1.0";
  // C++ InputError (bad scene, bad value, unreadable file) → framesim.InputError, a ValueError with the same message;
  // InternalError (a broken invariant: a bug) → framesim.InternalError, a RuntimeError.
  py::register_exception<framesim::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<framesim::InternalError>(m, "InternalError", PyExc_RuntimeError);

  m.def(
      "set_log_level",
      [](const std::string& level) {
        static const std::map<std::string, spdlog::level::level_enum> levels = {
            {"trace", spdlog::level::trace},       {"debug", spdlog::level::debug},  {"info", spdlog::level::info},
            {"warn", spdlog::level::warn},         {"warning", spdlog::level::warn}, {"error", spdlog::level::err},
            {"critical", spdlog::level::critical}, {"off", spdlog::level::off}};
        const auto it = levels.find(level);
        if (it == levels.end())
          throw py::value_error("set_log_level: expected one of trace, debug, info, warn, error, critical, off; got '" +
                                level + "'");
        framesim::logger().set_level(it->second);
      },
      py::arg("level"),
      "Log level of framesim's messages on stderr: 'debug', 'info', 'warn' (default), 'error', 'off'.");
  m.def(
      "set_threads",
      [](int threads) {
        static std::unique_ptr<tbb::global_control> limit;
        if (threads < 0)
          throw py::value_error("set_threads: expected a thread count >= 0 (0: all cores), got " +
                                std::to_string(threads));
        limit.reset();
        if (threads > 0)
          limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                        static_cast<std::size_t>(threads));
        framesim::solve::set_blas_threads(threads > 0 ? threads
                                                      : static_cast<int>(std::thread::hardware_concurrency()));
      },
      py::arg("threads"), "Worker threads of framesim (TBB) and of CHOLMOD's BLAS; 0: all cores.");
  m.def(
      "frame_dof_count",
      [](const std::string& type) {
        if (type == "node") // the FEM's nodes, which scene files cannot select as frames
          return framesim::kinematics::dof_count(framesim::kinematics::FrameType::NODE);
        return framesim::kinematics::dof_count(framesim::kinematics::frame_type_from_name(type, "frame_type"));
      },
      py::arg("frame_type"), "DOFs per frame: 12 (affine), 30 (quadratic), 3 (node).");

  framesim::python::bind_scene(m);
  framesim::python::bind_simulation(m);
  framesim::python::bind_outputs(m);
  framesim::python::bind_commands(m);
  framesim::python::bind_world(m);
}

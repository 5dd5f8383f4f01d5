// framesim.Simulation: stepping, the state as NumPy arrays, live interaction, and the reports of a step.
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "framesim/core/error.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "handles.hpp"

namespace framesim::python {

namespace {

py::ssize_t frame_count(const simulation::Simulation& s) {
  return static_cast<py::ssize_t>(s.dof_count() / kinematics::dof_count(s.model().frame_type()));
}

py::ssize_t frame_dofs(const simulation::Simulation& s) {
  return kinematics::dof_count(s.model().frame_type());
}

/// The simulation's DOF vector `v` (q or q̇, both sized dof_count()) as a read-only (frames, DOFs per frame) view
/// owned by `self`.
py::array_t<double> dof_view(const Eigen::VectorXd& v, const simulation::Simulation& s, py::handle self) {
  return view(v.data(), {frame_count(s), frame_dofs(s)}, self);
}

Eigen::VectorXd dofs_from(const py::handle& value, const simulation::Simulation& s, const char* what) {
  return matrix_from(value, frame_count(s), frame_dofs(s), what);
}

std::string status_name(solve::SolveStatus status) {
  return std::string(solve::to_string(status));
}

} // namespace

void bind_simulation(py::module_& m) {
  py::class_<solve::SolveReport>(m, "SolveReport", "What Newton did in one solve.")
      .def_property_readonly("status", [](const solve::SolveReport& r) { return status_name(r.status); })
      .def_property_readonly("converged", &solve::SolveReport::converged)
      .def_readonly("iterations", &solve::SolveReport::iterations)
      .def_readonly("initial_energy", &solve::SolveReport::initial_energy)
      .def_readonly("energy", &solve::SolveReport::energy)
      .def_readonly("initial_gradient_norm", &solve::SolveReport::initial_gradient_norm)
      .def_readonly("gradient_norm", &solve::SolveReport::gradient_norm)
      .def_readonly("step_norm", &solve::SolveReport::step_norm)
      .def_readonly("line_search_backtracks", &solve::SolveReport::line_search_backtracks)
      .def_readonly("regularisations", &solve::SolveReport::regularisations)
      .def_readonly("projected_iterations", &solve::SolveReport::projected_iterations)
      .def("summary", &solve::SolveReport::summary)
      .def("__repr__", [](const solve::SolveReport& r) { return "<framesim.SolveReport " + r.summary() + ">"; });

  py::class_<simulation::StepReport>(m, "StepReport", "What one step did (Simulation.step).")
      .def_readonly("step", &simulation::StepReport::step)
      .def_readonly("time", &simulation::StepReport::time)
      .def_readonly("solve", &simulation::StepReport::solve)
      .def_readonly("seconds", &simulation::StepReport::seconds)
      .def_readonly("elastic_energy", &simulation::StepReport::elastic_energy)
      .def_readonly("kinetic_energy", &simulation::StepReport::kinetic_energy)
      .def_readonly("contact_energy", &simulation::StepReport::contact_energy)
      .def_readonly("min_contact_distance", &simulation::StepReport::min_contact_distance)
      .def_readonly("contact_substeps", &simulation::StepReport::contact_substeps)
      .def_readonly("accepted", &simulation::StepReport::accepted)
      .def("ok", &simulation::StepReport::ok)
      .def("__repr__", [](const simulation::StepReport& r) {
        return fmt::format("<framesim.StepReport step {} t={:g} {}: {}>", r.step, r.time,
                           r.accepted ? "accepted" : "rejected", r.solve.summary());
      });

  py::class_<simulation::LiveSettings>(m, "LiveSettings", "What an interactive session changes between steps.")
      .def(py::init<>())
      .def_readwrite("time_step", &simulation::LiveSettings::time_step)
      .def_readwrite("mass_damping", &simulation::LiveSettings::mass_damping)
      .def_readwrite("gravity_scale", &simulation::LiveSettings::gravity_scale)
      .def_readwrite("stiffness_scale", &simulation::LiveSettings::stiffness_scale)
      .def_readwrite("newton_iterations", &simulation::LiveSettings::newton_iterations)
      .def("__repr__", [](const simulation::LiveSettings& l) {
        return fmt::format("LiveSettings(time_step={:g}, mass_damping={:g}, gravity_scale={:g}, stiffness_scale={:g}, "
                           "newton_iterations={})",
                           l.time_step, l.mass_damping, l.gravity_scale, l.stiffness_scale, l.newton_iterations);
      });

  py::class_<SimulationHandle, std::shared_ptr<SimulationHandle>>(
      m, "Simulation",
      "The simulated model of a scene: samples, energy terms, constraints, state and solver (C++ "
      "framesim::simulation::Simulation).")
      .def(py::init([](std::shared_ptr<scenefile::Scene> s, std::shared_ptr<model::Precomputation> p) {
             if (!s)
               throw py::value_error("Simulation: scene is None");
             py::gil_scoped_release release;
             if (!p)
               p = std::make_shared<model::Precomputation>(pipeline::precompute(*s));
             return std::make_shared<SimulationHandle>(std::move(s), std::move(p));
           }),
           py::arg("scene"), py::arg("pre") = nullptr,
           "Builds the model of `scene` from its precomputation `pre` (framesim.precompute(scene), as framesim run "
           "does it, when None).")
      .def_property_readonly(
          "scene", [](const SimulationHandle& h) { return std::const_pointer_cast<scenefile::Scene>(h.scene); })
      .def_property_readonly(
          "precomputation",
          [](const SimulationHandle& h) { return std::const_pointer_cast<model::Precomputation>(h.pre); })
      .def(
          "step",
          [](SimulationHandle& h) {
            if (h.world)
              throw py::value_error("step: this body belongs to a World; step the world (World.step)");
            py::gil_scoped_release release;
            return h->step();
          },
          "One load step (static) or implicit Euler step (dynamic); the state is unchanged when the report is not "
          "ok().")
      .def_property_readonly("step_index", [](const SimulationHandle& h) { return h->step_index(); })
      .def_property_readonly("time", [](const SimulationHandle& h) { return h->time(); })
      .def_property(
          "q",
          [](py::object self) {
            const auto& h = self.cast<const SimulationHandle&>();
            return dof_view(h->q(), *h, self);
          },
          [](SimulationHandle& h, const py::handle& value) { h->set_state(dofs_from(value, *h, "q"), h->velocity()); },
          "Frame DOFs, (frames, DOFs per frame): per affine frame [t (3), A row-major (9)]. Reading gives a "
          "read-only view of the C++ state (no copy; it follows later steps); assigning sets the state (the "
          "velocity stays).")
      .def_property(
          "velocity",
          [](py::object self) {
            const auto& h = self.cast<const SimulationHandle&>();
            return dof_view(h->velocity(), *h, self);
          },
          [](SimulationHandle& h, const py::handle& value) {
            if (h.scene->simulation.analysis.kind == scenefile::AnalysisSpec::Kind::STATIC)
              throw py::value_error("velocity: a static analysis has no velocity");
            h->set_state(h->q(), dofs_from(value, *h, "velocity"));
          },
          "q̇, same layout as q (zeros for static analyses).")
      .def(
          "set_state",
          [](SimulationHandle& h, const py::handle& q, const py::handle& v) {
            const Eigen::VectorXd qq = dofs_from(q, *h, "q");
            Eigen::VectorXd vv = h->velocity();
            if (!v.is_none())
              vv = dofs_from(v, *h, "velocity");
            h->set_state(qq, vv);
          },
          py::arg("q"), py::arg("velocity") = py::none())
      .def(
          "reset", [](SimulationHandle& h) { h->reset(); },
          "Back to the rest state at time 0 (live settings and springs stay).")
      .def_property_readonly(
          "frame_type",
          [](const SimulationHandle& h) { return std::string(kinematics::frame_type_name(h->model().frame_type())); })
      .def_property_readonly("frame_count", [](const SimulationHandle& h) { return frame_count(*h); })
      .def_property_readonly("dofs_per_frame", [](const SimulationHandle& h) { return frame_dofs(*h); })
      .def_property_readonly("dof_count", [](const SimulationHandle& h) { return h->dof_count(); })
      .def_property_readonly("free_dof_count", [](const SimulationHandle& h) { return h->free_dof_count(); })
      .def_property_readonly("is_fem", [](const SimulationHandle& h) { return h->model().hex_mesh() != nullptr; })
      .def_property_readonly(
          "has_fine_field", [](const SimulationHandle& h) { return h->has_fine_field(); },
          "True when the model's displacement is the relaxed stiffness's fine field (elasticity.relaxation), "
          "False when it is the frames' own skinned field.")
      .def_property_readonly(
          "in_world", [](const SimulationHandle& h) { return h.world != nullptr; },
          "Whether this is a body of a World (stepped by World.step).")
      .def_property_readonly(
          "fixed_dofs",
          [](const SimulationHandle& h) {
            py::array_t<bool> a(std::vector<py::ssize_t>{frame_count(*h), frame_dofs(*h)});
            bool* out = a.mutable_data();
            for (std::size_t i = 0; i < h->fixed_dofs().size(); ++i)
              out[i] = h->fixed_dofs()[i] != 0;
            return a;
          },
          "(frames, DOFs per frame) mask of the fixed or prescribed DOFs.")
      .def_property_readonly("frame_rest_positions",
                             [](const SimulationHandle& h) { return points_array(h->model().rest_positions()); })
      .def_property_readonly(
          "rest_q",
          [](const SimulationHandle& h) {
            const Eigen::VectorXd q0 = kinematics::rest_dofs(h->model().frame_type(), h->model().rest_positions());
            py::array_t<double> a(std::vector<py::ssize_t>{frame_count(*h), frame_dofs(*h)});
            std::copy(q0.data(), q0.data() + q0.size(), a.mutable_data());
            return a;
          },
          "The rest DOFs (t = c, A = I).")
      .def(
          "kinetic_energy", [](const SimulationHandle& h) { return h->kinetic_energy(); }, "½ vᵀ M v, J")
      .def(
          "elastic_energy", [](const SimulationHandle& h) { return h->stiffness_scale() * h->elastic().value(h->q()); },
          "Elastic energy of the current state, J")
      .def("max_penalty_violation", [](const SimulationHandle& h) { return h->max_penalty_violation(); })
      .def_property(
          "live_settings", [](const SimulationHandle& h) { return h.controller->live_settings(); },
          [](SimulationHandle& h, const simulation::LiveSettings& l) { h.controller->set_live_settings(l); },
          "A copy of the live settings; assign a changed copy to apply it from the next step.")
      .def(
          "add_drag_spring",
          [](SimulationHandle& h, const py::handle& point, const py::handle& target, double stiffness) {
            return h->add_drag_spring(points_from(point, "point").at(0), points_from(target, "target").at(0),
                                      stiffness);
          },
          py::arg("point"), py::arg("target"), py::arg("stiffness"),
          "A spring (N/m) pulling the material point at rest position `point` towards `target`; returns its index.")
      .def(
          "set_drag_target",
          [](SimulationHandle& h, std::size_t index, const py::handle& target) {
            h->drag_spring(index).set_target(points_from(target, "target").at(0));
          },
          py::arg("index"), py::arg("target"))
      .def(
          "grab",
          [](SimulationHandle& h, const py::handle& point, const py::handle& target, double stiffness) {
            h.controller->grab(points_from(point, "point").at(0), points_from(target, "target").at(0), stiffness);
          },
          py::arg("point"), py::arg("target"), py::arg("stiffness"))
      .def(
          "move_grab",
          [](SimulationHandle& h, const py::handle& target) {
            h.controller->move_grab(points_from(target, "target").at(0));
          },
          py::arg("target"))
      .def(
          "set_grab_stiffness", [](SimulationHandle& h, double k) { h.controller->set_grab_stiffness(k); },
          py::arg("stiffness"))
      .def("release", [](SimulationHandle& h) { h.controller->release(); })
      .def_property_readonly("grabbing", [](const SimulationHandle& h) { return h.controller->grabbing(); })
      .def_property_readonly("has_contact", [](const SimulationHandle& h) { return h->contact() != nullptr; })
      .def(
          "contact_forces",
          [](const SimulationHandle& h) {
            if (h->contact() == nullptr)
              throw py::value_error("contact_forces: the scene has no /contact section");
            const contact::ContactForces f = h->contact_forces();
            py::dict d;
            d["points"] = points_array(h->contact()->points().map.points(h->q()));
            d["normal"] = points_array(f.normal);
            d["friction"] = points_array(f.friction);
            d["distance"] = py::array_t<double>(static_cast<py::ssize_t>(f.distance.size()), f.distance.data());
            d["on_obstacle"] = points_array(f.on_obstacle);
            d["total_normal"] = points_array({&f.total_normal, 1}).attr("reshape")(3);
            d["total_friction"] = points_array({&f.total_friction, 1}).attr("reshape")(3);
            d["active"] = f.active;
            return d;
          },
          "Contact forces at the current state (N): per collision point 'points', 'normal', 'friction', "
          "'distance' (m); per obstacle 'on_obstacle'; totals and the number of active pairs.")
      .def("__repr__", [](const SimulationHandle& h) {
        return fmt::format("<framesim.Simulation '{}': {} {} frames, {} samples, step {}, t={:g}>", h.scene->name,
                           frame_count(*h), kinematics::frame_type_name(h->model().frame_type()),
                           h->model().samples().size(), h->step_index(), h->time());
      });
}

} // namespace framesim::python

// World files: several bodies stepped together in one solve, with contact between them (framesim::simulation::World).
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.hpp"
#include "framesim/core/error.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/world_scene.hpp"
#include "framesim/simulation/world.hpp"
#include "handles.hpp"

namespace framesim::python {

namespace {

/// framesim.World: the C++ World with its world scene and the bodies' precomputations.
struct WorldHandle {
  std::shared_ptr<const scenefile::WorldScene> scene;
  std::vector<std::shared_ptr<const model::Precomputation>> pre;
  std::unique_ptr<simulation::World> world;
  /// One per body, so that a body's grab outlives the Python object that made it.
  std::vector<std::shared_ptr<simulation::InteractiveController>> controllers;
};

/// Body `b` of `w` as a framesim.Simulation sharing the World's lifetime.
std::shared_ptr<SimulationHandle> body_of(const std::shared_ptr<WorldHandle>& w, std::size_t b) {
  if (b >= w->world->body_count())
    throw py::index_error(fmt::format("body {}: the world has {} bodies", b, w->world->body_count()));
  return std::make_shared<SimulationHandle>(std::shared_ptr<const scenefile::Scene>(w->scene, &w->scene->bodies[b]),
                                            w->pre[b], std::shared_ptr<simulation::Simulation>(w, &w->world->body(b)),
                                            w->controllers[b], w);
}

} // namespace

void bind_world(py::module_& m) {
  py::class_<scenefile::WorldScene, std::shared_ptr<scenefile::WorldScene>>(
      m, "WorldScene", "A parsed world file: several bodies, each a Scene, with the contact between them.")
      .def_property_readonly("name", [](const scenefile::WorldScene& w) { return w.name; })
      .def_property_readonly("file", [](const scenefile::WorldScene& w) { return w.file.string(); })
      .def_property_readonly("body_names", [](const scenefile::WorldScene& w) { return w.body_names; })
      .def_property_readonly("bodies",
                             [](const std::shared_ptr<scenefile::WorldScene>& w) {
                               std::vector<std::shared_ptr<scenefile::Scene>> out;
                               for (scenefile::Scene& s : w->bodies)
                                 out.emplace_back(w,
                                                  &s); // aliasing: each body's scene lives as long as the world scene
                               return out;
                             })
      .def_property_readonly("steps", [](const scenefile::WorldScene& w) { return w.analysis.steps; })
      .def_property_readonly("time_step", [](const scenefile::WorldScene& w) { return w.analysis.time_step; })
      .def("__repr__", [](const scenefile::WorldScene& w) {
        return fmt::format("<framesim.WorldScene '{}': {} bodies ({})>", w.name, w.bodies.size(),
                           fmt::join(w.body_names, ", "));
      });

  m.def(
      "load_world",
      [](const std::filesystem::path& path) {
        py::gil_scoped_release release;
        return std::make_shared<scenefile::WorldScene>(scenefile::load_world(path));
      },
      py::arg("path"), "Reads a world file (docs/scene-format.md \"World files\").");
  m.def(
      "_parse_world_text",
      [](const std::string& text, const std::string& file) {
        return std::make_shared<scenefile::WorldScene>(scenefile::parse_world(text, file));
      },
      py::arg("text"), py::arg("file"));

  py::class_<simulation::WorldStepReport>(m, "WorldStepReport", "What one step of a World did.")
      .def_readonly("step", &simulation::WorldStepReport::step)
      .def_readonly("time", &simulation::WorldStepReport::time)
      .def_readonly("solve", &simulation::WorldStepReport::solve)
      .def_readonly("accepted", &simulation::WorldStepReport::accepted)
      .def_readonly("contact_substeps", &simulation::WorldStepReport::contact_substeps)
      .def_readonly("seconds", &simulation::WorldStepReport::seconds)
      .def_readonly("bodies", &simulation::WorldStepReport::bodies)
      .def_readonly("min_body_distance", &simulation::WorldStepReport::min_body_distance)
      .def_readonly("body_contact_energy", &simulation::WorldStepReport::body_contact_energy)
      .def("ok", &simulation::WorldStepReport::ok)
      .def("__repr__", [](const simulation::WorldStepReport& r) {
        return fmt::format("<framesim.WorldStepReport step {} t={:g} {}: {}>", r.step, r.time,
                           r.accepted ? "accepted" : "rejected", r.solve.summary());
      });

  py::class_<WorldHandle, std::shared_ptr<WorldHandle>>(
      m, "World",
      "Several bodies stepped together: one Newton solve on their stacked DOFs, with the barrier and friction "
      "between their surfaces (C++ framesim::simulation::World).")
      .def(py::init([](std::shared_ptr<scenefile::WorldScene> s) {
             if (!s)
               throw py::value_error("World: world scene is None");
             auto w = std::make_shared<WorldHandle>();
             w->scene = s;
             py::gil_scoped_release release;
             std::vector<const model::Precomputation*> pointers;
             for (const scenefile::Scene& body : s->bodies) {
               w->pre.push_back(std::make_shared<const model::Precomputation>(pipeline::precompute(body)));
               pointers.push_back(w->pre.back().get());
             }
             w->world = std::make_unique<simulation::World>(*s, pointers);
             for (std::size_t b = 0; b < w->world->body_count(); ++b)
               w->controllers.push_back(std::make_shared<simulation::InteractiveController>(w->world->body(b)));
             return w;
           }),
           py::arg("world"), "Precomputes every body (as framesim run does) and builds the joint model.")
      .def(
          "step",
          [](WorldHandle& w) {
            py::gil_scoped_release release;
            return w.world->step();
          },
          "One implicit Euler step of every body together; the state is unchanged when the report is not ok().")
      .def_property_readonly(
          "scene", [](const WorldHandle& w) { return std::const_pointer_cast<scenefile::WorldScene>(w.scene); })
      .def_property_readonly("body_count", [](const WorldHandle& w) { return w.world->body_count(); })
      .def_property_readonly("body_names", [](const WorldHandle& w) { return w.scene->body_names; })
      .def("body", &body_of, py::arg("index"),
           "Body `index` as a Simulation (its state, point maps, stresses, ...; step the World, not the body).")
      .def_property_readonly("bodies",
                             [](const std::shared_ptr<WorldHandle>& w) {
                               std::vector<std::shared_ptr<SimulationHandle>> out;
                               for (std::size_t b = 0; b < w->world->body_count(); ++b)
                                 out.push_back(body_of(w, b));
                               return out;
                             })
      .def_property_readonly("time", [](const WorldHandle& w) { return w.world->time(); })
      .def_property_readonly("step_index", [](const WorldHandle& w) { return w.world->step_index(); })
      .def_property_readonly("has_body_contact",
                             [](const WorldHandle& w) { return w.world->body_contact() != nullptr; })
      .def(
          "body_contact_forces",
          [](const WorldHandle& w) {
            const contact::BodyContactEnergy* c = w.world->body_contact();
            if (c == nullptr)
              throw py::value_error("body_contact_forces: the bodies do not collide (one body, or "
                                    "\"between_bodies\": false)");
            const Eigen::VectorXd q = w.world->q();
            const contact::BodyContactEnergy::Forces f = c->forces(q);
            py::dict d;
            py::list on_points;
            for (const auto& body : f.on_points)
              on_points.append(points_array(body));
            d["on_points"] = on_points;
            d["totals"] = points_array(f.totals);
            d["active"] = f.active;
            if (const contact::BodyFrictionEnergy* friction = w.world->body_friction())
              d["friction_totals"] = points_array(friction->totals(q));
            return d;
          },
          "The barrier forces between the bodies at the current state (N): 'on_points' per body (its collision "
          "points), 'totals' per body, 'active' pairs; 'friction_totals' per body when there is friction.")
      .def("__repr__", [](const WorldHandle& w) {
        return fmt::format("<framesim.World '{}': {} bodies, step {}, t={:g}>", w.scene->name, w.world->body_count(),
                           w.world->step_index(), w.world->time());
      });
}

} // namespace framesim::python

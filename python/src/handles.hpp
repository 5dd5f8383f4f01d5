#pragma once
/// What the Python objects hold: shared ownership of the C++ values, so that a Simulation keeps its scene and
/// precomputation alive however the Python names are dropped.
#include <memory>

#include <pybind11/pybind11.h>

#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/interactive_controller.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::python {

namespace py = pybind11;

struct SampleMap; // output_bindings.cpp: the samples' map and laws, for their stresses

/// framesim.Simulation: the C++ Simulation with the scene and precomputation it points to. Either its own (built
/// from a scene) or one body of a World (`world` keeps the World alive; stepping goes through the World).
struct SimulationHandle {
  std::shared_ptr<const scenefile::Scene> scene;
  std::shared_ptr<const model::Precomputation> pre;
  std::shared_ptr<simulation::Simulation> simulation;
  /// The live settings and the grab of `simulation` (one per simulation: a World keeps its bodies').
  std::shared_ptr<simulation::InteractiveController> controller;
  std::shared_ptr<const void> world; ///< the World this body belongs to (null for a simulation of its own)
  /// Built on the first sample_stresses() call (the samples never change).
  mutable std::shared_ptr<const SampleMap> sample_map;

  SimulationHandle(std::shared_ptr<const scenefile::Scene> s, std::shared_ptr<const model::Precomputation> p)
      : scene(std::move(s)), pre(std::move(p)), simulation(std::make_shared<simulation::Simulation>(*scene, *pre)),
        controller(std::make_shared<simulation::InteractiveController>(*simulation)) {}
  SimulationHandle(std::shared_ptr<const scenefile::Scene> s, std::shared_ptr<const model::Precomputation> p,
                   std::shared_ptr<simulation::Simulation> body,
                   std::shared_ptr<simulation::InteractiveController> body_controller,
                   std::shared_ptr<const void> owner)
      : scene(std::move(s)), pre(std::move(p)), simulation(std::move(body)), controller(std::move(body_controller)),
        world(std::move(owner)) {}
  simulation::Simulation& operator*() const { return *simulation; }
  simulation::Simulation* operator->() const { return simulation.get(); }
};

void bind_scene(py::module_& m);
void bind_simulation(py::module_& m);
void bind_outputs(py::module_& m);
void bind_commands(py::module_& m);
void bind_world(py::module_& m);

} // namespace framesim::python

#pragma once
/// Several bodies stepped together in one implicit solve, with contact between them.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "framesim/contact/body_contact_energy.hpp"
#include "framesim/contact/body_friction_energy.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/world_scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/solve/linear_solver.hpp"
#include "framesim/solve/newton.hpp"

namespace framesim::simulation {

/// What one world step did.
struct WorldStepReport {
  int step = 0;
  double time = 0.0;
  solve::SolveReport solve; ///< the joint solve
  bool accepted = false;
  int contact_substeps = 1;
  double seconds = 0.0;
  std::vector<StepReport> bodies; ///< per body: energies, closest obstacle distance
  /// Metres: the smallest distance between a collision point of one body and a surface triangle of another at
  /// the new state (+inf when no pair is within d̂ or the bodies do not collide); the barrier keeps it > 0.
  double min_body_distance = std::numeric_limits<double>::infinity();
  double body_contact_energy = 0.0; ///< J, the body–body barrier at the new state
  [[nodiscard]] bool ok() const { return accepted; }
};

/// The bodies of a scenefile::WorldScene, each a Simulation of its own (its samples, energy terms, boundary conditions
/// and obstacle contact), solved together: one Newton on the stacked DOFs of all bodies, E = Σ_b E_b(q_b) +
/// E_contact(q), each body's total energy a StackedTerm and the body–body barrier (contact::BodyContactEnergy,
/// between the collision surfaces of every pair of bodies) a term of the stacked DOFs. A step is
/// Simulation::begin_step for every body, one joint solve of the stacked objectives (simulation/contact_step.hpp:
/// kinematic obstacles in sub-steps, continuous collision detection against obstacles and the other bodies), and
/// Simulation::end_step for every body with its part of the solution: the same protocol Simulation::step() runs
/// for one body.
class World {
public:
  /// `world` and `pre` (one precomputation per body, in order) must outlive this object. Throws InputError when two
  /// bodies' surfaces start touching or crossing (a collision point at distance 0 from another body's triangle,
  /// or inside the other body), and as Simulation does for each body.
  World(const scenefile::WorldScene& world, const std::vector<const model::Precomputation*>& pre);

  WorldStepReport step();

  [[nodiscard]] std::size_t body_count() const { return m_bodies.size(); }
  [[nodiscard]] const Simulation& body(std::size_t b) const { return *m_bodies.at(b); }
  [[nodiscard]] Simulation& body(std::size_t b) { return *m_bodies.at(b); }
  /// The body–body contact (null with fewer than two bodies or "between_bodies": false).
  [[nodiscard]] const contact::BodyContactEnergy* body_contact() const { return m_body_contact.get(); }
  /// The lagged friction between bodies (null when /contact/body_friction, default /contact/friction, is 0).
  [[nodiscard]] const contact::BodyFrictionEnergy* body_friction() const { return m_body_friction.get(); }
  /// The stacked DOFs of all bodies (body b's at dof_offset(b)).
  [[nodiscard]] Eigen::VectorXd q() const;
  [[nodiscard]] Eigen::Index dof_offset(std::size_t b) const { return m_offsets.at(b); }
  [[nodiscard]] double time() const { return m_bodies.front()->time(); }
  [[nodiscard]] int step_index() const { return m_bodies.front()->step_index(); }
  [[nodiscard]] const scenefile::WorldScene& scene() const { return *m_world; }

private:
  const scenefile::WorldScene* m_world;
  std::vector<std::unique_ptr<Simulation>> m_bodies;
  std::vector<Eigen::Index> m_offsets;
  Eigen::Index m_total_dofs = 0;
  std::shared_ptr<contact::BodyContactEnergy> m_body_contact;
  std::shared_ptr<contact::BodyFrictionEnergy> m_body_friction; ///< null when μ between bodies is 0
  std::shared_ptr<energy::TotalEnergy> m_total;
  std::unique_ptr<energy::ReducedObjective> m_reduced;
  std::vector<std::uint8_t> m_fixed;
  solve::LinearSolver m_solver;
  solve::NewtonWorkspace m_newton;
};

} // namespace framesim::simulation

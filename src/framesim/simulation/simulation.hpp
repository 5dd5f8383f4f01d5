#pragma once
/// The Mechanics stages composed for one scene: samples → energy terms → constraints → static or implicit Euler steps.
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framesim/contact/obstacle_contact_energy.hpp"
#include "framesim/core/error.hpp"
#include "framesim/energy/drag_spring_energy.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/inertia_energy.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/energy/point_targets_energy.hpp"
#include "framesim/energy/quadratic_energy.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/quadrature/samples.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/shape_functions/shape_function_evaluator.hpp"
#include "framesim/solve/linear_solver.hpp"
#include "framesim/solve/newton.hpp"

namespace framesim::simulation {

/// What an interactive session changes between steps (the viewer's sliders); each takes effect at the next step().
struct LiveSettings {
  double time_step = 1.0;       ///< h, seconds, > 0 (the scene's /analysis/time_step to start with)
  double mass_damping = 0.0;    ///< Rayleigh α, 1/s, >= 0 (dynamic analyses)
  double gravity_scale = 1.0;   ///< factor on every gravity load (finite; 0 switches gravity off)
  double stiffness_scale = 1.0; ///< factor on the elastic energy and its stiffness damping, > 0
  /// 0: each step solved as the scene says (/solver, /analysis/start and accept_iteration_cap); N in [1, 100]: the
  /// real-time mode, at most N Newton iterations per step from q_n, accepted when the cap is reached (one
  /// iteration: the linearly implicit Euler step).
  int newton_iterations = 0;
};

/// What one step did.
struct StepReport {
  int step = 0;      ///< 1-based index of the step just taken
  double time = 0.0; ///< time reached, seconds (pseudo-time for static analyses)
  solve::SolveReport solve;
  double seconds = 0.0;        ///< wall-clock time of the step (assembly and solve)
  double elastic_energy = 0.0; ///< J, at the new state
  double kinetic_energy = 0.0; ///< J, ½ vᵀ M v (dynamic analyses; 0 for static)
  double contact_energy = 0.0; ///< J, the contact barrier's potential at the new state (0 without contact)
  /// Metres: the smallest signed distance of a collision point to an obstacle at the new state (+inf without
  /// contact); the barrier keeps it > 0.
  double min_contact_distance = std::numeric_limits<double>::infinity();
  /// Solves the step took: 1, or more when a kinematic obstacle moved into the body's start state and the step
  /// followed the obstacle's motion in sub-steps (contact).
  int contact_substeps = 1;
  /// True when the step converged and the new state is finite: only then is the state accepted.
  [[nodiscard]] bool ok() const { return accepted; }
  bool accepted = false;
};

/// The simulated model of a scene (DESIGN.md §2, "the scene layer composes the stages"): it owns the integration
/// samples, the energy terms (elastic, loads, inertia, damping, penalties, springs), the fixed and prescribed
/// DOFs, the state (q, v, time) and the linear solver with its cached symbolic factorisation.
///
/// Boundary regions with scenefile::ConstraintMethod::FRAME prescribe the DOFs of the frame sourced on the region (exact:
/// its seed voxels have weight 1): t = R(c − o) + o + s·T, A = R. PENALTY regions add a PointTargetsEnergy on the
/// mass points in the box. A failed step (not converged, or a non-finite state) leaves the state at the
/// previous step and reports it; it is never accepted silently.
class Simulation {
public:
  /// Builds the samples and every term from `scene.simulation` and the precomputation `pre` (which must outlive
  /// this object). Throws InputError naming the scene key for a load or boundary region that selects no material,
  /// an unknown frame name, or a point outside the object.
  Simulation(const scenefile::Scene& scene, const model::Precomputation& pre);

  /// Takes one step: the next load step (STATIC) or implicit Euler step (DYNAMIC). Returns its report; when
  /// !report.ok() the state is unchanged.
  StepReport step();

  /// Several bodies stepped together (simulation::World) take step() apart: prepare_step() sets this step's ramps,
  /// prescribed values, q̃ and damping centres and gives Newton's start (full DOFs, `q_start`) and options, with the
  /// report's step and time; the caller solves reduced_objective() (stacked with the other bodies') and hands the
  /// solution to finish_step(), which accepts it when report.solve converged (or reached the real-time cap) and it
  /// is finite, else restores the last accepted time, and fills the report's energies.
  StepReport prepare_step(Eigen::VectorXd& q_start, solve::NewtonOptions& options);
  void finish_step(const Eigen::VectorXd& q_new, StepReport& report);
  /// Lags the obstacle contact's friction at the current state (what step() does first; for simulation::World).
  void lag_contact_friction();
  /// The objective Newton minimises: the total energy with the fixed and prescribed DOFs eliminated.
  [[nodiscard]] const energy::ReducedObjective& reduced_objective() const { return *m_reduced; }
  /// The obstacle contact, for placing its obstacles (simulation::World); null without /contact.
  [[nodiscard]] contact::ObstacleContactEnergy* mutable_contact() { return m_contact.get(); }

  [[nodiscard]] int step_index() const { return m_step; }
  [[nodiscard]] double time() const { return m_time; }
  /// Stacked frame DOFs, #frames · dof_count(frame_type()).
  [[nodiscard]] const Eigen::VectorXd& q() const { return m_q; }
  /// q̇ (zero for static analyses).
  [[nodiscard]] const Eigen::VectorXd& velocity() const { return m_v; }
  /// Back to the start: rest DOFs (with the prescribed values of t = 0), zero velocity, time 0, step 0. Live
  /// settings, springs and the grab stay as they are.
  void reset();
  /// Replaces the state (e.g. a restart); sizes are checked.
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  [[nodiscard]] kinematics::FrameType frame_type() const { return m_type; }
  [[nodiscard]] std::span<const Eigen::Vector3d> frame_rest_positions() const { return m_frame_positions; }
  [[nodiscard]] Eigen::Index dof_count() const { return m_total->size(); }
  /// Number of DOFs Newton solves for (free DOFs).
  [[nodiscard]] Eigen::Index free_dof_count() const { return m_reduced->size(); }
  /// DOF mask: 1 where the DOF is fixed or prescribed.
  [[nodiscard]] const std::vector<std::uint8_t>& fixed_dofs() const { return m_fixed; }
  /// Per frame: true when all its DOFs are fixed or prescribed.
  [[nodiscard]] std::vector<std::uint8_t> fixed_frames() const;
  [[nodiscard]] const quadrature::Samples& samples() const { return m_samples; }
  [[nodiscard]] const energy::ElasticEnergy& elastic() const { return *m_elastic; }
  [[nodiscard]] const energy::MassPoints& mass_points() const { return m_mass_points; }
  [[nodiscard]] const model::Precomputation& precomputation() const { return *m_pre; }
  [[nodiscard]] const scenefile::Scene& scene() const { return *m_scene; }
  [[nodiscard]] const scenefile::SimulationSpec& spec() const { return m_scene->simulation; }
  /// Whether this is the reference FEM (scenefile::ModelSpec::Kind::FEM): "frames" are then the mesh nodes (FrameType::NODE)
  /// and samples its Gauss points.
  [[nodiscard]] bool is_fem() const { return m_scene->simulation.model.kind == scenefile::ModelSpec::Kind::FEM; }
  /// The FEM mesh; precondition: is_fem().
  [[nodiscard]] const fem::HexMesh& mesh() const {
    FRAMESIM_CHECK(m_mesh != nullptr, "Simulation::mesh() of a frame model");
    return *m_mesh;
  }
  /// The material point at rest position `point` with the influences that move it (frame shape functions, or the
  /// FEM element's N and ∇N). Throws InputError naming `where` when the point lies more than one voxel outside.
  [[nodiscard]] kinematics::PointInfluences point_influences(const Eigen::Vector3d& point,
                                                             const std::string& where) const;
  /// The influences at the centre of inside voxel `voxel` (the frame model's per-voxel shape functions).
  [[nodiscard]] kinematics::PointInfluences voxel_influences(std::int64_t voxel) const;
  /// Wall-clock time of building the samples and the terms.
  [[nodiscard]] const std::vector<model::StageTiming>& timings() const { return m_timings; }
  /// The total energy Newton minimises (all terms, with their current weights).
  [[nodiscard]] const energy::TotalEnergy& total_energy() const { return *m_total; }
  /// ½ vᵀ M v, joules (needs a dynamic analysis; 0 otherwise).
  [[nodiscard]] double kinetic_energy() const;
  /// Largest distance of a penalty-held point from its target, metres (0 without penalty regions).
  [[nodiscard]] double max_penalty_violation() const;
  /// The contact with obstacles (/contact), or null when the scene has none. Its time is the last step's.
  [[nodiscard]] const contact::ObstacleContactEnergy* contact() const { return m_contact.get(); }
  /// The contact forces at the current state (precondition: contact() is not null).
  [[nodiscard]] contact::ContactForces contact_forces() const;

  /// A drag spring (the viewer's mouse): pulls the material point `point` (rest position, metres) towards
  /// `target` with `stiffness` (N/m). Returns its index; replaces nothing. Throws InputError when `point` lies
  /// outside the object.
  std::size_t add_drag_spring(const Eigen::Vector3d& point, const Eigen::Vector3d& target, double stiffness);
  energy::DragSpringEnergy& drag_spring(std::size_t index) { return *m_springs.at(index); }

  /// The viewer's grab: one drag spring, re-used by every grab, pulls material point `point` (rest position,
  /// metres) towards `target` with `stiffness` (N/m, >= 0). The first grab adds the spring, later ones replace its
  /// point (the Hessian pattern changes: one symbolic analysis per grab). Throws InputError when `point` lies
  /// outside the object or the stiffness is negative or not finite.
  void grab(const Eigen::Vector3d& point, const Eigen::Vector3d& target, double stiffness);
  /// Moves the grabbed point's target (metres); does nothing unless grabbing().
  void move_grab(const Eigen::Vector3d& target);
  /// Sets the grab spring's stiffness (N/m, >= 0; InputError otherwise), grabbing or not.
  void set_grab_stiffness(double stiffness);
  /// Lets go: the spring stays in the pattern with weight 0.
  void release();
  [[nodiscard]] bool grabbing() const { return m_grab_term != NO_TERM && m_total->weight(m_grab_term) != 0.0; }
  /// The grab spring (precondition: grab() was called once).
  [[nodiscard]] const energy::DragSpringEnergy& grab_spring() const;

  [[nodiscard]] const LiveSettings& live_settings() const { return m_live; }
  /// Applies `settings` from the next step on. Throws InputError naming the value that is out of range.
  void set_live_settings(const LiveSettings& settings);

private:
  struct Prescribed {
    std::int32_t frame = -1;                             ///< FRAME method
    std::vector<std::int32_t> nodes;                     ///< FRAME method of the FEM: the region's nodes
    std::shared_ptr<energy::PointTargetsEnergy> penalty; ///< PENALTY method
    std::size_t bc = 0;                                  ///< index into spec().boundary_conditions
  };
  void build_loads();
  void build_boundary_conditions();
  /// The map of the mass points and, for a dynamic analysis, the mass matrix (m_mass_points first).
  void build_mass();
  void build_dynamics();
  /// Adds the mass-proportional damping term (α M, weight α / h).
  void add_mass_damping();
  /// Adds the obstacle-contact term (scene/contact_model.hpp) and checks that the rest state is outside every
  /// obstacle at t = 0.
  void build_contact();
  /// Newton on the reduced objective from `q_reduced` (updated) for the step to `time`, with the contact's
  /// obstacles following their motion from the last accepted time in as many sub-steps as keep each start outside
  /// them; `substeps` counts the solves. A start the contact cannot admit is moved back towards q_n first.
  solve::SolveReport solve_step(double time, const solve::NewtonOptions& options, Eigen::VectorXd& q_reduced,
                                int& substeps);
  /// Applies the loads' ramps and the prescribed motions at time `time` to the term weights, the penalty targets
  /// and the fixed DOF values of `q_full` (free entries untouched).
  void apply_time(double time, Eigen::VectorXd& q_full);
  /// The loads' weights at time `time`: ramp factor, and the live gravity scale for gravity loads.
  void apply_load_weights(double time);

  const scenefile::Scene* m_scene;
  const model::Precomputation* m_pre;
  std::unique_ptr<shape_functions::ShapeFunctionEvaluator> m_evaluator; ///< frame models
  std::unique_ptr<fem::HexMesh> m_mesh;                       ///< the FEM
  kinematics::FrameType m_type;
  std::vector<Eigen::Vector3d> m_frame_positions;
  quadrature::Samples m_samples;
  energy::MassPoints m_mass_points;
  kinematics::LinearMap m_mass_map;
  std::shared_ptr<energy::ElasticEnergy> m_elastic;
  std::shared_ptr<energy::TotalEnergy> m_total;
  struct RampedLoad {
    std::size_t term = 0; ///< index in m_total
    scenefile::Ramp ramp;
    bool gravity = false; ///< scaled by LiveSettings::gravity_scale
  };
  std::vector<RampedLoad> m_ramped; ///< the loads
  std::vector<Prescribed> m_prescribed;
  std::vector<std::shared_ptr<energy::DragSpringEnergy>> m_springs;
  std::vector<std::uint8_t> m_fixed;
  Eigen::VectorXd m_rest;
  std::unique_ptr<energy::ReducedObjective> m_reduced;
  Eigen::SparseMatrix<double> m_mass;
  std::shared_ptr<energy::InertiaEnergy> m_inertia;
  std::shared_ptr<energy::QuadraticEnergy> m_damping;      ///< stiffness-proportional damping β K / h (β > 0)
  std::shared_ptr<energy::QuadraticEnergy> m_mass_damping; ///< M, weight α / h (made when α first becomes > 0)
  static constexpr std::size_t NO_TERM = static_cast<std::size_t>(-1);
  std::size_t m_mass_damping_term = NO_TERM;
  std::size_t m_damping_term = NO_TERM;
  std::size_t m_elastic_term = 0;
  std::shared_ptr<contact::ObstacleContactEnergy> m_contact; ///< /contact (null without obstacles)
  std::shared_ptr<energy::DragSpringEnergy> m_grab;          ///< the grab spring
  std::size_t m_grab_term = NO_TERM;
  LiveSettings m_live;
  /// The time and step index at the last change of h (times are t₀ + (step − step₀)·h, exact multiples of h).
  double m_time_base = 0.0;
  int m_step_base = 0;
  solve::LinearSolver m_solver;
  solve::NewtonWorkspace m_newton; ///< Newton's Hessian and vectors, kept between steps
  Eigen::VectorXd m_q;
  Eigen::VectorXd m_q_previous; ///< the state before the last accepted step (static extrapolation)
  Eigen::VectorXd m_v;
  struct StepWorkspace {
    Eigen::VectorXd q_full, x_tilde, q_reduced, q_new, mass_v;
  };
  mutable StepWorkspace m_work; ///< step()'s (and kinetic_energy()'s) vectors, kept between steps
  double m_time = 0.0;
  int m_step = 0;
  std::vector<model::StageTiming> m_timings;
};

} // namespace framesim::simulation

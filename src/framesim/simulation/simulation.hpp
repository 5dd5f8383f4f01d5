#pragma once
/// The Mechanics stages composed for one scene: samples → energy terms → constraints → static or implicit Euler steps.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framesim/contact/obstacle_contact_energy.hpp"
#include "framesim/core/error.hpp"
#include "framesim/energy/corotated_parts_energy.hpp"
#include "framesim/energy/dqs_elastic_energy.hpp"
#include "framesim/energy/drag_spring_energy.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/inertia_energy.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/energy/point_targets_energy.hpp"
#include "framesim/energy/quadratic_energy.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/relaxed_stiffness.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/kinematics/dqs_map.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/model/model.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/quadrature/samples.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/solve/linear_solver.hpp"
#include "framesim/solve/newton.hpp"

namespace framesim::simulation {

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

/// The simulated model of a scene: it holds the model (model::Model: the DOF layout, samples, mass points and
/// influences of the chosen discretisation, frames or FEM) and owns the energy terms built on it (elastic, loads,
/// inertia, damping, penalties, springs), the fixed and prescribed DOFs, the state (q, v, time) and the linear
/// solver with its cached symbolic factorisation. Every term is built the same way for any model.
///
/// Boundary regions with scenefile::ConstraintMethod::FRAME prescribe the DOFs of the carriers
/// model::Model::region_frames() names (the frame sourced on the region, or the FEM nodes of its voxels): t =
/// R(c − o) + o + s·T at each carrier's rest position c, linear part R. PENALTY regions add a PointTargetsEnergy
/// on the mass points whose voxel centre lies in the box. A failed step (not converged, or a non-finite state)
/// leaves the state at the previous step and reports it; it is never accepted silently.
///
/// Stepping: step() is begin_step(), a Newton solve of reduced_objective() from the start it gives, and
/// end_step(). simulation::World runs the same three parts for each of its bodies around one joint solve.
class Simulation {
public:
  /// Builds the model (model::make_model) and every term from `scene.simulation` and the precomputation `pre`
  /// (both must outlive this object). Throws InputError naming the scene key for a load or boundary region that
  /// selects no material, an unknown frame name, or a point outside the object.
  Simulation(const scenefile::Scene& scene, const model::Precomputation& pre);

  /// Takes one step: the next load step (STATIC) or implicit Euler step (DYNAMIC), i.e. begin_step(), Newton on
  /// reduced_objective() (with the obstacle contact's sub-steps, simulation/contact_step.hpp) and end_step().
  /// Returns its report; when !report.ok() the state is unchanged.
  StepReport step();

  /// The first part of a step: lags the obstacle contact's friction at the accepted state, sets this step's load
  /// ramps, prescribed values, q̃ and damping centres, and gives Newton's start (full DOFs, `q_start`, whose
  /// fixed and prescribed entries are this step's values) and options, with the report's step and time. The
  /// caller minimises reduced_objective() (alone, or stacked with other bodies') from there and hands the full
  /// solution to end_step().
  StepReport begin_step(Eigen::VectorXd& q_start, solve::NewtonOptions& options);
  /// The last part of a step: accepts `q_new` when report.solve converged (or reached the iteration cap when the
  /// scene or the cap set by set_newton_iteration_cap() accepts it) and is finite, else restores the last
  /// accepted time's weights and prescribed values; fills the report's energies and contact figures.
  void end_step(const Eigen::VectorXd& q_new, StepReport& report);
  /// The objective Newton minimises: the total energy with the fixed and prescribed DOFs eliminated.
  [[nodiscard]] const energy::ReducedObjective& reduced_objective() const { return *m_reduced; }
  /// The obstacle contact, for placing its obstacles (simulation::World); null without /contact.
  [[nodiscard]] contact::ObstacleContactEnergy* mutable_contact() { return m_contact.get(); }

  [[nodiscard]] int step_index() const { return m_step; }
  [[nodiscard]] double time() const { return m_time; }
  /// Stacked DOFs, model().frame_count() · dof_count(model().frame_type()).
  [[nodiscard]] const Eigen::VectorXd& q() const { return m_q; }
  /// q̇ (zero for static analyses).
  [[nodiscard]] const Eigen::VectorXd& velocity() const { return m_v; }
  /// Back to the start: rest DOFs (with the prescribed values of t = 0), zero velocity, time 0, step 0. Step
  /// parameters and added terms stay as they are.
  void reset();
  /// Replaces the state (e.g. a restart); sizes are checked.
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  /// Everything a step reads of the run so far: with it, and reset_solver_state() at the same point, a new
  /// Simulation of the same scene continues bit-identically (`framesim run --resume`, output/checkpoint.hpp).
  struct RunState {
    Eigen::VectorXd q, q_previous, v; ///< q_previous: the state before the last accepted step (may be empty)
    double time = 0.0, time_base = 0.0;
    int step = 0, step_base = 0;
  };
  [[nodiscard]] RunState run_state() const;
  /// Replaces the state with a run_state() of a simulation of the same scene; sizes are checked (InputError
  /// naming `where` when they disagree with this model's DOFs).
  void restore_run_state(const RunState& state, const std::string& where);
  /// Forgets what the solvers carry from one step to the next (the lagged factorisation that preconditions the
  /// following steps, Newton's streak of projected Hessians), so the next step computes as the first step of a
  /// fresh Simulation at this state would. Costs one factorisation in the next step where one was carried.
  void reset_solver_state();

  /// The discretisation: DOF layout, samples, mass points, influences of material points.
  [[nodiscard]] const model::Model& model() const { return *m_model; }
  [[nodiscard]] Eigen::Index dof_count() const { return m_total->size(); }
  /// The linear solver of the steps (its kind, factorisations and CG iterations so far).
  [[nodiscard]] const solve::LinearSolver& linear_solver() const { return m_solver; }
  /// Number of DOFs Newton solves for (free DOFs).
  [[nodiscard]] Eigen::Index free_dof_count() const { return m_reduced->size(); }
  /// DOF mask: 1 where the DOF is fixed or prescribed.
  [[nodiscard]] const std::vector<std::uint8_t>& fixed_dofs() const { return m_fixed; }
  /// Per frame: true when all its DOFs are fixed or prescribed.
  [[nodiscard]] std::vector<std::uint8_t> fixed_frames() const;
  /// The elastic energy in the total: the samples' (sample_elastic()), with /elasticity/relaxation the relaxed
  /// stiffness's quadratic form (energy::relaxed_stiffness), or the model's constant stiffness
  /// (model::Model::constant_stiffness, the FEMs under the linear law) as a quadratic form, element by element.
  [[nodiscard]] const energy::EnergyTerm& elastic() const { return *m_elastic; }
  /// The integration samples' elastic energy (its map, per-sample energies), whichever term the total holds. With
  /// the relaxed or a constant stiffness it is built on the first call (only the outputs and the statistics read it
  /// then).
  /// Under dual-quaternion blending it holds the samples that DQS and linear blending move alike only
  /// (dual_quaternion_frames()); sample_energies() covers every sample.
  [[nodiscard]] const energy::ElasticEnergy& sample_elastic() const;
  /// The elastic energy of every model sample at `q`, joules, whichever blending moves it.
  [[nodiscard]] std::vector<double> sample_energies(const Eigen::VectorXd& q) const;
  /// Per frame, 1 for the frames that dual-quaternion skinning blends under /model/blending "dual_quaternion" on a
  /// frame model: the rigid frames and those a boundary condition holds whole (clamped, fixed, or driven by a
  /// FRAME-method motion), which also move rigidly; empty under linear blending or with fewer than two of them.
  [[nodiscard]] const std::vector<std::uint8_t>& dual_quaternion_frames() const { return m_dqs_rigid; }
  /// The map of material points `points` under the model's blending, what every output draws and writes.
  [[nodiscard]] kinematics::SkinningMap skinning_map(std::span<const kinematics::PointInfluences> points,
                                                     kinematics::MapOrder order) const;
  /// The points the elastic energy is integrated over: sample_elastic()'s once it exists or when the total holds
  /// it; with a model's constant stiffness its samples (one point each), counted without building them.
  [[nodiscard]] std::size_t integration_point_count() const;
  /// Whether the model's displacement is the relaxed stiffness's fine field (energy::RelaxedField): the
  /// voxel-scale field the frames' DOFs stand for, rather than the frames' own skinned field.
  [[nodiscard]] bool has_fine_field() const { return m_relaxed_field != nullptr; }
  /// The displacement at state `q` (dof_count() entries) of the material points at rest positions `points`: with
  /// has_fine_field() the fine field X (q − q_rest) of the frames' DOFs (energy::RelaxedField::fine_displacement
  /// without loads: zero at rest, the same in statics and dynamics; two fine solves, cached for the last q), else
  /// the frames' field through the model's influences. Throws InputError naming where(i) for a point off the
  /// object.
  [[nodiscard]] std::vector<Eigen::Vector3d>
  displacements_at(const Eigen::VectorXd& q, std::span<const Eigen::Vector3d> points,
                   const std::function<std::string(std::size_t)>& where) const;
  [[nodiscard]] const model::Precomputation& precomputation() const { return *m_pre; }
  [[nodiscard]] const scenefile::Scene& scene() const { return *m_scene; }
  [[nodiscard]] const scenefile::SimulationSpec& spec() const { return m_scene->simulation; }
  /// Wall-clock time of building the model and the terms.
  [[nodiscard]] const std::vector<model::StageTiming>& timings() const { return m_timings; }
  /// The total energy Newton minimises (all terms, with their current weights).
  [[nodiscard]] const energy::TotalEnergy& total_energy() const { return *m_total; }
  /// ½ vᵀ M v, joules (needs a dynamic analysis; 0 otherwise).
  [[nodiscard]] double kinetic_energy() const;
  /// The loads' potential at q (J): Σ over the loads of their current weight times their energy term, minus the work
  /// of the dead loads and the springs' stored energy.
  [[nodiscard]] double load_energy(const Eigen::VectorXd& q) const;
  /// Largest distance of a penalty-held point from its target, metres (0 without penalty regions).
  [[nodiscard]] double max_penalty_violation() const;
  /// The contact with obstacles (/contact), or null when the scene has none. Its time is the last step's.
  [[nodiscard]] const contact::ObstacleContactEnergy* contact() const { return m_contact.get(); }
  /// The contact forces at the current state (precondition: contact() is not null).
  [[nodiscard]] contact::ContactForces contact_forces() const;

  /// A drag spring: pulls the material point `point` (rest position, metres) towards `target` with `stiffness`
  /// (N/m). Returns its index; replaces nothing. Throws InputError when `point` lies outside the object.
  std::size_t add_drag_spring(const Eigen::Vector3d& point, const Eigen::Vector3d& target, double stiffness);
  energy::DragSpringEnergy& drag_spring(std::size_t index) { return *m_springs.at(index); }

  /// Adds an energy term of dof_count() DOFs with `weight` (e.g. an interactive spring) and returns its index in
  /// total_energy(); replace_term() swaps it (the Hessian pattern is analysed again), set_term_weight() scales it
  /// (0 switches it off and keeps the pattern).
  std::size_t add_term(std::shared_ptr<const energy::EnergyTerm> term, double weight = 1.0);
  void replace_term(std::size_t index, std::shared_ptr<const energy::EnergyTerm> term);
  void set_term_weight(std::size_t index, double weight);

  /// The step parameters, each taking effect at the next step and each throwing InputError naming the value when
  /// it is out of range (the setting is then unchanged). h, seconds, finite and > 0 (the scene's
  /// /analysis/time_step to start with); steps after a change reach t₀ + k·h from the time t₀ reached so far.
  void set_time_step(double h);
  [[nodiscard]] double time_step() const { return m_time_step; }
  /// Rayleigh α, 1/s, finite and >= 0 (dynamic analyses; the scene's /analysis/damping/mass to start with).
  void set_mass_damping(double alpha);
  [[nodiscard]] double mass_damping() const { return m_mass_damping_alpha; }
  /// Factor on every gravity load, finite (0 switches gravity off).
  void set_gravity_scale(double scale);
  [[nodiscard]] double gravity_scale() const { return m_gravity_scale; }
  /// Factor on the elastic energy and its stiffness damping, finite and > 0.
  void set_stiffness_scale(double scale);
  [[nodiscard]] double stiffness_scale() const { return m_stiffness_scale; }
  /// 0: each step solved as the scene says (/solver, /analysis/start and accept_iteration_cap); N in [1, 100]:
  /// at most N Newton iterations per step from q_n, accepted when the cap is reached (one iteration: the
  /// linearly implicit Euler step).
  void set_newton_iteration_cap(int iterations);
  [[nodiscard]] int newton_iteration_cap() const { return m_iteration_cap; }

private:
  struct Prescribed {
    std::vector<std::int32_t> frames;                    ///< FRAME method: the carriers moved rigidly
    std::shared_ptr<energy::PointTargetsEnergy> penalty; ///< PENALTY method
    std::size_t bc = 0;                                  ///< index into spec().boundary_conditions
  };
  /// m_dqs_rigid for /model/blending (empty under linear blending); InputError for what DQS cannot be combined with.
  void configure_blending(const energy::ElasticEnergyOptions& elastic);
  /// m_sample_elastic and m_dqs_elastic on the model samples each blending moves, and their sum as the elastic term.
  void build_blended_elastic(const energy::ElasticEnergyOptions& elastic);
  /// Whether the elastic term is the relaxed stiffness (/elasticity/relaxation; "auto": the linear or corotational
  /// law, frames, and a fine problem within energy::MAX_AUTO_RELAXATION_VOXELS and MAX_AUTO_RELAXATION_DOFS, and for
  /// the corotational law within energy::MAX_AUTO_COROTATED_BYTES).
  [[nodiscard]] bool relaxation_wanted(const energy::ElasticEnergyOptions& elastic) const;
  /// Whether the relaxed stiffness's fine model is the 20-node one (/elasticity/fine_element).
  [[nodiscard]] bool relaxation_hex20() const;
  /// The most parts of the corotated relaxed stiffness: /elasticity/parts_per_frame per frame, fewer when their
  /// matrices would pass
  /// energy::MAX_COROTATED_PART_BYTES.
  [[nodiscard]] std::int32_t relaxation_part_limit() const;
  /// The relaxed stiffness's term (/elasticity/relaxation), corotated under the corotational law; InputError unless
  /// the law is linear or corotational and the model has per-voxel shape functions. Also keeps the fine field
  /// (m_relaxed_field) for build_loads() and displacements_at(), and fixes the DOFs the relaxed stiffness leaves to
  /// the model (energy::RelaxedStiffness::held_dofs).
  [[nodiscard]] std::shared_ptr<const energy::EnergyTerm>
  build_relaxed_elastic(const energy::ElasticEnergyOptions& elastic);
  /// The generalised force of point forces `forces` at rest positions `points`: J_xᵀ f through the frames'
  /// influences, or with the relaxed stiffness its consistent Xᵀ f (energy::RelaxedField).
  [[nodiscard]] Eigen::VectorXd load_force(const std::vector<kinematics::PointInfluences>& points,
                                           std::span<const Eigen::Vector3d> forces) const;
  /// The term of a dead load of point forces `forces` at rest positions `points`: the linear work of
  /// load_force(), under the corotated relaxed stiffness the work on its turned fine field
  /// (energy::CorotatedFineLoad), under dual-quaternion blending with its points that DQS moves through their DQS
  /// positions (energy::DqsPointLoad).
  [[nodiscard]] std::shared_ptr<const energy::EnergyTerm>
  load_term(const std::vector<kinematics::PointInfluences>& points, std::span<const Eigen::Vector3d> forces) const;
  /// InputError naming `where` when dual-quaternion skinning moves `point` (penalty targets are linear
  /// blending's).
  void require_linearly_blended(const kinematics::PointInfluences& point, const std::string& where) const;
  void build_loads();
  void build_boundary_conditions();
  /// The map of the mass points and, for a dynamic analysis, the mass matrix.
  void build_mass();
  /// Hands the model's coarse space, restricted to the free DOFs, to the linear solver when it may use it
  /// (solver "two_level_cg", or "auto" on a system of LinearSolver::TWO_LEVEL_MIN_UNKNOWNS free DOFs or more).
  void build_coarse_space();
  /// The mass points' linear map (built on the first call: a static analysis without body loads needs none).
  const kinematics::LinearMap& mass_map();
  void build_dynamics();
  /// Adds the mass-proportional damping term (α M, weight α / h).
  void add_mass_damping();
  /// Adds the obstacle-contact term (simulation/contact_model.hpp) and checks that the rest state is outside every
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
  std::unique_ptr<model::Model> m_model;
  kinematics::FrameType m_type;
  std::span<const Eigen::Vector3d> m_frame_positions; ///< the model's rest positions
  std::optional<kinematics::LinearMap> m_mass_map;    ///< the mass points' map, built by mass_map() when first needed
  energy::ElasticEnergyOptions m_elastic_options;
  mutable std::shared_ptr<energy::ElasticEnergy> m_sample_elastic; ///< built on demand with the relaxed stiffness
  std::shared_ptr<const energy::EnergyTerm> m_elastic; ///< m_sample_elastic, the relaxed or the constant stiffness
  /// Dual-quaternion blending: the rigid frames' flags, the model samples DQS moves (m_dqs_elastic's, in order)
  /// and the others (m_sample_elastic's, in order), and the sum of both terms that m_elastic wraps.
  std::vector<std::uint8_t> m_dqs_rigid;
  std::vector<std::size_t> m_dqs_samples, m_linear_samples;
  std::shared_ptr<energy::DqsElasticEnergy> m_dqs_elastic;
  std::shared_ptr<energy::TotalEnergy> m_blended_elastic;
  bool m_constant_stiffness = false;                               ///< m_elastic is the model's constant stiffness
  std::shared_ptr<const energy::RelaxedField> m_relaxed_field;     ///< with the relaxed stiffness: its fine field
  std::shared_ptr<const energy::CorotatedPartsEnergy> m_corotated; ///< the relaxed stiffness, corotated
  struct FineLoad {
    std::size_t term = 0;  ///< index in m_total: its weight scales `force`
    Eigen::VectorXd force; ///< fine nodal forces at weight 1
  };
  std::vector<FineLoad> m_fine_loads; ///< the loads that act on the fine field
  struct FineCache {
    Eigen::VectorXd q, weights, u; ///< the state and load weights of the last fine displacement u
  };
  mutable FineCache m_fine_cache;
  std::shared_ptr<energy::TotalEnergy> m_total;
  struct RampedLoad {
    std::size_t term = 0; ///< index in m_total
    scenefile::Ramp ramp;
    bool gravity = false; ///< scaled by gravity_scale()
  };
  std::vector<RampedLoad> m_ramped; ///< the loads
  std::vector<Prescribed> m_prescribed;
  std::vector<std::shared_ptr<energy::DragSpringEnergy>> m_springs;
  std::vector<std::uint8_t> m_fixed;
  Eigen::VectorXd m_rest;
  /// The solve coordinates of rigid frames and affine frames of a quadratic model; null when there are none.
  std::shared_ptr<energy::FrameCoordinates> m_coordinates;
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
  double m_time_step = 1.0;
  double m_mass_damping_alpha = 0.0;
  double m_gravity_scale = 1.0;
  double m_stiffness_scale = 1.0;
  int m_iteration_cap = 0;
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

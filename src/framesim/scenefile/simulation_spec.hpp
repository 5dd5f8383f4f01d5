#pragma once
/// The mechanics sections of a scene file: model, samples, elasticity, loads, boundary conditions, analysis,
/// solver and output (format: docs/scene-format.md). Plain descriptions; scene/simulation.hpp builds the model.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/constitutive/law_kind.hpp"
#include "framesim/energy/mass_matrix.hpp"
#include "framesim/geometry/triangle_mesh.hpp"
#include "framesim/io/vtk_compression.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/quadrature/sample_options.hpp"
#include "framesim/scenefile/contact_spec.hpp"
#include "framesim/solve/newton.hpp"

namespace framesim::scenefile {

/// A factor of time s(t) ∈ [0, 1] that ramps a load or a prescribed motion in: s = min(t / ramp, 1), or 1 when
/// ramp = 0 (applied at once). Static analyses use the pseudo-time t = step · time_step.
struct Ramp {
  double duration = 0.0; ///< seconds, >= 0
  [[nodiscard]] double factor(double time) const {
    if (duration <= 0.0)
      return 1.0;
    const double s = time / duration;
    return s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
  }
};

/// /model: which discretisation and which frame type.
struct ModelSpec {
  enum class Kind {
    FRAMES, ///< the frame-based meshless model (the default)
    FEM,    ///< the reference hexahedral FEM on the same voxel grid (fem/; 20-node serendipity elements)
    /// 20-node bricks of coarsening³ voxels whose stiffness comes from the fine voxels they hold
    /// (fem/composite_mesh.hpp): the coarse FEM a practitioner would use on a heterogeneous object
    COMPOSITE_FEM,
  };
  Kind kind = Kind::FRAMES;
  /// Quadratic by default: affine frames lock in bending (docs/design/004-locking-study.md: a 20-frame cantilever
  /// is 33% too stiff with affine frames and 4.5% with quadratic ones). Ignored by the FEM.
  kinematics::FrameType frame_type = kinematics::FrameType::QUADRATIC;
  /// How the rigid frames that share a point blend there: LINEAR blends their frame matrices like any frames';
  /// DUAL_QUATERNION blends them by dual-quaternion skinning and adds the other frames linearly
  /// (kinematics/dqs_map.hpp), which keeps a twisted region's volume. The same wherever a point has at most one
  /// rigid frame. Ignored by the FEMs.
  enum class Blending { LINEAR, DUAL_QUATERNION };
  Blending blending = Blending::LINEAR;
  int subdivision = 1; ///< FEM: elements per voxel edge (each voxel split s×s×s), 1..4
  /// FEM: Gauss points per element axis (3 = full integration of the 20-node hexahedron), 2..4; composite FEM:
  /// per fine voxel axis, 1..4 (default 2; with the linear law the stiffness is integrated exactly whatever it is).
  int gauss_points = 3;
  int coarsening = 2; ///< composite FEM: fine voxels per brick edge, 1..64
  /// Composite FEM: brick boundaries lie at the fine voxel indices ≡ coarse_offset (mod coarsening), per axis.
  Eigen::Vector3i coarse_offset = Eigen::Vector3i::Zero();
  /// Composite FEM: condense each brick's interior fine nodes (true, the linear law only) or integrate the fine
  /// material against the brick's shape functions (false); unset: condensed under the linear law.
  std::optional<bool> condensation;

  /// Whether the composite FEM's bricks are condensed under `law`.
  [[nodiscard]] bool condensed(constitutive::LawKind law) const {
    return condensation.value_or(law == constitutive::LawKind::LINEAR);
  }
  /// Whether the model is a mesh of nodes (the FEM or the composite FEM) rather than frames.
  [[nodiscard]] bool is_mesh() const { return kind != Kind::FRAMES; }
};

/// "frames", "fem" or "composite_fem".
std::string_view model_kind_name(ModelSpec::Kind kind);

/// The sample options a scene gets when /samples says nothing: one sample per voxel with smoothed gradients (the
/// boundary integral (1/V)∮ w n dA over the voxel's faces). With the region-transition weights this is the
/// best-measured configuration (docs/validation.md, docs/design/004-locking-study.md 2026-12-16): 1.6% L2 on the
/// 20-frame cantilever, where REGION samples (one per set of voxels sharing their influences, with the moment
/// cubature) come out 15% too soft and fitted voxel gradients 36% too soft.
inline quadrature::SampleOptions default_sample_options() {
  quadrature::SampleOptions options;
  options.mode = quadrature::SampleMode::VOXEL;
  options.gradients = quadrature::GradientMode::SMOOTHED;
  return options;
}

/// /elasticity: the constitutive law of every sample (E, ν per sample from the material image).
struct ElasticitySpec {
  constitutive::LawKind law = constitutive::LawKind::COROTATIONAL;
  /// How Newton treats indefinite material tangents: ALWAYS (true) projects each point's ∂P/∂F to PSD in every
  /// iteration (robust, but only linear convergence where the exact tangent is indefinite or the rotational
  /// stiffness matters: 11 iterations per step on the swinging beam); NEVER (false) takes the exact Hessian with
  /// diagonal shifts where it does not factorise; AUTO ("auto", the default) the exact Hessian, and the projected one
  /// for the iterations where the exact one does not factorise (2–3 iterations per step on the same beam).
  enum class Projection { AUTO, ALWAYS, NEVER };
  Projection project_psd = Projection::AUTO;
  /// Integrate each sample with its volume moments (a 6-point cubature matching the second moments, so the strain
  /// varying inside a sample is integrated) instead of one point at the centroid. Unset: by the sample mode
  /// (moment_integration_for()).
  std::optional<bool> moment_integration;
  /// The cubature when the scene names it, else on for REGION / ELASTON samples (a one-point rule over a region
  /// is unstable with quadratic frames: 15–30% too soft on the cantilever) and off for VOXEL samples (one point per
  /// voxel is stable and 1.6% from the FEM on the 20-frame cantilever, against 3.8% with the cubature, which
  /// integrates the voxel's Taylor-extrapolated weights; docs/design/004-locking-study.md 2026-12-16).
  [[nodiscard]] bool moment_integration_for(quadrature::SampleMode mode) const {
    return moment_integration.value_or(mode != quadrature::SampleMode::VOXEL);
  }
  /// /elasticity/relaxation: the frames' stiffness is that of the least-energy fine field whose projection the
  /// frames' field is (energy::relaxed_stiffness; corotated by parts under the corotational law,
  /// energy::CorotatedPartsEnergy), instead of the samples' energy. ON needs the linear or corotational law and
  /// the frame model; AUTO (the default) is ON for those laws with frames when the fine problem fits
  /// (simulation::Simulation::relaxation_wanted()), OFF otherwise.
  struct Relaxation {
    enum class Mode { AUTO, ON, OFF };
    Mode mode = Mode::AUTO;
    std::string where; ///< "scene.json: /elasticity/relaxation"
    /// /elasticity/fine_element: the fine model's elements. HEX20: the reference FEM's 20-node hexahedra on the
    /// voxels (the relaxed frames' static answer is then that FEM's); HEX8: 8-node hexahedra with incompatible
    /// modes on the voxel corners (about a quarter of the fine DOFs); AUTO: HEX20 up to
    /// model::MAX_AUTO_HEX20_VOXELS inside voxels, HEX8 above.
    enum class Element { AUTO, HEX8, HEX20 };
    Element element = Element::AUTO;
    std::string element_where; ///< "scene.json: /elasticity/fine_element"
    /// /elasticity/parts_per_frame: under the corotational law, the parts each frame's cell is split into, each
    /// with its own rotation (energy::voxel_parts), 1..64; fewer where their matrices would pass
    /// energy::MAX_COROTATED_PART_BYTES.
    int parts_per_frame = DEFAULT_PARTS_PER_FRAME;
    static constexpr int DEFAULT_PARTS_PER_FRAME = 1;
  };
  Relaxation relaxation;
  /// /elasticity/rotation: under the corotational law, where the rotation is taken. POINT (the default): the law
  /// at every integration point. SAMPLE: one rotation per sample, the polar rotation of F at its centre, for all its
  /// integration points, so that its energy is its linear energy turned by that rotation (stiffness warping per
  /// sample, as the original generalised elastons; energy::sample_parts, energy::CorotatedPartsEnergy). Within 1%
  /// of POINT on the large-deformation cantilever, but its dense per-sample blocks make a step 2–4× dearer than the
  /// per-point assembly (docs/performance.md, "One rotation per elaston").
  enum class Rotation { POINT, SAMPLE };
  Rotation rotation = Rotation::POINT;
  [[nodiscard]] bool rotation_per_sample() const {
    return law == constitutive::LawKind::COROTATIONAL && rotation == Rotation::SAMPLE;
  }
};

/// One entry of /loads.
struct LoadSpec {
  enum class Kind {
    GRAVITY,      ///< acceleration `vector` (m/s²) on every mass point
    REGION_FORCE, ///< total force `vector` (N) spread over the material in `box` (by mass or by volume)
    TRACTION,     ///< surface traction `vector` (Pa) on the boundary faces in `box` whose outward normal is `face`
    POINT_FORCE,  ///< force `vector` (N) at the material point `point`
    SPRING,       ///< zero-length spring of `stiffness` (N/m) from material point `point` to `target`
  };
  enum class Distribution { MASS, VOLUME };
  Kind kind = Kind::GRAVITY;
  std::string name;                                 ///< "load_<i>" unless given
  Eigen::Vector3d vector = Eigen::Vector3d::Zero(); ///< acceleration, force or traction (see Kind)
  Eigen::AlignedBox3d box;                          ///< REGION_FORCE, TRACTION: metres (closed)
  Distribution distribution = Distribution::VOLUME; ///< REGION_FORCE
  int face_axis = 0;                                ///< TRACTION: 0, 1, 2 = x, y, z
  int face_sign = 1;                                ///< TRACTION: +1 or −1 (outward normal ±e_axis)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< POINT_FORCE, SPRING: material point at rest, metres
  Eigen::Vector3d target = Eigen::Vector3d::Zero(); ///< SPRING: metres
  double stiffness = 0.0;                           ///< SPRING: N/m, >= 0
  Ramp ramp;
  std::string where; ///< "scene.json: /loads/0", for messages
};

/// How a boundary region is held.
enum class ConstraintMethod {
  FRAME,   ///< a user frame sourced on the region, its DOFs prescribed (exact for affine motions; the default)
  PENALTY, ///< a stiff spring on every mass point in the region to its prescribed position
};

/// One entry of /boundary_conditions: fixed frames, or a region held fixed or moved rigidly over time.
struct BoundaryConditionSpec {
  enum class Kind {
    FIXED_FRAMES, ///< the frames named in `frames` keep their rest DOFs
    REGION,       ///< material in `box` follows x = R(t)(p − origin) + origin + s(t)·translation (clamp: identity)
  };
  Kind kind = Kind::REGION;
  std::string name;                ///< "bc_<i>" unless given
  std::vector<std::string> frames; ///< FIXED_FRAMES: frame names (user frames or "auto_<n>")
  Eigen::AlignedBox3d box;         ///< REGION: metres (closed)
  ConstraintMethod method = ConstraintMethod::FRAME;
  /// REGION with FRAME: the name of the user frame sourced on `box` (parse_scene appends one named
  /// "<name>_frame" to Scene::user_frames unless a user frame with exactly this region exists).
  std::string frame;
  /// REGION with PENALTY: spring stiffness per unit mass, 1/s²; 0 = automatic (scene/simulation.cpp).
  double penalty = 0.0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero(); ///< metres at full ramp
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       ///< rotation axis (unit)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      ///< a point on the axis, metres
  double angle = 0.0;                                    ///< radians at full ramp (the file says degrees)
  Ramp ramp;
  std::string where;
  /// Prescribed position at time `time` of the material point at rest position `p`.
  [[nodiscard]] Eigen::Vector3d position(const Eigen::Vector3d& p, double time) const {
    const double s = ramp.factor(time);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(s * angle, axis).toRotationMatrix();
    return R * (p - origin) + origin + s * translation;
  }
  /// Rotation R(t) of the prescribed motion.
  [[nodiscard]] Eigen::Matrix3d rotation(double time) const {
    return Eigen::AngleAxisd(ramp.factor(time) * angle, axis).toRotationMatrix();
  }
};

/// /analysis: what is solved and for how long.
struct AnalysisSpec {
  enum class Kind { STATIC, DYNAMIC };
  Kind kind = Kind::STATIC;
  int steps = 1;          ///< number of solves (load steps for STATIC, time steps for DYNAMIC), >= 1
  double time_step = 1.0; ///< seconds per step (pseudo-time for STATIC), > 0
  energy::MassLumping mass = energy::MassLumping::CONSISTENT;
  double damping_mass = 0.0;      ///< Rayleigh α (1/s): D = α M + β K
  double damping_stiffness = 0.0; ///< Rayleigh β (s)
  /// DYNAMIC: where Newton starts. INERTIAL: x̃ = q_n + h v_n (closest to the solution for smooth motion);
  /// PREVIOUS: q_n, so that one Newton iteration is the linearly implicit Euler step of Baraff & Witkin (1998), and
  /// its tangent is that of the state the last step ended in (the elastic term's last evaluation is reused).
  enum class Start { INERTIAL, PREVIOUS };
  Start start = Start::INERTIAL;
  /// A step whose Newton solve reaches solver.max_iterations (finite, every iteration a descent step) is accepted
  /// instead of rejected: a fixed budget of iterations per step (real-time use), not a converged solve.
  bool accept_iteration_cap = false;
};

/// /output: what `framesim run` writes.
struct ProbeSpec {
  std::string name;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(); ///< material point at rest, metres
};
/// One embedded output mesh (/output/meshes): a surface carried by the frames (scene/embedded_mesh.hpp).
struct OutputMeshSpec {
  std::string name;                                   ///< series name: <name>.pvd, <name>/<name>_NNNNNN.vtu
  std::shared_ptr<const geometry::TriangleMesh> mesh; ///< rest vertices in metres (transform applied)
  bool obj = false;                                   ///< also an OBJ sequence <name>_obj/<name>_NNNNNN.obj
  std::string where;                                  ///< "scene.json: /output/meshes/0" or the mesh shape's
};

struct OutputSpec {
  int every = 1; ///< write the series every this many steps (the last step is always written), >= 1
  std::vector<ProbeSpec> probes;
  bool surface = true; ///< boundary surface series
  bool frames = true;  ///< frame series
  bool samples = true; ///< sample series
  /// Embedded meshes; when /output/meshes is absent, one per mesh shape (its own surface at full resolution).
  std::vector<OutputMeshSpec> meshes = {};
  /// /output/compression: how the voxel volumes of `framesim weights` (material.vti, weights.vti,
  /// weights_per_frame.vti) store their arrays; "zlib" keeps a scan-sized result small enough to open.
  io::VtkCompression compression = io::VtkCompression::NONE;
};

/// All mechanics sections of a scene (each has defaults, so a Foundation-only scene is valid).
struct SimulationSpec {
  ModelSpec model;
  quadrature::SampleOptions samples = default_sample_options(); ///< /samples (mode, target, fit_order, ...)
  /// /samples/target_per_frame: ELASTON target per frame (> 0), or 0 when not given. When > 0,
  /// samples.target_count is 0 and the composer sets it to round(samples_per_frame · #frames) once the frames
  /// are placed (the count of automatic frames may differ from /frames/count).
  double samples_per_frame = 0.0;
  ElasticitySpec elasticity;
  std::vector<LoadSpec> loads;
  std::vector<BoundaryConditionSpec> boundary_conditions;
  AnalysisSpec analysis;
  solve::NewtonOptions solver;
  OutputSpec output;
  ContactSpec contact; ///< /contact: obstacles and the contact model (none by default)
};

} // namespace framesim::scenefile

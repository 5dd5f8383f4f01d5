#pragma once
/// The discretisation a simulation runs on: the DOF layout, the integration samples, the mass points and the
/// influences of any material point, behind one interface for frames and for the reference FEM.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/element_quadratic_energy.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/point_influences.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/quadrature/samples.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::model {

/// Integration points of a surface traction: a uniform traction t (Pa) on them gives the force areas[i]·t at
/// points[i].
struct FaceLoadPoints {
  std::vector<kinematics::PointInfluences> points; ///< rest position and influences of each point
  std::vector<double> areas;                       ///< m², one per point
};

/// One discretisation of the object: "frames" (the DOF carriers: skinning frames, mesh nodes, ...) of one
/// kinematics::FrameType with their rest positions, so that every material point moves as x(p) = J(p) q with
/// J built from its influences (kinematics::LinearMap); the integration samples of the elastic energy; the mass
/// points of the inertia and body loads. What differs between discretisations is virtual; everything the energy
/// terms need is expressed through influences, so that Simulation builds every term the same way for any model.
///
/// Models are built by make_model(); each keeps a reference to the scene and the precomputation it was built
/// from, which must outlive it.
class Model {
public:
  virtual ~Model() = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  /// The frame type of every DOF carrier.
  [[nodiscard]] kinematics::FrameType frame_type() const { return m_type; }
  /// Rest position of each DOF carrier (a frame's centre, a node), metres.
  [[nodiscard]] std::span<const Eigen::Vector3d> rest_positions() const { return m_rest_positions; }
  [[nodiscard]] std::size_t frame_count() const { return m_rest_positions.size(); }
  /// frame_count() · dof_count(frame_type()).
  [[nodiscard]] Eigen::Index dof_count() const;
  /// The DOFs of the rest state (kinematics::rest_dofs: every point at its rest position).
  [[nodiscard]] Eigen::VectorXd rest_dofs() const;
  /// The integration samples of the elastic energy. A model may build them on the first call (the FEM does:
  /// with a constant stiffness nothing integrates over its Gauss points unless an output asks for them).
  [[nodiscard]] const quadrature::Samples& samples() const;
  /// samples().size() and samples().mode, without building deferred samples.
  [[nodiscard]] std::size_t sample_count() const;
  [[nodiscard]] quadrature::SampleMode sample_mode() const { return m_samples.mode; }
  /// The mass points (inertia, gravity, region forces, penalty regions); MassPoints::voxels says which voxel each
  /// lies in. Built on the first call where the model defers them.
  [[nodiscard]] const energy::MassPoints& mass_points() const;
  /// Wall-clock time of building the model (mesh or samples).
  [[nodiscard]] const std::vector<StageTiming>& timings() const { return m_timings; }
  [[nodiscard]] const Precomputation& precomputation() const { return *m_pre; }

  /// Completes the elastic term's options for these samples (point or moment integration, per-sample cubature);
  /// `options` holds the scene's /elasticity choices.
  virtual void configure_elastic(energy::ElasticEnergyOptions& options) const = 0;
  /// The material point at rest position `point` with the influences that move it. Throws InputError naming
  /// `where` when the point lies outside the object (more than one voxel from it for frames, outside every
  /// element for the FEM).
  [[nodiscard]] virtual kinematics::PointInfluences point_influences(const Eigen::Vector3d& point,
                                                                     const std::string& where) const = 0;
  /// The influences at the centre of inside voxel `voxel`.
  [[nodiscard]] virtual kinematics::PointInfluences voxel_influences(std::int64_t voxel) const = 0;
  /// The integration points of the boundary faces with outward normal `sign`·e_`axis` whose centre lies in
  /// `box` (metres). Empty when there is none.
  [[nodiscard]] virtual FaceLoadPoints face_load_points(int axis, int sign, const Eigen::AlignedBox3d& box) const = 0;
  /// The DOF carriers a FRAME-method boundary region moves rigidly (each carrier's translation follows the
  /// region's motion at its rest position, its linear part the rotation). Throws InputError naming bc.where when
  /// the region prescribes nothing.
  [[nodiscard]] virtual std::vector<std::int32_t> region_frames(const scenefile::BoundaryConditionSpec& bc) const = 0;
  /// The DOF carriers that the frame named `name` of a fixed_frames condition stands for. Throws InputError
  /// naming `where` for an unknown name or one that holds nothing.
  [[nodiscard]] virtual std::vector<std::int32_t> named_frames(const std::string& name,
                                                               const std::string& where) const = 0;
  /// Whether the carriers have axes worth drawing (affine or quadratic frames; not mesh nodes).
  [[nodiscard]] virtual bool has_frame_axes() const = 0;
  /// How each carrier may move within frame_type() (rigid frames, affine frames of a quadratic model), one entry per
  /// carrier; empty when every carrier takes all the DOFs of its type (the FEMs, frame models without such frames).
  [[nodiscard]] virtual std::vector<placement::FrameMotion> frame_motions() const { return {}; }
  /// The frames' shape functions per voxel (voxel_influences() reads them), or null when the model has none.
  [[nodiscard]] virtual const shape_functions::ShapeFunctions* voxel_shape_functions() const { return nullptr; }
  /// The hexahedral mesh of a finite-element model, or null.
  [[nodiscard]] virtual const fem::HexMesh* hex_mesh() const { return nullptr; }
  /// The elastic term's constant Hessian K when the model precomputes it (the FEMs under the linear law), the
  /// elastic energy then being ½ (q − q₀)ᵀ K (q − q₀); nothing when the elastic energy is integrated over
  /// samples(). With `elements`, K is their sum and the energy is evaluated element by element on each element's
  /// deformation (energy::ElementQuadraticEnergy: no round-off from stiff elements that translate). `options`
  /// holds the scene's /elasticity choices.
  struct ConstantStiffness {
    Eigen::SparseMatrix<double> matrix;
    std::optional<energy::QuadraticElements> elements;
  };
  [[nodiscard]] virtual std::optional<ConstantStiffness>
  constant_stiffness(const energy::ElasticEnergyOptions& /*options*/) const {
    return std::nullopt;
  }
  /// A coarse subspace of the DOFs for the two-level solver (solve::TwoLevelPreconditioner): dof_count() rows,
  /// DOF field ≈ P y; the FEM's is the trilinear field of its mesh (fem::corner_prolongation). Nothing when the
  /// model has none (its systems are small enough to factorise).
  [[nodiscard]] virtual std::optional<Eigen::SparseMatrix<double>> coarse_space() const { return std::nullopt; }

protected:
  Model(const scenefile::Scene& scene, const Precomputation& pre) : m_scene(&scene), m_pre(&pre) {}

  /// Has samples() build the samples with `build` on its first call; `count` and `mode` are what it will build.
  void defer_samples(std::size_t count, quadrature::SampleMode mode, std::function<quadrature::Samples()> build);
  /// Has mass_points() build the mass points with `build` on its first call.
  void defer_mass_points(std::function<energy::MassPoints()> build);

  const scenefile::Scene* m_scene;
  const Precomputation* m_pre;
  kinematics::FrameType m_type = kinematics::FrameType::AFFINE;
  std::vector<Eigen::Vector3d> m_rest_positions;
  mutable quadrature::Samples m_samples;
  mutable energy::MassPoints m_mass_points;
  std::vector<StageTiming> m_timings;

private:
  mutable std::function<quadrature::Samples()> m_build_samples;
  mutable std::function<energy::MassPoints()> m_build_mass_points;
  std::size_t m_deferred_sample_count = 0;
};

/// The model `scene.simulation.model` asks for, built on `pre` (both must outlive it): make_frame_model() for
/// "frames", make_fem_model() for "fem", make_composite_model() for "composite_fem". Throws InputError as the models'
/// constructors do.
[[nodiscard]] std::unique_ptr<Model> make_model(const scenefile::Scene& scene, const Precomputation& pre);

/// The frame model (model/frame_model.cpp): frames of scene.simulation.model.frame_type at the precomputation's
/// frame positions, shape-function influences, the scene's integration samples, voxel mass points. Throws
/// InputError as quadrature::build_samples does; precondition (checked): `pre` has frames.
[[nodiscard]] std::unique_ptr<Model> make_frame_model(const scenefile::Scene& scene, const Precomputation& pre);

/// The reference FEM (model/fem_model.cpp): 20-node hexahedra on the voxels, their nodes as NODE carriers, Gauss
/// points as samples and mass points (consistent mass). Throws InputError for a dynamic analysis with a lumped
/// mass and for /model values fem::build_hex_mesh or fem::gauss_samples reject.
[[nodiscard]] std::unique_ptr<Model> make_fem_model(const scenefile::Scene& scene, const Precomputation& pre);

/// The composite coarse FEM (model/composite_model.cpp): 20-node bricks of /model/coarsening³ voxels, their nodes
/// as NODE carriers, the fine voxels' Gauss points with the bricks' influences as samples and mass points; with
/// the linear law the bricks' stiffness is condensed (or integrated) from the fine voxels' 20-node hexahedra.
/// Throws InputError for a dynamic analysis with a lumped mass, for /model/condensation with a law other than the
/// linear one, and for /model values fem::build_composite_mesh rejects.
[[nodiscard]] std::unique_ptr<Model> make_composite_model(const scenefile::Scene& scene, const Precomputation& pre);

/// The InputError of a point outside the object, naming `where`.
[[noreturn]] void throw_outside(const Eigen::Vector3d& point, const std::string& where);

} // namespace framesim::model

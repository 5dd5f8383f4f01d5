// The reference FEM as a model: mesh, Gauss points, element influences, node sets of regions.
#include "framesim/model/model.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/memory.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/fem/fem_discretization.hpp"
#include "framesim/fem/gauss_rule.hpp"
#include "framesim/fem/hex_assembly.hpp"
#include "framesim/fem/hex_mesh.hpp"

namespace framesim::model {
namespace {

/// The mesh of fem::build_hex_mesh (s³ elements per inside voxel, s = /model/subdivision): its nodes are the DOF
/// carriers (kinematics::FrameType::NODE, x(p) = Σ_a N_a(p) x_a), its Gauss points (n³ per element, n =
/// /model/gauss_points) both the samples and the mass points, so that Σ masses N_a N_b is the consistent mass
/// matrix. Influences are the 20 nodes of the element holding the point.
///
/// Under the linear law the stiffness is assembled element by element (constant_stiffness()), the same matrix as
/// the Gauss points' Hessian, so the samples and the mass points (20 influences per Gauss point, most of the
/// memory of a large mesh) are built only when something asks for them: other laws, inertia, body loads,
/// penalty regions, sample outputs.
class FemModel final : public Model {
public:
  /// Throws InputError for a dynamic analysis with a lumped mass (the 20-node hexahedron has none) and for
  /// /model values fem::build_hex_mesh or fem::gauss_samples reject.
  FemModel(const scenefile::Scene& scene, const Precomputation& pre);

  /// Every Gauss point is a point: no moment integration.
  void configure_elastic(energy::ElasticEnergyOptions& options) const override;
  [[nodiscard]] kinematics::PointInfluences point_influences(const Eigen::Vector3d& point,
                                                             const std::string& where) const override;
  /// point_influences at the voxel's centre.
  [[nodiscard]] kinematics::PointInfluences voxel_influences(std::int64_t voxel) const override;
  /// Gauss points of the element faces (fem::boundary_face_points: consistent nodal loads).
  [[nodiscard]] FaceLoadPoints face_load_points(int axis, int sign, const Eigen::AlignedBox3d& box) const override;
  /// Every node of the voxels whose centre lies in the region: the FEM analogue of a frame sourced on it.
  [[nodiscard]] std::vector<std::int32_t> region_frames(const scenefile::BoundaryConditionSpec& bc) const override;
  /// The nodes of the voxels the user frame `name` is sourced on (its region, or the voxel holding its point);
  /// automatic frames do not exist in a FEM model.
  [[nodiscard]] std::vector<std::int32_t> named_frames(const std::string& name,
                                                       const std::string& where) const override;
  [[nodiscard]] bool has_frame_axes() const override { return false; }
  [[nodiscard]] const fem::HexMesh* hex_mesh() const override { return &m_mesh; }
  /// Under the linear law: Σ_e E_e K(ν_e) of the elements' unit stiffness by the model's Gauss rule
  /// (fem::hex20_unit_stiffness), assembled over the mesh's node adjacency.
  /// Its elements: E_e and the unit stiffness per ν.
  [[nodiscard]] std::optional<ConstantStiffness>
  constant_stiffness(const energy::ElasticEnergyOptions& options) const override;
  /// The trilinear field of the mesh (p-multigrid's coarse level).
  [[nodiscard]] std::optional<Eigen::SparseMatrix<double>> coarse_space() const override {
    return fem::corner_prolongation(m_mesh);
  }

private:
  fem::HexMesh m_mesh;
};

namespace {

/// Bytes per Gauss point held for a nonlinear law: its 20 node influences (112 B each) and its rows of the maps of
/// x and F; as mass points, the influences again (docs/design/014-reference-fem-memory.md's heaptrack figures).
constexpr double GAUSS_SAMPLE_BYTES = 20 * 112 + 1100;
/// Bytes per element of the hexahedral mesh and its construction: node indices, origin and voxel (112 B), about 4
/// nodes of 24 B, the lattice-to-node hash map of the build (~40 B per node), and vector growth.
constexpr double HEX_MESH_BYTES = 480;
constexpr double GAUSS_MASS_BYTES = 20 * 112;
constexpr std::string_view FEM_ADVICE =
    "use a larger /grid/voxel_size, fewer /model/gauss_points, or the linear law (whose FEM keeps no per-point "
    "data), or raise --max-memory";

} // namespace

FemModel::FemModel(const scenefile::Scene& scene, const Precomputation& pre) : Model(scene, pre) {
  const scenefile::SimulationSpec& spec = scene.simulation;
  const auto start = std::chrono::steady_clock::now();
  if (spec.analysis.kind == scenefile::AnalysisSpec::Kind::DYNAMIC &&
      spec.analysis.mass != energy::MassLumping::CONSISTENT)
    throw InputError(fmt::format("{}: /analysis/mass: the FEM needs \"consistent\" mass (row sums of the 20-node "
                                 "hexahedron's mass matrix are negative at its corners, so it has no lumped form)",
                                 scene.file.string()));
  const double elements = static_cast<double>(pre.material.inside_count()) * spec.model.subdivision *
                          spec.model.subdivision * spec.model.subdivision;
  require_memory(fmt::format("the FEM mesh of {:.3g} 20-node hexahedra", elements), elements * HEX_MESH_BYTES,
                 "use a larger /grid/voxel_size or /model/subdivision 1, or the composite FEM (/model/kind "
                 "\"composite_fem\", bricks of several voxels), or raise --max-memory");
  m_mesh = fem::build_hex_mesh(pre.material, spec.model.subdivision);
  m_type = kinematics::FrameType::NODE;
  m_rest_positions = m_mesh.nodes;
  const int n = spec.model.gauss_points;
  fem::hex_gauss_rule(n); // rejects a bad /model/gauss_points now, not at the first use of the samples
  const double points = static_cast<double>(m_mesh.elements.size()) * n * n * n;
  defer_samples(m_mesh.elements.size() * static_cast<std::size_t>(n * n * n), quadrature::SampleMode::VOXEL,
                [this, n, points] {
                  require_memory(fmt::format("the FEM's {:.3g} Gauss points as samples", points),
                                 points * GAUSS_SAMPLE_BYTES, FEM_ADVICE);
                  return fem::gauss_samples(m_mesh, m_pre->material, n);
                });
  defer_mass_points([this, n, points] {
    require_memory(fmt::format("the FEM's {:.3g} Gauss points as mass points", points), points * GAUSS_MASS_BYTES,
                   FEM_ADVICE);
    return fem::fem_mass_points(m_mesh, m_pre->material, n);
  });
  m_timings.push_back({"mesh", seconds_since(start)});
  logger().info("FEM: {} 20-node hexahedra ({} per voxel), {} nodes, {} Gauss points", m_mesh.elements.size(),
                spec.model.subdivision * spec.model.subdivision * spec.model.subdivision, m_mesh.nodes.size(),
                sample_count());
}

void FemModel::configure_elastic(energy::ElasticEnergyOptions& options) const {
  options.moment_integration = false;
}

kinematics::PointInfluences FemModel::point_influences(const Eigen::Vector3d& point, const std::string& where) const {
  const std::optional<fem::ElementPoint> located = fem::locate(m_mesh, point);
  if (!located)
    throw_outside(point, where);
  return {point, fem::fem_point_influences(m_mesh, *located)};
}

kinematics::PointInfluences FemModel::voxel_influences(std::int64_t voxel) const {
  return point_influences(m_pre->material.grid.centre(voxel), "voxel centre");
}

std::optional<Model::ConstantStiffness>
FemModel::constant_stiffness(const energy::ElasticEnergyOptions& options) const {
  if (options.law != constitutive::LawKind::LINEAR)
    return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  const material::MaterialImage& material = m_pre->material;
  const int n = m_scene->simulation.model.gauss_points;
  ConstantStiffness out;
  energy::QuadraticElements& el = out.elements.emplace();
  el.nodes_per_element = fem::HEX20_NODES;
  el.nodes.reserve(m_mesh.elements.size() * fem::HEX20_NODES);
  std::vector<double> ratios;
  for (std::size_t e = 0; e < m_mesh.elements.size(); ++e) {
    el.nodes.insert(el.nodes.end(), m_mesh.elements[e].begin(), m_mesh.elements[e].end());
    const auto v = static_cast<std::size_t>(m_mesh.element_voxel[e]);
    const double nu = material.poisson_ratio[v];
    auto it = std::find(ratios.begin(), ratios.end(), nu);
    if (it == ratios.end()) {
      ratios.push_back(nu);
      el.references.emplace_back(fem::hex20_unit_stiffness(m_mesh.element_size, nu, n));
      it = ratios.end() - 1;
    }
    el.reference.push_back(static_cast<std::int32_t>(it - ratios.begin()));
    el.scale.push_back(material.youngs_modulus[v]);
  }
  // The assembled sum of the same element matrices (fem::linear_stiffness's, without computing them again).
  out.matrix = fem::assemble_elements(
      m_mesh,
      [&](std::int32_t e, fem::ElementMatrix& Ke) {
        const auto u = static_cast<std::size_t>(e);
        Ke = el.scale[u] * el.references[static_cast<std::size_t>(el.reference[u])];
      },
      fem::Triangles::BOTH);
  logger().info("FEM: linear stiffness of {} elements assembled, {} entries, {:.2f} s", m_mesh.elements.size(),
                out.matrix.nonZeros(), seconds_since(start));
  return out;
}

FaceLoadPoints FemModel::face_load_points(int axis, int sign, const Eigen::AlignedBox3d& box) const {
  fem::FacePoints face =
      fem::boundary_face_points(m_mesh, m_pre->material, axis, sign, box, m_scene->simulation.model.gauss_points);
  return {std::move(face.points), std::move(face.areas)};
}

std::vector<std::int32_t> FemModel::region_frames(const scenefile::BoundaryConditionSpec& bc) const {
  std::vector<std::int32_t> nodes = fem::nodes_of_voxels_in(m_mesh, bc.box);
  if (nodes.empty())
    throw InputError(fmt::format("{}: the region holds no voxel centre of the object", bc.where));
  return nodes;
}

std::vector<std::int32_t> FemModel::named_frames(const std::string& name, const std::string& where) const {
  for (const placement::FrameSource& source : m_scene->user_frames) {
    if (source.name != name)
      continue;
    std::vector<std::int32_t> nodes;
    if (source.kind == placement::FrameSource::Kind::REGION) {
      nodes = fem::nodes_of_voxels_in(m_mesh, source.box);
    } else {
      const std::optional<fem::ElementPoint> located = fem::locate(m_mesh, source.point);
      if (!located)
        throw InputError(fmt::format("{}: frame '{}' lies outside the object", where, name));
      const Eigen::Vector3d c =
          m_pre->material.grid.centre(m_mesh.element_voxel[static_cast<std::size_t>(located->element)]);
      nodes = fem::nodes_of_voxels_in(m_mesh, Eigen::AlignedBox3d(c, c));
    }
    if (nodes.empty())
      throw InputError(fmt::format("{}: frame '{}' holds no element of the FEM mesh", where, name));
    return nodes;
  }
  throw InputError(fmt::format("{}: no user frame named '{}' (a FEM model has only the scene's user frames; "
                               "automatic frames do not exist in it)",
                               where, name));
}

} // namespace

std::unique_ptr<Model> make_fem_model(const scenefile::Scene& scene, const Precomputation& pre) {
  return std::make_unique<FemModel>(scene, pre);
}

} // namespace framesim::model

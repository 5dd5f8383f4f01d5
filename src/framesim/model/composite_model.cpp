// The composite coarse FEM as a model: bricks of fine voxels, their nodes, the fine voxels' Gauss points.
#include <chrono>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/fem/composite_mesh.hpp"
#include "framesim/fem/composite_stiffness.hpp"
#include "framesim/model/model.hpp"

namespace framesim::model {
namespace {

/// The bricks of fem::build_composite_mesh (/model/coarsening, /model/coarse_offset): their nodes are the DOF
/// carriers (kinematics::FrameType::NODE), the n³ Gauss points of every inside fine voxel (n = /model/gauss_points)
/// the samples and mass points, with the influences of the voxel's brick. Under the linear law the elastic term
/// is the bricks' precomputed stiffness (fem::composite_stiffness: condensed unless /model/condensation is false,
/// then integrated); under other laws the samples integrate the fine material against the bricks' field.
class CompositeModel final : public Model {
public:
  CompositeModel(const scenefile::Scene& scene, const Precomputation& pre);

  void configure_elastic(energy::ElasticEnergyOptions& options) const override;
  [[nodiscard]] kinematics::PointInfluences point_influences(const Eigen::Vector3d& point,
                                                             const std::string& where) const override;
  [[nodiscard]] kinematics::PointInfluences voxel_influences(std::int64_t voxel) const override;
  [[nodiscard]] FaceLoadPoints face_load_points(int axis, int sign, const Eigen::AlignedBox3d& box) const override;
  /// The brick nodes in the closed extent of the region's voxels (fem::composite_nodes_in).
  [[nodiscard]] std::vector<std::int32_t> region_frames(const scenefile::BoundaryConditionSpec& bc) const override;
  /// A user frame on a region: that region's nodes; on a point: the 20 nodes of the brick holding it.
  [[nodiscard]] std::vector<std::int32_t> named_frames(const std::string& name,
                                                       const std::string& where) const override;
  [[nodiscard]] bool has_frame_axes() const override { return false; }
  [[nodiscard]] const fem::HexMesh* hex_mesh() const override { return &m_mesh.coarse; }
  [[nodiscard]] std::optional<ConstantStiffness>
  constant_stiffness(const energy::ElasticEnergyOptions& options) const override;

private:
  /// The InputError of a region that holds no brick node, naming `where`.
  [[noreturn]] void throw_no_node(const std::string& where) const;

  fem::CompositeMesh m_mesh;
};

CompositeModel::CompositeModel(const scenefile::Scene& scene, const Precomputation& pre) : Model(scene, pre) {
  const scenefile::SimulationSpec& spec = scene.simulation;
  const auto start = std::chrono::steady_clock::now();
  if (spec.analysis.kind == scenefile::AnalysisSpec::Kind::DYNAMIC &&
      spec.analysis.mass != energy::MassLumping::CONSISTENT)
    throw InputError(fmt::format("{}: /analysis/mass: the composite FEM needs \"consistent\" mass (its 20-node "
                                 "bricks have no positive lumped mass)",
                                 scene.file.string()));
  if (spec.model.condensation.value_or(false) && spec.elasticity.law != constitutive::LawKind::LINEAR)
    throw InputError(fmt::format("{}: /model/condensation condenses the bricks' linear stiffness; with /elasticity/law "
                                 "\"{}\" set it to false (the fine material is then integrated against the bricks' "
                                 "field) or use the linear law",
                                 scene.file.string(), constitutive::to_string(spec.elasticity.law)));
  m_mesh = fem::build_composite_mesh(pre.material, spec.model.coarsening, spec.model.coarse_offset);
  m_type = kinematics::FrameType::NODE;
  m_rest_positions = m_mesh.coarse.nodes;
  m_samples = fem::composite_gauss_samples(m_mesh, pre.material, spec.model.gauss_points);
  m_mass_points = fem::composite_mass_points(m_samples);
  m_timings.push_back({"mesh", seconds_since(start)});
  logger().info("composite FEM: {} 20-node bricks of {}³ voxels, {} nodes, {} Gauss points",
                m_mesh.coarse.elements.size(), spec.model.coarsening, m_mesh.coarse.nodes.size(), m_samples.size());
}

void CompositeModel::configure_elastic(energy::ElasticEnergyOptions& options) const {
  options.moment_integration = false;
}

kinematics::PointInfluences CompositeModel::point_influences(const Eigen::Vector3d& point,
                                                             const std::string& where) const {
  const std::optional<fem::ElementPoint> located = fem::composite_locate(m_mesh, m_pre->material, point);
  if (!located)
    throw_outside(point, where);
  return {point, fem::fem_point_influences(m_mesh.coarse, *located)};
}

kinematics::PointInfluences CompositeModel::voxel_influences(std::int64_t voxel) const {
  return point_influences(m_pre->material.grid.centre(voxel), "voxel centre");
}

FaceLoadPoints CompositeModel::face_load_points(int axis, int sign, const Eigen::AlignedBox3d& box) const {
  fem::FacePoints face = fem::composite_face_points(m_mesh, m_pre->material, axis, sign, box,
                                                    std::max(2, m_scene->simulation.model.gauss_points));
  return {std::move(face.points), std::move(face.areas)};
}

void CompositeModel::throw_no_node(const std::string& where) const {
  throw InputError(fmt::format("{}: the region holds no node of the composite FEM's bricks ({} voxels per edge): it "
                               "lies inside a brick; set /model/coarse_offset so that a brick boundary lies on it, "
                               "or a smaller /model/coarsening",
                               where, m_mesh.coarsening));
}

std::vector<std::int32_t> CompositeModel::region_frames(const scenefile::BoundaryConditionSpec& bc) const {
  const std::vector<std::int32_t> nodes = fem::composite_nodes_in(m_mesh, m_pre->material, bc.box);
  if (nodes.empty()) {
    for (std::int64_t v = 0; v < m_pre->material.grid.voxel_count(); ++v)
      if (m_pre->material.inside[static_cast<std::size_t>(v)] && bc.box.contains(m_pre->material.grid.centre(v)))
        throw_no_node(bc.where);
    throw InputError(fmt::format("{}: the region holds no voxel centre of the object", bc.where));
  }
  return nodes;
}

std::vector<std::int32_t> CompositeModel::named_frames(const std::string& name, const std::string& where) const {
  for (const placement::FrameSource& source : m_scene->user_frames) {
    if (source.name != name)
      continue;
    if (source.kind == placement::FrameSource::Kind::REGION) {
      std::vector<std::int32_t> nodes = fem::composite_nodes_in(m_mesh, m_pre->material, source.box);
      if (nodes.empty())
        throw_no_node(fmt::format("{}: frame '{}'", where, name));
      return nodes;
    }
    const std::optional<fem::ElementPoint> located = fem::composite_locate(m_mesh, m_pre->material, source.point);
    if (!located)
      throw InputError(fmt::format("{}: frame '{}' lies outside the object", where, name));
    const auto& element = m_mesh.coarse.elements[static_cast<std::size_t>(located->element)];
    std::vector<std::int32_t> nodes(element.begin(), element.end());
    std::sort(nodes.begin(), nodes.end());
    return nodes;
  }
  throw InputError(fmt::format("{}: no user frame named '{}' (a composite FEM has only the scene's user frames; "
                               "automatic frames do not exist in it)",
                               where, name));
}

std::optional<Model::ConstantStiffness>
CompositeModel::constant_stiffness(const energy::ElasticEnergyOptions& options) const {
  if (options.law != constitutive::LawKind::LINEAR)
    return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  const bool condensed = m_scene->simulation.model.condensed(options.law);
  std::vector<fem::ElementMatrix> bricks;
  ConstantStiffness out;
  out.matrix = fem::composite_stiffness(
      m_mesh, m_pre->material, condensed ? fem::CompositeStiffness::CONDENSED : fem::CompositeStiffness::INTEGRATED,
      &bricks);
  energy::QuadraticElements& el = out.elements.emplace();
  el.nodes_per_element = fem::HEX20_NODES;
  for (std::size_t e = 0; e < bricks.size(); ++e) {
    el.nodes.insert(el.nodes.end(), m_mesh.coarse.elements[e].begin(), m_mesh.coarse.elements[e].end());
    el.scale.push_back(1.0);
    el.reference.push_back(static_cast<std::int32_t>(e));
    el.references.emplace_back(bricks[e]);
  }
  logger().info("composite FEM: {} brick stiffness from {} fine voxels in {:.2f} s",
                condensed ? "condensed" : "integrated", m_pre->material.inside_count(), seconds_since(start));
  return out;
}

} // namespace

std::unique_ptr<Model> make_composite_model(const scenefile::Scene& scene, const Precomputation& pre) {
  return std::make_unique<CompositeModel>(scene, pre);
}

} // namespace framesim::model

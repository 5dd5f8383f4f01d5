#include "core/view_surface.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "framesim/constitutive/stress_measures.hpp"
#include "framesim/core/error.hpp"
#include "framesim/geometry/boundary_surface.hpp"

namespace framesim::viewer {

std::string_view to_string(ColourField field) {
  switch (field) {
  case ColourField::NONE:
    return "material";
  case ColourField::YOUNGS_MODULUS:
    return "Young's modulus E [Pa]";
  case ColourField::VON_MISES:
    return "von Mises stress [Pa]";
  case ColourField::FRAME_WEIGHT:
    return "weight of the selected frame";
  case ColourField::VORONOI:
    return "Voronoi cells";
  }
  return "?";
}

bool is_categorical(ColourField field) {
  return field == ColourField::VORONOI;
}

namespace {

/// The inside voxel holding `p`, else the nearest inside voxel centre among the 27 around it, else −1.
std::int64_t voxel_near(const material::MaterialImage& material, const Eigen::Vector3d& p) {
  const geometry::VoxelGrid& grid = material.grid;
  const Eigen::Vector3i ijk = grid.voxel_of(p);
  if (grid.contains(ijk) && material.inside[static_cast<std::size_t>(grid.index(ijk))] != 0)
    return grid.index(ijk);
  std::int64_t best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i n = ijk + Eigen::Vector3i(dx, dy, dz);
        if (!grid.contains(n) || material.inside[static_cast<std::size_t>(grid.index(n))] == 0)
          continue;
        const double d = (grid.centre(n) - p).squaredNorm();
        if (d < best_distance) {
          best_distance = d;
          best = grid.index(n);
        }
      }
  return best;
}

} // namespace

ViewSurface::ViewSurface(const simulation::Simulation& simulation)
    : m_sim(&simulation), m_frame_count(static_cast<int>(simulation.model().rest_positions().size())) {
  const model::Precomputation& pre = simulation.precomputation();
  const auto& meshes = simulation.spec().output.meshes;
  // An embedded mesh needs influences up to a voxel outside the object, which the voxel shape functions give.
  if (!meshes.empty() && simulation.model().voxel_shape_functions() != nullptr) {
    const scenefile::OutputMeshSpec& mesh = meshes.front();
    m_source = "mesh '" + mesh.name + "'";
    m_rest = mesh.mesh->vertices;
    m_triangles = mesh.mesh->triangles;
    for (const Eigen::Vector3d& v : m_rest)
      m_vertex_voxel.push_back(voxel_near(pre.material, v));
  } else {
    m_source = "voxel boundary";
    const geometry::BoundarySurface surface = geometry::boundary_surface(pre.material.grid, pre.material.inside);
    if (surface.size() == 0)
      throw InputError("the scene has no inside voxels: nothing to show");
    m_rest = surface.vertices;
    m_vertex_voxel.assign(m_rest.size(), -1);
    for (std::size_t q = 0; q < surface.size(); ++q) {
      const auto& quad = surface.quads[q];
      m_triangles.push_back({quad[0], quad[1], quad[2]});
      m_triangles.push_back({quad[0], quad[2], quad[3]});
      for (std::int32_t v : quad)
        if (m_vertex_voxel[static_cast<std::size_t>(v)] < 0)
          m_vertex_voxel[static_cast<std::size_t>(v)] = surface.quad_voxel[q];
    }
  }
  // Influences: the model's at the vertex; a mesh vertex the model cannot place (beyond the material) takes those
  // of its voxel.
  m_influences.reserve(m_rest.size());
  for (std::size_t v = 0; v < m_rest.size(); ++v) {
    try {
      m_influences.push_back(simulation.model().point_influences(m_rest[v], "surface vertex"));
    } catch (const InputError&) {
      if (m_vertex_voxel[v] < 0)
        throw InputError(fmt::format("{}: vertex {} at ({:g}, {:g}, {:g}) lies farther than one voxel from the "
                                     "material",
                                     m_source, v, m_rest[v].x(), m_rest[v].y(), m_rest[v].z()));
      kinematics::PointInfluences voxel = simulation.model().voxel_influences(m_vertex_voxel[v]);
      voxel.rest_position = m_rest[v];
      m_influences.push_back(std::move(voxel));
    }
  }
  m_vertex_map = simulation.skinning_map(m_influences, kinematics::MapOrder::POINT);

  std::map<std::int64_t, std::int32_t> slot;
  std::vector<kinematics::PointInfluences> voxels;
  const auto law = simulation.spec().elasticity.law;
  for (std::int64_t voxel : m_vertex_voxel) {
    if (voxel < 0) {
      m_vertex_slot.push_back(-1);
      continue;
    }
    const auto [it, added] = slot.try_emplace(voxel, static_cast<std::int32_t>(voxels.size()));
    if (added) {
      voxels.push_back(simulation.model().voxel_influences(voxel));
      const auto i = static_cast<std::size_t>(voxel);
      m_voxel_laws.push_back(constitutive::ConstitutiveLaw::from_youngs_modulus(law, pre.material.youngs_modulus[i],
                                                                                pre.material.poisson_ratio[i]));
    }
    m_vertex_slot.push_back(it->second);
  }
  m_voxel_map = simulation.skinning_map(voxels, kinematics::MapOrder::DEFORMATION_GRADIENT);
}

std::vector<Eigen::Vector3d> ViewSurface::positions(const Eigen::VectorXd& q) const {
  return m_vertex_map.points(q);
}

std::vector<double> ViewSurface::field(ColourField field, const Eigen::VectorXd& q, int frame) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(m_rest.size(), 0.0);
  const model::Precomputation& pre = m_sim->precomputation();
  switch (field) {
  case ColourField::NONE:
    break;
  case ColourField::YOUNGS_MODULUS:
    for (std::size_t v = 0; v < out.size(); ++v)
      out[v] = m_vertex_voxel[v] < 0 ? nan : pre.material.youngs_modulus[static_cast<std::size_t>(m_vertex_voxel[v])];
    break;
  case ColourField::VON_MISES: {
    const std::vector<double> stress =
        constitutive::von_mises_stresses(m_voxel_map.deformation_gradients(q), m_voxel_laws);
    const double scale = m_sim->stiffness_scale();
    for (std::size_t v = 0; v < out.size(); ++v)
      out[v] = m_vertex_slot[v] < 0 ? nan : scale * stress[static_cast<std::size_t>(m_vertex_slot[v])];
    break;
  }
  case ColourField::FRAME_WEIGHT:
    for (std::size_t v = 0; v < out.size(); ++v)
      for (const shape_functions::Influence& influence : m_influences[v].influences)
        if (influence.frame == frame)
          out[v] += influence.weight;
    break;
  case ColourField::VORONOI:
    for (std::size_t v = 0; v < out.size(); ++v) {
      const std::int64_t voxel = m_vertex_voxel[v];
      out[v] = voxel < 0 || pre.voronoi.label.empty()
                   ? nan
                   : static_cast<double>(pre.voronoi.label[static_cast<std::size_t>(voxel)]);
    }
    break;
  }
  return out;
}

} // namespace framesim::viewer

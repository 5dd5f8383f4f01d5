#include "framesim/output/embedded_mesh.hpp"

#include <atomic>
#include <optional>

#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"

namespace framesim::output {

EmbeddedMesh::EmbeddedMesh(const simulation::Simulation& simulation, geometry::TriangleMesh rest, std::string name,
                           std::string where)
    : m_sim(&simulation), m_name(std::move(name)), m_rest(std::move(rest)) {
  if (m_rest.vertices.empty() || m_rest.triangles.empty())
    throw InputError(fmt::format("{}: the mesh has {} vertices and {} triangles; an embedded mesh needs both", where,
                                 m_rest.vertex_count(), m_rest.triangle_count()));
  const std::size_t n = m_rest.vertex_count();
  std::vector<kinematics::PointInfluences> points(n);
  std::vector<std::optional<std::string>> failures(n);
  std::atomic<std::int64_t> outside{0};
  const material::MaterialImage& material = simulation.precomputation().material;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t v = range.begin(); v < range.end(); ++v) {
      const Eigen::Vector3d& p = m_rest.vertices[v];
      const std::optional<std::int64_t> voxel = material.grid.find_voxel(p);
      if (!voxel || material.inside[static_cast<std::size_t>(*voxel)] == 0)
        outside.fetch_add(1, std::memory_order_relaxed);
      try {
        points[v] = simulation.model().point_influences(p, fmt::format("{}: vertex {}", where, v));
      } catch (const InputError& e) {
        failures[v] = e.what();
      }
    }
  });
  for (std::size_t v = 0; v < n; ++v)
    if (failures[v])
      throw InputError(fmt::format("{} (refine the grid or add a margin so the voxelised material reaches every "
                                   "vertex of the mesh)",
                                   *failures[v]));
  m_outside = outside.load();
  m_map = simulation.skinning_map(points, kinematics::MapOrder::POINT);
}

std::vector<Eigen::Vector3d> EmbeddedMesh::positions(const Eigen::VectorXd& q) const {
  if (!m_sim->has_fine_field())
    return m_map.points(q);
  std::vector<Eigen::Vector3d> x = m_sim->displacements_at(
      q, m_rest.vertices, [&](std::size_t v) { return fmt::format("mesh '{}': vertex {}", m_name, v); });
  for (std::size_t v = 0; v < x.size(); ++v)
    x[v] += m_rest.vertices[v];
  return x;
}

geometry::TriangleMesh EmbeddedMesh::deformed(const Eigen::VectorXd& q) const {
  geometry::TriangleMesh out;
  out.vertices = positions(q);
  out.triangles = m_rest.triangles;
  return out;
}

} // namespace framesim::output

// The contact stage of a scene: obstacles, collision points and the automatic parameters.
#include "framesim/simulation/contact_model.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "framesim/contact/mesh_obstacle.hpp"
#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/geometry/boundary_surface.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::simulation {

namespace {

/// The frame-independent map of `points` (rest positions with their influences).
contact::CollisionPoints collision_points(const Simulation& simulation, std::vector<Eigen::Vector3d> rest,
                                          std::vector<double> areas, const std::string& where) {
  std::vector<kinematics::PointInfluences> influences(rest.size());
  tbb::parallel_for(std::size_t{0}, rest.size(), [&](std::size_t p) {
    influences[p] = simulation.model().point_influences(rest[p], fmt::format("{}: collision point {}", where, p));
  });
  contact::CollisionPoints points;
  points.map = kinematics::LinearMap(simulation.model().frame_type(), simulation.model().rest_positions(), influences,
                                     kinematics::MapOrder::POINT);
  points.areas = std::move(areas);
  return points;
}

} // namespace

std::shared_ptr<contact::Obstacle> make_obstacle(const scenefile::ObstacleSpec& spec) {
  std::shared_ptr<contact::Obstacle> obstacle;
  try {
    switch (spec.kind) {
    case contact::ObstacleKind::PLANE:
      obstacle = std::make_shared<contact::PlaneObstacle>(spec.point, spec.normal);
      break;
    case contact::ObstacleKind::SPHERE:
      obstacle = std::make_shared<contact::SphereObstacle>(spec.centre, spec.radius);
      break;
    case contact::ObstacleKind::BOX:
      obstacle = std::make_shared<contact::BoxObstacle>(spec.centre, spec.half_extents, spec.rotation);
      break;
    case contact::ObstacleKind::CAPSULE:
      obstacle = std::make_shared<contact::CapsuleObstacle>(spec.a, spec.b, spec.radius);
      break;
    case contact::ObstacleKind::MESH: {
      FRAMESIM_CHECK(spec.mesh != nullptr, "{}: mesh obstacle without a mesh", spec.where);
      const double extent = spec.mesh->bounds().sizes().maxCoeff();
      const double cell = spec.cell > 0.0 ? spec.cell : extent / 48.0;
      obstacle = std::make_shared<contact::MeshObstacle>(*spec.mesh, cell);
      break;
    }
    }
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", spec.where, e.what()));
  }
  obstacle->set_motion(spec.motion);
  return obstacle;
}

contact::ContactSurface boundary_contact_surface(const Simulation& simulation, int subdivision) {
  FRAMESIM_CHECK(subdivision >= 1, "subdivision {}", subdivision);
  const material::MaterialImage& material = simulation.precomputation().material;
  const geometry::BoundarySurface surface = geometry::boundary_surface(material.grid, material.inside);
  const geometry::VoxelGrid& grid = material.grid;
  // Points on the lattice of spacing voxel/subdivision: integer keys make shared points exact.
  const Eigen::Vector3d step = grid.spacing / static_cast<double>(subdivision);
  std::unordered_map<std::uint64_t, std::int32_t> index;
  std::vector<Eigen::Vector3d> rest;
  std::vector<double> areas;
  std::vector<std::array<std::int32_t, 3>> triangles;
  const int s = subdivision;
  std::vector<std::int32_t> local(static_cast<std::size_t>((s + 1) * (s + 1)));
  for (std::size_t q = 0; q < surface.size(); ++q) {
    const int axis = surface.quad_normal[q] / 2;
    const bool positive = surface.quad_normal[q] % 2 != 0;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    Eigen::Vector3d low = surface.vertices[static_cast<std::size_t>(surface.quads[q][0])];
    for (std::int32_t c : surface.quads[q])
      low = low.cwiseMin(surface.vertices[static_cast<std::size_t>(c)]);
    const double sub_area = step[u] * step[v];
    for (int i = 0; i <= s; ++i)
      for (int j = 0; j <= s; ++j) {
        Eigen::Vector3d p = low;
        p[u] += i * step[u];
        p[v] += j * step[v];
        // Each sub-face corner takes a quarter of each of the (up to 4) sub-faces of this face around it.
        const double share = ((i == 0 || i == s) ? 0.5 : 1.0) * ((j == 0 || j == s) ? 0.5 : 1.0) * sub_area;
        const Eigen::Vector3d lattice = ((p - grid.origin).array() / step.array()).round();
        const std::uint64_t key = (static_cast<std::uint64_t>(lattice.x() + 1) << 42) |
                                  (static_cast<std::uint64_t>(lattice.y() + 1) << 21) |
                                  static_cast<std::uint64_t>(lattice.z() + 1);
        const auto [it, inserted] = index.emplace(key, static_cast<std::int32_t>(rest.size()));
        if (inserted) {
          rest.push_back(p);
          areas.push_back(share);
        } else {
          areas[static_cast<std::size_t>(it->second)] += share;
        }
        local[static_cast<std::size_t>(i * (s + 1) + j)] = it->second;
      }
    // Two triangles per sub-face, counter-clockwise seen from outside (e_u × e_v = e_axis).
    const auto at = [&](int i, int j) { return local[static_cast<std::size_t>(i * (s + 1) + j)]; };
    for (int i = 0; i < s; ++i)
      for (int j = 0; j < s; ++j) {
        if (positive) {
          triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
          triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        } else {
          triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
          triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
        }
      }
  }
  contact::ContactSurface out;
  out.points = collision_points(simulation, std::move(rest), std::move(areas), "the voxel boundary");
  out.triangles = std::move(triangles);
  return out;
}

contact::CollisionPoints boundary_collision_points(const Simulation& simulation, int subdivision) {
  return boundary_contact_surface(simulation, subdivision).points;
}

contact::ContactSurface mesh_contact_surface(const Simulation& simulation, const geometry::TriangleMesh& mesh,
                                             const std::string& where) {
  std::vector<double> areas(mesh.vertex_count(), 0.0);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const double third = (b - a).cross(c - a).norm() / 6.0;
    for (std::int32_t v : t)
      areas[static_cast<std::size_t>(v)] += third;
  }
  // Vertices no triangle with an area uses are dropped; the triangles are renumbered.
  std::vector<std::int32_t> renumber(areas.size(), -1);
  std::vector<Eigen::Vector3d> rest;
  std::vector<double> kept;
  for (std::size_t v = 0; v < areas.size(); ++v)
    if (areas[v] > 0.0) {
      renumber[v] = static_cast<std::int32_t>(rest.size());
      rest.push_back(mesh.vertices[v]);
      kept.push_back(areas[v]);
    }
  if (rest.empty())
    throw InputError(fmt::format("{}: the collision mesh has no triangle with an area", where));
  contact::ContactSurface out;
  for (const auto& t : mesh.triangles) {
    const std::array<std::int32_t, 3> r = {renumber[static_cast<std::size_t>(t[0])],
                                           renumber[static_cast<std::size_t>(t[1])],
                                           renumber[static_cast<std::size_t>(t[2])]};
    if (r[0] >= 0 && r[1] >= 0 && r[2] >= 0)
      out.triangles.push_back(r);
  }
  out.points = collision_points(simulation, std::move(rest), std::move(kept), where);
  return out;
}

contact::ContactSurface contact_surface(const Simulation& simulation, const scenefile::ContactSpec& spec) {
  if (!simulation.dual_quaternion_frames().empty())
    throw InputError(fmt::format("{}: contact cannot be combined with /model/blending \"dual_quaternion\": the "
                                 "collision points move by linear blending",
                                 spec.where));
  if (spec.points.source == scenefile::CollisionPointsSpec::Source::BOUNDARY)
    return boundary_contact_surface(simulation, spec.points.subdivision);
  const std::vector<scenefile::OutputMeshSpec>& meshes = simulation.spec().output.meshes;
  const auto it = std::find_if(meshes.begin(), meshes.end(), [&](const scenefile::OutputMeshSpec& m) {
    return spec.points.mesh.empty() || m.name == spec.points.mesh;
  });
  if (it == meshes.end())
    throw InputError(fmt::format("{}/points/mesh: no output mesh named \"{}\" (/output/meshes or a mesh shape)",
                                 spec.where, spec.points.mesh));
  return mesh_contact_surface(simulation, *it->mesh, spec.where + "/points");
}

contact::CollisionPoints mesh_collision_points(const Simulation& simulation, const geometry::TriangleMesh& mesh,
                                               const std::string& where) {
  return mesh_contact_surface(simulation, mesh, where).points;
}

contact::ContactParameters contact_parameters(const scenefile::ContactSpec& spec, const Simulation& simulation) {
  const material::MaterialImage& material = simulation.precomputation().material;
  Eigen::AlignedBox3d box;
  double sum_e = 0.0;
  std::int64_t count = 0;
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v)
    if (material.inside[static_cast<std::size_t>(v)] != 0) {
      const Eigen::Vector3d c = material.grid.centre(v);
      box.extend(c - 0.5 * material.grid.spacing);
      box.extend(c + 0.5 * material.grid.spacing);
      sum_e += material.youngs_modulus[static_cast<std::size_t>(v)];
      ++count;
    }
  FRAMESIM_CHECK(count > 0, "contact on an object without inside voxels");
  contact::ContactParameters p;
  p.dhat = spec.dhat > 0.0 ? spec.dhat : 1e-3 * box.diagonal().norm();
  p.stiffness = spec.stiffness > 0.0 ? spec.stiffness : 0.1 * (sum_e / static_cast<double>(count)) / p.dhat;
  p.friction_smoothing = spec.friction_smoothing > 0.0 ? spec.friction_smoothing : 1e-2 * p.dhat;
  return p;
}

std::shared_ptr<contact::ObstacleContactEnergy> build_obstacle_contact(const Simulation& simulation) {
  const scenefile::ContactSpec& spec = simulation.spec().contact;
  FRAMESIM_CHECK(spec.enabled(), "build_obstacle_contact without obstacles");
  std::vector<contact::ObstacleContact> obstacles;
  for (const scenefile::ObstacleSpec& o : spec.obstacles)
    obstacles.push_back({make_obstacle(o), o.friction.value_or(spec.friction)});
  contact::CollisionPoints points = contact_surface(simulation, spec).points;
  const contact::ContactParameters parameters = contact_parameters(spec, simulation);
  logger().info("contact: {} collision points, {} obstacles, dhat {:.3g} m, stiffness {:.3g} Pa/m", points.size(),
                obstacles.size(), parameters.dhat, parameters.stiffness);
  return std::make_shared<contact::ObstacleContactEnergy>(std::move(points), std::move(obstacles), parameters);
}

} // namespace framesim::simulation

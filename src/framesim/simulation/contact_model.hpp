#pragma once
/// The contact stage composed for one body: obstacles, collision points and the defaults of the contact model.
#include <memory>
#include <string>
#include <vector>

#include "framesim/contact/collision_points.hpp"
#include "framesim/contact/contact_surface.hpp"
#include "framesim/contact/obstacle.hpp"
#include "framesim/contact/obstacle_contact_energy.hpp"
#include "framesim/geometry/triangle_mesh.hpp"
#include "framesim/scenefile/contact_spec.hpp"

namespace framesim::simulation {

class Simulation;

/// The obstacle of `spec` (its rest geometry and motion). Mesh obstacles build their signed distance grid here:
/// `spec.cell`, or 1/48 of the mesh's largest extent when 0. Throws InputError naming spec.where for degenerate
/// geometry.
std::shared_ptr<contact::Obstacle> make_obstacle(const scenefile::ObstacleSpec& spec);

/// Collision points on the voxel boundary of `simulation`'s object: the corners of every boundary face, each
/// face split `subdivision` × `subdivision` (points shared by faces once), each standing for the area of its
/// share of the faces around it (Σ areas = the boundary's area). Influences are evaluated in parallel.
contact::CollisionPoints boundary_collision_points(const Simulation& simulation, int subdivision);

/// The same points with the boundary faces' sub-faces as triangles (two each, outward): the body's surface for
/// body–body contact.
contact::ContactSurface boundary_contact_surface(const Simulation& simulation, int subdivision);

/// The collision surface /contact/points selects (the voxel boundary, or an output mesh's vertices and
/// triangles); dof_offset 0. Throws InputError naming the key for an unknown mesh.
contact::ContactSurface contact_surface(const Simulation& simulation, const scenefile::ContactSpec& spec);

/// The collision surface of `mesh`'s vertices and triangles (vertices without area dropped, triangles renumbered).
contact::ContactSurface mesh_contact_surface(const Simulation& simulation, const geometry::TriangleMesh& mesh,
                                             const std::string& where);

/// Collision points at the vertices of `mesh` (metres, rest), each with a third of the area of its triangles.
/// Throws InputError naming `where` for a vertex outside the object or a mesh without area.
contact::CollisionPoints mesh_collision_points(const Simulation& simulation, const geometry::TriangleMesh& mesh,
                                               const std::string& where);

/// The contact model's parameters with the automatic values of docs/scene-format.md "/contact" filled in from
/// `simulation`'s object: d̂ = 1e-3 × its bounding-box diagonal, κ = 0.1 × its mean Young's modulus / d̂,
/// ε_u = 1e-2 × d̂.
contact::ContactParameters contact_parameters(const scenefile::ContactSpec& spec, const Simulation& simulation);

/// The obstacle-contact energy of `simulation` from spec().contact (precondition: spec().contact.enabled()).
std::shared_ptr<contact::ObstacleContactEnergy> build_obstacle_contact(const Simulation& simulation);

} // namespace framesim::simulation

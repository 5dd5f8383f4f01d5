#pragma once
/// Closed triangle meshes generated in code: sphere, torus and box surfaces, for tests, benchmarks, example assets
/// and (later) obstacles and viewer gizmos. All are oriented counter-clockwise seen from outside.
#include <Eigen/Core>

#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::geometry {

/// Icosahedron subdivided `levels` times (midpoints shared) and projected on the sphere of `radius` around
/// `centre`: 20·4^levels triangles, 10·4^levels + 2 vertices.
/// Precondition (FRAMESIM_CHECK): radius > 0, 0 <= levels <= 10.
[[nodiscard]] TriangleMesh icosphere(double radius, int levels,
                                     const Eigen::Vector3d& centre = Eigen::Vector3d::Zero());

/// Torus around the z axis through `centre`: major radius `major`, tube radius `minor`, `nu` segments around the
/// axis and `nv` around the tube, each quad split in two (2·nu·nv triangles, nu·nv vertices).
/// Precondition (FRAMESIM_CHECK): 0 < minor < major, nu >= 3, nv >= 3.
[[nodiscard]] TriangleMesh torus(double major, double minor, int nu, int nv,
                                 const Eigen::Vector3d& centre = Eigen::Vector3d::Zero());

/// Surface of the box [lo, hi] with each face split into n × n quads of two triangles: 12 n² triangles,
/// 6 (n + 1)² vertices (each face has its own, so vertices on the box edges repeat: weld_vertices closes it).
/// Precondition (FRAMESIM_CHECK): lo < hi on every axis, n >= 1.
[[nodiscard]] TriangleMesh box_surface(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int n);

} // namespace framesim::geometry

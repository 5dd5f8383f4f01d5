#pragma once
/// The hexahedral mesh as inputs of the energy stack: Gauss points as samples and mass points, face load points.
///
/// FEM nodes play the frames of a translation-only frame type (3 DOFs per node, x(p) = Σ_a N_a(p) x_a), so a
/// point's influences are the 20 nodes of its element: frame = node index, weight = N_a, gradient = ∇N_a (1/m),
/// hessian = 0. The elastic, inertia and load terms then run the FEM unchanged (docs/design/007-reference-fem.md).
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "framesim/energy/mass_points.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/kinematics/point_influences.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/quadrature/samples.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::fem {

/// The 20 influences of the nodes of `point.element` at natural coordinates `point.xi`, in the element's C3D20
/// node order: weight N_a(ξ), gradient ∇N_a = J⁻ᵀ ∂N_a/∂ξ (1/m, J = ∂x/∂ξ), hessian zero. Σ N_a = 1, Σ ∇N_a = 0,
/// Σ_a N_a x_a = x(ξ) and Σ_a x_a ∇N_aᵀ = I. Precondition: the element index is valid.
std::vector<shape_functions::Influence> fem_point_influences(const HexMesh& mesh, const ElementPoint& point);

/// One integration sample per Gauss point of every element: n³ per element (n = `gauss_points`, 1..4), element by
/// element, in hex_gauss_rule order.
///
/// Each sample: position x(ξ_g), volume = w_g det J (m³), moments and youngs_modulus_moments zero (a point rule),
/// E, ν, ρ and label of the element's voxel, influences = fem_point_influences (20 nodes, not sorted by weight;
/// N_a may be 0 or negative, since serendipity corner functions are not positive), voxel = the element's voxel,
/// voxel_count = 1, fit_order 0, rigid_frame -1. Unlike the frame pipeline a voxel owns several samples here
/// (s³·n³ of them): Samples::voxel_sample[v] is the first of them (-1 outside) and Samples::voxels_of(s) is empty
/// for all others. mode = VOXEL, region_count = number of samples, splits = 0.
/// The rule is exact for the stiffness of undistorted elements with n = 3 (∇N_a·∇N_b has degree 4 per variable);
/// n = 2 is the usual reduced integration. Throws InputError for n outside 1..4.
/// Precondition (checked): `material` is the image `mesh` was built from (same grid).
quadrature::Samples gauss_samples(const HexMesh& mesh, const material::MaterialImage& material, int gauss_points);

/// The same Gauss points as mass points: rest position x(ξ_g), the 20 influences, mass ρ w_g det J (kg),
/// volume w_g det J (m³), voxel = the element's voxel (non-decreasing). Σ masses N_a N_b is the consistent FEM
/// mass matrix, exact for n >= 3 (N_a N_b has degree 4 per variable). Throws InputError for n outside 1..4.
/// Precondition (checked): `material` is the image `mesh` was built from.
energy::MassPoints fem_mass_points(const HexMesh& mesh, const material::MaterialImage& material, int gauss_points);

/// Integration points on a part of the object's boundary, for surface tractions.
struct FacePoints {
  std::vector<kinematics::PointInfluences> points; ///< #points rest position and the 20 influences of its element
  std::vector<double> areas;                       ///< #points area weights w_g·(face Jacobian), m²
};

/// The inside voxels of `material`, in increasing order, whose face with outward normal `sign`·e_`axis` is on the
/// boundary (the neighbour across it is outside or off the grid) and has its centre in the closed box `box`.
/// Preconditions (checked): axis ∈ {0, 1, 2}, sign = ±1.
std::vector<std::int64_t> boundary_face_voxels(const material::MaterialImage& material, int axis, int sign,
                                               const Eigen::AlignedBox3d& box);

/// Gauss points of the boundary voxel faces with outward normal `sign`·e_`axis` whose face centre lies in the
/// closed box `box` (metres). A voxel face is on the boundary when the voxel is inside and its neighbour across
/// the face is outside or off the grid. Each such face is split into its s×s element faces, each integrated with
/// the n×n Gauss rule (n = `gauss_points`); the areas of a face's points sum to its area. A uniform traction t
/// (Pa) gives the consistent nodal forces f_a = Σ_g area_g N_a(p_g) t (for s = 1: −1/12 of the face force at each
/// face corner, +1/3 at each mid-edge node), exact for n >= 2.
/// Preconditions (checked): axis ∈ {0, 1, 2}, sign = ±1, `material` is the image `mesh` was built from.
/// Throws InputError for n outside 1..4.
FacePoints boundary_face_points(const HexMesh& mesh, const material::MaterialImage& material, int axis, int sign,
                                const Eigen::AlignedBox3d& box, int gauss_points);

} // namespace framesim::fem

#pragma once
/// The composite coarse FEM's mesh (Nesme, Kry, Jeřábková & Faure 2009, "Preserving topology and elasticity for
/// embedded deformable models"): 20-node bricks over blocks of c×c×c voxels of a fine material image, the material
/// staying per fine voxel. The bricks' integration points are the fine voxels' own Gauss points, so a brick half
/// filled with stiff material is as stiff as that material makes it, not as the material at its centre.
/// docs/design/017-composite-fem.md.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/energy/mass_points.hpp"
#include "framesim/fem/fem_discretization.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/quadrature/samples.hpp"

namespace framesim::fem {

/// Bricks of c×c×c fine voxels. Fine voxel i (per axis) lies in coarse cell ⌊(i + shift)/c⌋, so the cells'
/// boundaries are at the fine voxel indices ≡ offset (mod c), shift = (c − offset mod c) mod c. A cell is a brick
/// when it holds at least one inside voxel; the brick spans the whole cell (also where its voxels are outside),
/// and only its inside voxels carry material.
struct CompositeMesh {
  HexMesh coarse;           ///< the bricks: fem::build_hex_mesh of the occupied cells (grid = cells)
  geometry::VoxelGrid fine; ///< the material image's grid
  int coarsening = 1;       ///< c, fine voxels per brick edge
  Eigen::Vector3i shift = Eigen::Vector3i::Zero();
  std::vector<std::int32_t> voxel_element; ///< #fine voxels: the brick holding each inside voxel, -1 outside

  /// Natural coordinates of point `p` (metres) in the brick of fine voxel `voxel` (not clamped: a point on the
  /// voxel lies in the brick's cube). Precondition: voxel_element[voxel] >= 0.
  [[nodiscard]] ElementPoint point_in_voxel(std::int64_t voxel, const Eigen::Vector3d& p) const;
};

/// The bricks of c = `coarsening` fine voxels per edge over the inside voxels of `material`, cell boundaries at
/// the fine indices ≡ `offset` (mod c) per axis. Throws InputError when c is outside 1..64
/// ("model.coarsening"), an offset is outside 0..c−1 ("model.coarse_offset") or the image has no inside voxel.
CompositeMesh build_composite_mesh(const material::MaterialImage& material, int coarsening,
                                   const Eigen::Vector3i& offset);

/// n³ Gauss points (n = `gauss_points`, 1..4) in every inside fine voxel, voxel by voxel: position, volume
/// w_g V/8, the voxel's E, ν, ρ and label, and the 20 influences of its brick there (fem_point_influences).
/// Samples::voxel_sample[v] is the first point of voxel v. Throws InputError for n outside 1..4.
/// Precondition (checked): `material` is the image `mesh` was built from.
quadrature::Samples composite_gauss_samples(const CompositeMesh& mesh, const material::MaterialImage& material,
                                            int gauss_points);

/// The mass points of composite_gauss_samples(): the same points and influences, mass ρ w_g V/8 (the samples' own
/// density and volume), so that Σ masses N_a N_b is the bricks' consistent mass matrix of the fine density (exact
/// for n >= 3). Built from the samples so the bricks' influences are evaluated once per point.
energy::MassPoints composite_mass_points(const quadrature::Samples& samples);

/// The n×n Gauss points of the fine boundary faces with outward normal `sign`·e_`axis` whose centre lies in
/// `box`, with the influences of their voxel's brick (a uniform traction gives the bricks' consistent loads).
FacePoints composite_face_points(const CompositeMesh& mesh, const material::MaterialImage& material, int axis, int sign,
                                 const Eigen::AlignedBox3d& box, int gauss_points);

/// The brick nodes, sorted and unique, that lie in the closed extent of an inside voxel whose centre lies in
/// `box`: the nodes a region holds. For c = 1 these are the nodes of the region's voxels (nodes_of_voxels_in);
/// for c > 1 a region thinner than a brick holds the brick face it touches (or nothing, when it lies inside a
/// brick).
std::vector<std::int32_t> composite_nodes_in(const CompositeMesh& mesh, const material::MaterialImage& material,
                                             const Eigen::AlignedBox3d& box);

/// The brick and natural coordinates of point `p`: the brick of the inside fine voxel holding p, or near the
/// surface (within one fine spacing per axis of an inside voxel centre) that of the nearest such voxel, with ξ
/// clamped to the brick. Farther: std::nullopt.
std::optional<ElementPoint> composite_locate(const CompositeMesh& mesh, const material::MaterialImage& material,
                                             const Eigen::Vector3d& p);

} // namespace framesim::fem

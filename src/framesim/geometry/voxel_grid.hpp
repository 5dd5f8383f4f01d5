#pragma once
/// The regular voxel grid every image-based stage works on.
#include <cstdint>
#include <optional>

#include <Eigen/Core>

namespace framesim::geometry {

/// A regular grid of `dims` voxels of size `spacing` (metres) whose lower corner is `origin` (metres).
/// Voxel (i, j, k) occupies [origin + (i,j,k)·spacing, origin + (i+1,j+1,k+1)·spacing] and has its centre at
/// origin + (i+½, j+½, k+½)·spacing. Linear voxel indices run x fastest: index = i + dims.x·(j + dims.y·k).
struct VoxelGrid {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();

  /// Number of voxels, dims.x·dims.y·dims.z.
  [[nodiscard]] std::int64_t voxel_count() const {
    return std::int64_t{dims.x()} * std::int64_t{dims.y()} * std::int64_t{dims.z()};
  }
  /// Linear index of voxel (i, j, k); precondition: contains(ijk).
  [[nodiscard]] std::int64_t index(const Eigen::Vector3i& ijk) const {
    return std::int64_t{ijk.x()} + std::int64_t{dims.x()} * (std::int64_t{ijk.y()} + std::int64_t{dims.y()} * ijk.z());
  }
  /// Integer coordinates (i, j, k) of a linear index; precondition: 0 <= index < voxel_count().
  [[nodiscard]] Eigen::Vector3i coords(std::int64_t index) const {
    const std::int64_t nx = dims.x();
    const std::int64_t nxy = nx * dims.y();
    return {static_cast<int>(index % nx), static_cast<int>((index / nx) % dims.y()), static_cast<int>(index / nxy)};
  }
  /// True when (i, j, k) lies inside the grid.
  [[nodiscard]] bool contains(const Eigen::Vector3i& ijk) const {
    return (ijk.array() >= 0).all() && (ijk.array() < dims.array()).all();
  }
  /// Centre of voxel (i, j, k) in metres.
  [[nodiscard]] Eigen::Vector3d centre(const Eigen::Vector3i& ijk) const {
    return origin + (ijk.cast<double>().array() + 0.5).matrix().cwiseProduct(spacing);
  }
  /// Centre of the voxel with linear index `index`, in metres.
  [[nodiscard]] Eigen::Vector3d centre(std::int64_t index) const { return centre(coords(index)); }
  /// Integer coordinates of the voxel containing point `p` (metres), which may lie outside the grid.
  [[nodiscard]] Eigen::Vector3i voxel_of(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d local = (p - origin).cwiseQuotient(spacing);
    return local.array().floor().cast<int>();
  }
  /// The voxel containing `p`, or nothing when `p` is outside the grid.
  [[nodiscard]] std::optional<std::int64_t> find_voxel(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i ijk = voxel_of(p);
    if (!contains(ijk))
      return std::nullopt;
    return index(ijk);
  }
  /// Volume of one voxel in cubic metres.
  [[nodiscard]] double voxel_volume() const { return spacing.prod(); }
  /// Upper corner of the grid in metres.
  [[nodiscard]] Eigen::Vector3d upper() const { return origin + dims.cast<double>().cwiseProduct(spacing); }
};

} // namespace framesim::geometry

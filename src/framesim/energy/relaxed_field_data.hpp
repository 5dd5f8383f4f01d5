#pragma once
/// The state a RelaxedField keeps: the fine model's node numbering, its factorised stiffness and the constraint
/// matrices of the fluctuation. Filled by relaxed_stiffness(), read by the field's methods.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "framesim/core/error.hpp"
#include "framesim/energy/relaxed_stiffness.hpp"
#include "framesim/energy/voxel_hexahedron.hpp"
#include "framesim/geometry/voxel_grid.hpp"

namespace framesim::energy {

/// The corner lattice of a voxel grid: node (i, j, k) at origin + (i, j, k)·spacing, x fastest.
inline std::int64_t lattice_index(const Eigen::Vector3i& dims, const Eigen::Vector3i& n) {
  return std::int64_t{n.x()} + std::int64_t{dims.x()} * (std::int64_t{n.y()} + std::int64_t{dims.y()} * n.z());
}

struct RelaxedField::Data {
  geometry::VoxelGrid grid;
  std::vector<std::uint8_t> inside;  ///< #voxels
  std::vector<std::int32_t> node_of; ///< #lattice nodes: node index, -1 off the object
  Eigen::Index fine = 0;             ///< 3 · #nodes
  Eigen::Index coarse = 0;           ///< the frames' DOFs
  std::vector<Eigen::Index> free_of; ///< fine DOF -> free DOF (the fluctuation's unknowns), -1 when held
  Eigen::Index free = 0;             ///< free DOFs
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt; ///< K_FF
  Eigen::SparseMatrix<double> Phi;                              ///< Φ, 3N × dofs
  Eigen::SparseMatrix<double> H;                                ///< (K Φ)_F, free × dofs
  Eigen::SparseMatrix<double> DPhiF;                            ///< (D Φ)_F, free × dofs
  Eigen::MatrixXd B;             ///< dofs × kept: C' = Bᵀ (DΦ)_Fᵀ, the independent constraints
  Eigen::LLT<Eigen::MatrixXd> S; ///< of S' = C' K_FF⁻¹ C'ᵀ
  Eigen::MatrixXd W;             ///< C' K_FF⁻¹ H, kept × dofs

  /// The free rows of a fine vector.
  [[nodiscard]] Eigen::MatrixXd free_rows(const Eigen::MatrixXd& b) const {
    Eigen::MatrixXd out(free, b.cols());
    for (Eigen::Index d = 0; d < fine; ++d)
      if (free_of[static_cast<std::size_t>(d)] >= 0)
        out.row(free_of[static_cast<std::size_t>(d)]) = b.row(d);
    return out;
  }
  /// C' y for free-DOF vectors y.
  [[nodiscard]] Eigen::MatrixXd constrain(const Eigen::MatrixXd& y) const {
    return B.transpose() * (DPhiF.transpose() * y);
  }
  /// The eight nodes of the inside voxel that holds `point` and their trilinear weights there: the voxel the point
  /// lies in, else (a point on a face, edge or corner of the object, or just off it) the inside voxel among the
  /// 27 around it whose centre is nearest, with the point clamped to it. Empty when none is within reach.
  [[nodiscard]] std::optional<std::array<std::pair<std::int32_t, double>, 8>>
  corners(const Eigen::Vector3d& point) const {
    const Eigen::Vector3i lattice = grid.dims + Eigen::Vector3i::Ones();
    const auto is_inside = [&](const Eigen::Vector3i& ijk) {
      return grid.contains(ijk) && inside[static_cast<std::size_t>(grid.index(ijk))] != 0;
    };
    const Eigen::Vector3d local = (point - grid.origin).cwiseQuotient(grid.spacing);
    if (!local.allFinite())
      return std::nullopt;
    Eigen::Vector3i voxel =
        local.array().floor().cwiseMax(-2.0).cwiseMin(grid.dims.cast<double>().array() + 1.0).cast<int>();
    if (!is_inside(voxel)) {
      double best = std::numeric_limits<double>::infinity();
      const Eigen::Vector3i around = voxel;
      for (int n = 0; n < 27; ++n) {
        const Eigen::Vector3i candidate = around + Eigen::Vector3i(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1);
        const double distance = (candidate.cast<double>().array() + 0.5 - local.array()).matrix().squaredNorm();
        if (is_inside(candidate) && distance < best) {
          best = distance;
          voxel = candidate;
        }
      }
      if (!(best < 3.0))
        return std::nullopt;
    }
    const Eigen::Vector3d t = (local - voxel.cast<double>()).cwiseMax(0.0).cwiseMin(1.0);
    std::array<std::pair<std::int32_t, double>, 8> out;
    for (int n = 0; n < 8; ++n) {
      const Eigen::Vector3i c = voxel_corner(n);
      const double w = (c.x() ? t.x() : 1.0 - t.x()) * (c.y() ? t.y() : 1.0 - t.y()) * (c.z() ? t.z() : 1.0 - t.z());
      const std::int32_t id = node_of[static_cast<std::size_t>(lattice_index(lattice, voxel + c))];
      FRAMESIM_CHECK(id >= 0, "corner of inside voxel without a node");
      out[static_cast<std::size_t>(n)] = {id, w};
    }
    return out;
  }
};

} // namespace framesim::energy

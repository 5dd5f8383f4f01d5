#include "framesim/shape_functions/weight_fit.hpp"

#include <array>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/shape_functions/normalization.hpp"

namespace framesim::shape_functions {

namespace {

using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;

// Relative eigenvalue threshold below which a direction counts as not spanned by the neighbourhood.
constexpr double RANK_TOLERANCE = 1e-8;

template <int N>
Eigen::Matrix<double, N, 1> least_norm_solve(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, 1>& b,
                                             bool& full_rank) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(A);
  const auto& lambda = eig.eigenvalues();
  const double largest = lambda.cwiseAbs().maxCoeff();
  full_rank = true;
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
  if (largest <= 0.0) {
    full_rank = false;
    return x;
  }
  const Eigen::Matrix<double, N, 1> c = eig.eigenvectors().transpose() * b;
  for (int i = 0; i < N; ++i) {
    if (lambda[i] > RANK_TOLERANCE * largest)
      x += eig.eigenvectors().col(i) * (c[i] / lambda[i]);
    else
      full_rank = false;
  }
  return x;
}

Vector9d quadratic_basis(const Eigen::Vector3d& d) {
  Vector9d q;
  q << d.x(), d.y(), d.z(), 0.5 * d.x() * d.x(), 0.5 * d.y() * d.y(), 0.5 * d.z() * d.z(), d.x() * d.y(), d.y() * d.z(),
      d.x() * d.z();
  return q;
}

struct Neighbour {
  std::int64_t voxel;
  Eigen::Vector3d delta; // in voxel units (δ ./ spacing), for conditioning
};

} // namespace

void fit_weight_derivatives(const material::MaterialImage& material, ShapeFunctions& sf,
                            std::span<const std::int32_t> rigid_owners) {
  const geometry::VoxelGrid& grid = material.grid;
  const Eigen::Vector3d h = grid.spacing;
  const std::int64_t n = grid.voxel_count();
  const bool hessians = sf.has_hessians;
  const bool has_rigid = !rigid_owners.empty();
  FRAMESIM_CHECK(!has_rigid || rigid_owners.size() == static_cast<std::size_t>(n),
                 "{} rigid owners for a grid of {} voxels", rigid_owners.size(), n);
  auto rigid = [&](std::int64_t v) { return has_rigid && rigid_owners[static_cast<std::size_t>(v)] >= 0; };

  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 1024), [&](const tbb::blocked_range<std::int64_t>& r) {
    std::vector<Neighbour> neighbours;
    neighbours.reserve(26);
    std::vector<Influence> influences;
    for (std::int64_t v = r.begin(); v != r.end(); ++v) {
      if (!material.inside[static_cast<std::size_t>(v)])
        continue;
      const int count = sf.count(v);
      if (count == 0)
        continue;
      if (rigid(v)) {
        // Part of a rigid body: its frame's weight is exactly 1 there (interpolation), so constant.
        for (int s = 0; s < count; ++s) {
          sf.gradients[sf.slot(v, s)].setZero();
          if (hessians)
            sf.hessians[sf.slot(v, s)].setZero();
        }
        continue;
      }
      const std::int32_t label = material.label[static_cast<std::size_t>(v)];
      const Eigen::Vector3i ijk = grid.coords(v);
      neighbours.clear();
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0 && dz == 0)
              continue;
            const Eigen::Vector3i o(dx, dy, dz);
            const Eigen::Vector3i u = ijk + o;
            if (!grid.contains(u))
              continue;
            const std::int64_t ui = grid.index(u);
            if (!material.inside[static_cast<std::size_t>(ui)] ||
                material.label[static_cast<std::size_t>(ui)] != label || rigid(ui))
              continue;
            neighbours.push_back({ui, o.cast<double>()});
          }

      influences.resize(static_cast<std::size_t>(count));
      for (int s = 0; s < count; ++s) {
        const std::size_t slot = sf.slot(v, s);
        const std::int32_t frame = sf.frames[slot];
        const double w0 = sf.weights[slot];
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        Matrix9d AQ = Matrix9d::Zero();
        Vector9d bQ = Vector9d::Zero();
        int used = 0;
        for (const Neighbour& nb : neighbours) {
          const int t = sf.find(nb.voxel, frame);
          if (t < 0)
            continue;
          const double dw = sf.weights[sf.slot(nb.voxel, t)] - w0;
          A.noalias() += nb.delta * nb.delta.transpose();
          b.noalias() += nb.delta * dw;
          if (hessians) {
            const Vector9d q = quadratic_basis(nb.delta);
            AQ.noalias() += q * q.transpose();
            bQ.noalias() += q * dw;
          }
          ++used;
        }
        Influence& f = influences[static_cast<std::size_t>(s)];
        f.frame = frame;
        f.weight = w0;
        f.gradient.setZero();
        f.hessian.setZero();
        if (used == 0)
          continue;
        bool full_rank = false;
        if (hessians && used >= 9) {
          const Vector9d x = least_norm_solve<9>(AQ, bQ, full_rank);
          if (full_rank) {
            f.gradient = x.head<3>();
            f.hessian << x[3], x[6], x[8], x[6], x[4], x[7], x[8], x[7], x[5];
          }
        }
        if (!full_rank) {
          const double det = A.determinant();
          const double scale = A.trace() / 3.0;
          if (det > 1e-6 * scale * scale * scale)
            f.gradient = A.inverse() * b;
          else
            f.gradient = least_norm_solve<3>(A, b, full_rank);
          f.hessian.setZero();
        }
        // Back from voxel units to metres.
        f.gradient = f.gradient.cwiseQuotient(h);
        if (hessians)
          for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c)
              f.hessian(a, c) /= h[a] * h[c];
      }
      enforce_derivative_partition(influences, hessians);
      for (int s = 0; s < count; ++s) {
        const std::size_t slot = sf.slot(v, s);
        sf.gradients[slot] = influences[static_cast<std::size_t>(s)].gradient;
        if (hessians)
          sf.hessians[slot] = influences[static_cast<std::size_t>(s)].hessian;
      }
    }
  });
}

} // namespace framesim::shape_functions

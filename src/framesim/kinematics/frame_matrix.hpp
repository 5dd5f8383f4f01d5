#pragma once
/// The frame matrix D_i = [t_i | Q_i] (3×(1+M)) of FrameType, read from and written to the stacked DOFs q.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "framesim/core/error.hpp"

namespace framesim::kinematics {

template <int M>
using FrameMatrix = Eigen::Matrix<double, 3, 1 + M>;

/// D_i of every frame from q (#frames·(3 + 3M)): D(r, 0) = q_i[r], D(r, 1 + j) = q_i[3 + M r + j] (row-major Q).
template <int M>
std::vector<FrameMatrix<M>> frame_matrices(const Eigen::VectorXd& q) {
  constexpr int N = 3 + 3 * M;
  FRAMESIM_CHECK(q.size() % N == 0, "q has {} entries, not a multiple of {} DOFs per frame", q.size(), N);
  std::vector<FrameMatrix<M>> D(static_cast<std::size_t>(q.size() / N));
  for (std::size_t i = 0; i < D.size(); ++i) {
    const double* qi = q.data() + static_cast<Eigen::Index>(i) * N;
    for (int r = 0; r < 3; ++r) {
      D[i](r, 0) = qi[r];
      for (int j = 0; j < M; ++j)
        D[i](r, 1 + j) = qi[3 + M * r + j];
    }
  }
  return D;
}

/// Adds a gradient with respect to D_i (3×(1+M)) to the DOF gradient of frame `frame`: the transpose of
/// frame_matrices().
template <int M, class Gradient>
void add_frame_matrix_gradient(const FrameMatrix<M>& dD, std::int32_t frame, Gradient& gradient) {
  constexpr int N = 3 + 3 * M;
  double* gi = gradient.data() + static_cast<Eigen::Index>(frame) * N;
  for (int r = 0; r < 3; ++r) {
    gi[r] += dD(r, 0);
    for (int j = 0; j < M; ++j)
      gi[3 + M * r + j] += dD(r, 1 + j);
  }
}

} // namespace framesim::kinematics

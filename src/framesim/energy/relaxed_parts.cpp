// The relaxed stiffness split by parts of the fine model, for its corotated form.
#include <algorithm>
#include <vector>

#include <Eigen/Dense>
#include <oneapi/tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/energy/relaxed_field_data.hpp"

namespace framesim::energy {
std::int64_t relaxed_parts_bytes(std::int64_t fine_dofs, std::int64_t frame_dofs, std::int64_t parts) {
  // The kept solves K_FF⁻¹ H and K_FF⁻¹ C'ᵀ (fine × dofs each), Φ made dense, and the parts' matrices.
  return 8 * frame_dofs * (3 * fine_dofs + (parts + 1) * (frame_dofs + 9));
}

std::vector<RelaxedPart> relaxed_parts(const RelaxedField::Data& data, kinematics::FrameType type,
                                       std::vector<FinePart> parts, const std::vector<RigidElement>& rigid,
                                       const Eigen::MatrixXd& Kc, const Eigen::MatrixXd& fluctuation) {
  const Eigen::Index coarse = data.coarse;
  FRAMESIM_CHECK(Kc.rows() == coarse && Kc.cols() == coarse && fluctuation.rows() == data.free &&
                     fluctuation.cols() == coarse,
                 "K_c {}x{}, fluctuation {}x{} for {} DOFs, {} free fine DOFs", Kc.rows(), Kc.cols(),
                 fluctuation.rows(), fluctuation.cols(), coarse, data.free);
  // K_p = X_pᵀ K^(p) X_p and G_p = gradient_p Φ_p, X_p and Φ_p the rows of the part's nodes.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> Phi = data.Phi; // by rows
  std::vector<RelaxedPart> out(parts.size());
  tbb::parallel_for(std::size_t{0}, parts.size(), [&](std::size_t p) {
    FinePart& part = parts[p];
    const auto rows = static_cast<Eigen::Index>(3 * part.nodes.size());
    Eigen::MatrixXd Xp(rows, coarse); // the fine field's rows: Φ, plus the fluctuation on free DOFs
    for (std::size_t i = 0; i < part.nodes.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        const auto d = static_cast<std::size_t>(3 * part.nodes[i] + c);
        const auto row = static_cast<Eigen::Index>(3 * i + static_cast<std::size_t>(c));
        Xp.row(row) = Eigen::RowVectorXd(Phi.row(static_cast<Eigen::Index>(d)));
        if (const Eigen::Index f = data.free_of[d]; f >= 0)
          Xp.row(row) += fluctuation.row(f);
      }
    const Eigen::MatrixXd KX = part.K.selfadjointView<Eigen::Lower>() * Xp;
    RelaxedPart& result = out[p];
    result.K.noalias() = Xp.transpose() * KX;
    result.K = 0.5 * (result.K + result.K.transpose()).eval();
    // The rotation comes from the frames' own field Φq, not from X q: Φ is exact under rigid motions of any size
    // (Φ of the turned DOFs is the turned field, Φ q_rest the rest positions), so F_p turns with the frames and is
    // I at rest, which the fine field's fluctuation would break (X of a finite rotation strains the material).
    Eigen::MatrixXd Phip(rows, coarse);
    for (std::size_t i = 0; i < part.nodes.size(); ++i)
      for (int c = 0; c < 3; ++c)
        Phip.row(static_cast<Eigen::Index>(3 * i) + c) =
            Eigen::RowVectorXd(Phi.row(3 * static_cast<Eigen::Index>(part.nodes[i]) + c));
    result.gradient.noalias() = part.gradient * Phip;
    result.volume = part.volume;
    part = {};
  });

  // The rigid elements, per region frame, on its own DOFs: ½ V ε:C:ε with F its linear coefficients.
  const int dofs = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  std::vector<std::int32_t> frames;
  for (const RigidElement& e : rigid)
    if (std::find(frames.begin(), frames.end(), e.frame) == frames.end())
      frames.push_back(e.frame);
  std::sort(frames.begin(), frames.end());
  for (const std::int32_t frame : frames) {
    std::vector<RigidElement> own;
    RelaxedPart part;
    for (RigidElement e : rigid)
      if (e.frame == frame) {
        part.volume += e.volume;
        e.frame = 0;
        own.push_back(e);
      }
    part.K = Eigen::MatrixXd::Zero(dofs, dofs);
    add_rigid_elements(type, own, part.K);
    part.gradient = Eigen::MatrixXd::Zero(9, dofs);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        part.gradient(3 * r + c, 3 + r * monomials + c) = 1.0;
    for (int k = 0; k < dofs; ++k)
      part.dofs.push_back(static_cast<Eigen::Index>(frame) * dofs + k);
    out.push_back(std::move(part));
  }

  // The remainder, rotating with the whole object's mean gradient.
  RelaxedPart remainder;
  remainder.K = Kc;
  remainder.gradient = Eigen::MatrixXd::Zero(9, coarse);
  double volume = 0.0;
  for (const RelaxedPart& part : out) {
    if (part.dofs.empty()) {
      remainder.K -= part.K;
      remainder.gradient += part.volume * part.gradient;
    } else {
      for (std::size_t i = 0; i < part.dofs.size(); ++i) {
        for (std::size_t j = 0; j < part.dofs.size(); ++j)
          remainder.K(part.dofs[i], part.dofs[j]) -= part.K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        remainder.gradient.col(part.dofs[i]) += part.volume * part.gradient.col(static_cast<Eigen::Index>(i));
      }
    }
    volume += part.volume;
  }
  FRAMESIM_CHECK(volume > 0.0, "relaxed parts of no volume");
  remainder.gradient /= volume;
  out.push_back(std::move(remainder));
  return out;
}

} // namespace framesim::energy

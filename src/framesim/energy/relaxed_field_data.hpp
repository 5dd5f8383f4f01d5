#pragma once
/// The state a RelaxedField keeps: the fine model's node numbering, its factorised stiffness and the constraint
/// matrices of the fluctuation. Filled by relaxed_stiffness(), read by the field's methods.
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "framesim/core/error.hpp"
#include "framesim/energy/fine_model.hpp"
#include "framesim/energy/relaxed_stiffness.hpp"

namespace framesim::energy {

struct RelaxedField::Data {
  std::function<bool(const Eigen::Vector3d&, std::vector<NodeWeight>&)> locate; ///< FineModel::locate
  Eigen::Index fine = 0;                                                        ///< 3 · #nodes
  Eigen::Index coarse = 0;                                                      ///< the frames' DOFs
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
};

} // namespace framesim::energy

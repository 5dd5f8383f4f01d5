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
#include "framesim/solve/supernodal_llt.hpp"

namespace framesim::energy {

struct RelaxedField::Data {
  std::function<bool(const Eigen::Vector3d&, std::vector<NodeWeight>&)> locate; ///< FineModel::locate
  Eigen::Index fine = 0;                                                        ///< 3 · #nodes
  Eigen::Index coarse = 0;                                                      ///< the frames' DOFs
  std::vector<Eigen::Index> free_of;   ///< fine DOF -> free DOF (the fluctuation's unknowns), -1 when held
  Eigen::Index free = 0;               ///< free DOFs
  solve::SupernodalLLT llt;            ///< K_FF
  Eigen::SparseMatrix<double> Phi;     ///< Φ, 3N × dofs
  Eigen::SparseMatrix<double> H;       ///< (K Φ)_F, free × dofs
  Eigen::SparseMatrix<double> DPhiF;   ///< (D Φ)_F, free × dofs
  Eigen::MatrixXd B;                   ///< dofs × kept: C' = Bᵀ (DΦ)_Fᵀ, the independent constraints
  Eigen::LLT<Eigen::MatrixXd> S;       ///< of S' = C' K_FF⁻¹ C'ᵀ
  Eigen::MatrixXd W;                   ///< C' K_FF⁻¹ H, kept × dofs
  std::vector<std::int32_t> node_part; ///< FineModel::node_part, when the stiffness has parts
  Eigen::MatrixXd rest_turned;         ///< with parts: the fluctuation of turned_copies(rest), free × 9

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
  /// The fluctuation v = X dq − Φ dq on the free DOFs for the columns of `dq` (dofs × k): K_FF⁻¹ (−H dq + C'ᵀ λ)
  /// with S' λ = W dq, one fine solve for the k columns.
  [[nodiscard]] Eigen::MatrixXd fluctuation(const Eigen::MatrixXd& dq) const {
    Eigen::MatrixXd rhs = -(H * dq);
    if (B.cols() > 0)
      rhs += DPhiF * (B * S.solve(W * dq));
    return llt.solve(rhs);
  }
};

/// The nine copies E_kl q (columns 3k + l, dofs × 9) that put component l of every 3-vector of q (frames of `type`:
/// translations and columns of Q) in component k: Σ_kl M_kl E_kl q turns every 3-vector of q by M.
Eigen::MatrixXd turned_copies(kinematics::FrameType type, const Eigen::VectorXd& q);

/// M += the Hessian of Σ_e ½ V_e ε:C_e:ε over rigid elements in the linear coefficients of their region frames
/// (relaxed_stiffness.cpp).
void add_rigid_elements(kinematics::FrameType type, const std::vector<RigidElement>& elements, Eigen::MatrixXd& M);

/// RelaxedStiffness::parts for the field `data` (complete but for node_part), K_c and the fluctuation of every frame
/// DOF on the free DOFs, free × dofs (the fine field X is Φ plus it on the free rows) (relaxed_parts.cpp).
std::vector<RelaxedPart> relaxed_parts(const RelaxedField::Data& data, kinematics::FrameType type,
                                       std::vector<FinePart> parts, const std::vector<RigidElement>& rigid,
                                       const Eigen::MatrixXd& Kc, const Eigen::MatrixXd& fluctuation);

} // namespace framesim::energy

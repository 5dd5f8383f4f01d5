#pragma once
/// A quadratic energy given element by element, each element's part evaluated on its own deformation: the linear
/// FEM's elastic energy without per-Gauss-point data, and without the round-off a stiff assembled matrix times a
/// translation leaves.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/energy_term.hpp"

namespace framesim::energy {

/// The elements of an ElementQuadraticEnergy: element e has `nodes_per_element` nodes (3 DOFs each, DOF 3n + i)
/// and the matrix scale[e] · references[reference[e]] (3·nodes_per_element square, symmetric, every translation of
/// its nodes in its null space).
struct QuadraticElements {
  int nodes_per_element = 0;
  std::vector<std::int32_t> nodes;     ///< #elements · nodes_per_element node indices
  std::vector<double> scale;           ///< #elements
  std::vector<std::int32_t> reference; ///< #elements index into references
  std::vector<Eigen::MatrixXd> references;
  [[nodiscard]] std::size_t element_count() const { return scale.size(); }
};

/// E(q) = Σ_e ½ s_e (P d_e)ᵀ R_e (P d_e), d = q − c, d_e element e's node displacements, P d_e = d_e minus the
/// displacement of the element's first node (a translation, which R_e annihilates in exact arithmetic; the differences
/// are exact for nearby values, so a translation gives exactly zero). Its Hessian is the assembled Σ_e s_e R_e (given,
/// both triangles, the pattern Newton factorises), and the gradient Pᵀ s_e R_e P d_e gives node 0 minus the others'
/// force, so every element's forces balance. Evaluating each element on P d_e keeps its round-off to ε·|R_e|·|its
/// deformation| instead of ε·|R_e|·|its displacement|: a grip 10⁶ times stiffer than its neighbours that translates by
/// u would otherwise put a force of ε·|R|·u on the soft modes (a lateral error of 1e-5 of the displacement on the
/// validation bar), and Newton cannot remove a force it cannot see.
class ElementQuadraticEnergy final : public EnergyTerm {
public:
  /// `hessian`: Σ_e s_e R_e assembled over the DOFs (checked square, `dof_count` rows); the centre is zero.
  ElementQuadraticEnergy(QuadraticElements elements, Eigen::SparseMatrix<double> hessian);

  [[nodiscard]] Eigen::Index dof_count() const override { return m_hessian.rows(); }
  [[nodiscard]] bool quadratic() const override { return true; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override { return m_hessian; }
  void add_hessian_values(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override {
    add_matrix_values(m_hessian, weight, slots, values);
  }
  void set_centre(const Eigen::VectorXd& centre);
  [[nodiscard]] const Eigen::SparseMatrix<double>& matrix() const { return m_hessian; }

private:
  /// The element's P d_e into `local`.
  void local_deformation(std::size_t e, const Eigen::VectorXd& d, Eigen::VectorXd& local) const;

  QuadraticElements m_elements;
  Eigen::SparseMatrix<double> m_hessian;
  Eigen::VectorXd m_centre;
  mutable Eigen::VectorXd m_work;
};

} // namespace framesim::energy

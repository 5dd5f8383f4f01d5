#include "framesim/energy/element_quadratic_energy.hpp"

#include <utility>

#include "framesim/core/error.hpp"

namespace framesim::energy {

ElementQuadraticEnergy::ElementQuadraticEnergy(QuadraticElements elements, Eigen::SparseMatrix<double> hessian)
    : m_elements(std::move(elements)), m_hessian(std::move(hessian)),
      m_centre(Eigen::VectorXd::Zero(m_hessian.rows())) {
  FRAMESIM_CHECK(m_hessian.rows() == m_hessian.cols(), "matrix {}x{}", m_hessian.rows(), m_hessian.cols());
  m_hessian.makeCompressed();
  const QuadraticElements& el = m_elements;
  const auto k = static_cast<std::size_t>(el.nodes_per_element);
  FRAMESIM_CHECK(k > 0 && el.nodes.size() == k * el.element_count() && el.reference.size() == el.element_count(),
                 "{} nodes and {} references for {} elements of {} nodes", el.nodes.size(), el.reference.size(),
                 el.element_count(), k);
  for (const Eigen::MatrixXd& R : el.references)
    FRAMESIM_CHECK(R.rows() == static_cast<Eigen::Index>(3 * k) && R.cols() == R.rows(), "a {}x{} element matrix",
                   R.rows(), R.cols());
  for (const std::int32_t r : el.reference)
    FRAMESIM_CHECK(r >= 0 && static_cast<std::size_t>(r) < el.references.size(), "reference matrix {} of {}", r,
                   el.references.size());
  for (const std::int32_t n : el.nodes)
    FRAMESIM_CHECK(n >= 0 && 3 * static_cast<Eigen::Index>(n) + 2 < m_hessian.rows(), "node {} of {} DOFs", n,
                   m_hessian.rows());
}

void ElementQuadraticEnergy::set_centre(const Eigen::VectorXd& centre) {
  FRAMESIM_CHECK(centre.size() == dof_count(), "centre has {} entries, expected {}", centre.size(), dof_count());
  m_centre = centre;
}

void ElementQuadraticEnergy::local_deformation(std::size_t e, const Eigen::VectorXd& d, Eigen::VectorXd& local) const {
  const auto k = static_cast<std::size_t>(m_elements.nodes_per_element);
  const std::int32_t* nodes = m_elements.nodes.data() + e * k;
  local.resize(static_cast<Eigen::Index>(3 * k));
  const Eigen::Vector3d first = d.segment<3>(3 * static_cast<Eigen::Index>(nodes[0]));
  for (std::size_t a = 0; a < k; ++a)
    local.segment<3>(static_cast<Eigen::Index>(3 * a)) = d.segment<3>(3 * static_cast<Eigen::Index>(nodes[a])) - first;
}

double ElementQuadraticEnergy::value(const Eigen::VectorXd& q) const {
  m_work = q - m_centre;
  Eigen::VectorXd local;
  double e_total = 0.0;
  for (std::size_t e = 0; e < m_elements.element_count(); ++e) {
    local_deformation(e, m_work, local);
    const Eigen::MatrixXd& R = m_elements.references[static_cast<std::size_t>(m_elements.reference[e])];
    e_total += 0.5 * m_elements.scale[e] * local.dot(R * local);
  }
  return e_total;
}

void ElementQuadraticEnergy::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  m_work = q - m_centre;
  const auto k = static_cast<std::size_t>(m_elements.nodes_per_element);
  Eigen::VectorXd local, force;
  for (std::size_t e = 0; e < m_elements.element_count(); ++e) {
    local_deformation(e, m_work, local);
    const Eigen::MatrixXd& R = m_elements.references[static_cast<std::size_t>(m_elements.reference[e])];
    force.noalias() = (weight * m_elements.scale[e]) * (R * local);
    // Pᵀ: node 0 takes minus the sum of the others, so the element's forces balance exactly.
    const std::int32_t* nodes = m_elements.nodes.data() + e * k;
    Eigen::Vector3d others = Eigen::Vector3d::Zero();
    for (std::size_t a = 1; a < k; ++a) {
      g.segment<3>(3 * static_cast<Eigen::Index>(nodes[a])) += force.segment<3>(static_cast<Eigen::Index>(3 * a));
      others += force.segment<3>(static_cast<Eigen::Index>(3 * a));
    }
    g.segment<3>(3 * static_cast<Eigen::Index>(nodes[0])) -= others;
  }
}

Eigen::VectorXd ElementQuadraticEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dof_count());
  add_gradient(q, 1.0, g);
  return g;
}

} // namespace framesim::energy

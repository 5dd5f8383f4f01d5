// The corotated relaxed stiffness: per-part rotations of the frames' DOFs.
#include "framesim/energy/corotated_relaxed_energy.hpp"

#include <algorithm>

#include <oneapi/tbb/parallel_for.h>

#include "framesim/constitutive/polar_decomposition.hpp"
#include "framesim/constitutive/rotation_variant_svd.hpp"
#include "framesim/core/error.hpp"
#include "framesim/core/tensor_layout.hpp"
#include "framesim/energy/frame_vectors.hpp"

namespace framesim::energy {

CorotatedRelaxedEnergy::CorotatedRelaxedEnergy(kinematics::FrameType type, Eigen::VectorXd rest,
                                               const std::vector<RelaxedPart>& parts)
    : m_rest(std::move(rest)) {
  const int dofs = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  const Eigen::Index n = m_rest.size();
  FRAMESIM_CHECK(n % dofs == 0, "{} DOFs for frames of {}", n, dofs);
  for (const RelaxedPart& source : parts) {
    std::vector<Eigen::Index> local = source.dofs; // local index -> DOF
    if (local.empty())
      for (Eigen::Index d = 0; d < n; ++d)
        local.push_back(d);
    const auto m = static_cast<Eigen::Index>(local.size());
    FRAMESIM_CHECK(m % dofs == 0 && source.K.rows() == m && source.K.cols() == m && source.gradient.rows() == 9 &&
                       source.gradient.cols() == m,
                   "a relaxed part of {} DOFs with a {}x{} stiffness and a {}x{} gradient", m, source.K.rows(),
                   source.K.cols(), source.gradient.rows(), source.gradient.cols());
    Part part;
    part.vectors = m / 3;
    part.order.resize(static_cast<std::size_t>(m));
    std::vector<Eigen::Index> position(static_cast<std::size_t>(m)); // component-major index of local DOF
    Eigen::Index b = 0;
    for (Eigen::Index frame = 0; frame < m / dofs; ++frame) {
      const Eigen::Index base = frame * dofs;
      // The frame's 3-vectors: its translation, then each column c of Q (DOFs 3 + r·M + c, r = 0..2).
      for (int v = 0; v <= monomials; ++v, ++b)
        for (int c = 0; c < 3; ++c) {
          const Eigen::Index k = frame_vector_dof(base, monomials, v, c);
          position[static_cast<std::size_t>(k)] = c * part.vectors + b;
          part.order[static_cast<std::size_t>(c * part.vectors + b)] = local[static_cast<std::size_t>(k)];
        }
    }
    part.K.resize(m, m);
    part.G.resize(9, m);
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::Index pj = position[static_cast<std::size_t>(j)];
      part.G.col(pj) = source.gradient.col(j);
      for (Eigen::Index i = 0; i < m; ++i)
        part.K(position[static_cast<std::size_t>(i)], pj) = source.K(i, j);
    }
    // K_p ← Pᵀ K_p P, P removing the mean of the frames' translations: K_p has the translations in its null space
    // only to the round-off of the fine solves (1e-10 of |K_p|), which a large translation of the whole object
    // would turn into energy; Pᵀ K P is K_p where that holds and sees no translation in floating point.
    const Eigen::Index frames = m / dofs;
    for (int c = 0; c < 3; ++c) {
      const auto translation = [&](Eigen::Index frame) { return c * part.vectors + frame * (1 + monomials); };
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(m);
      for (Eigen::Index f = 0; f < frames; ++f)
        sum += part.K.col(translation(f));
      for (Eigen::Index f = 0; f < frames; ++f)
        part.K.col(translation(f)) -= sum / static_cast<double>(frames);
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(m);
      for (Eigen::Index f = 0; f < frames; ++f)
        row += part.K.row(translation(f));
      for (Eigen::Index f = 0; f < frames; ++f)
        part.K.row(translation(f)) -= row / static_cast<double>(frames);
    }
    part.rest.resize(part.vectors, 3);
    for (Eigen::Index i = 0; i < m; ++i)
      part.rest(i % part.vectors, i / part.vectors) = m_rest(part.order[static_cast<std::size_t>(i)]);
    State& state = part.state;
    state.q.resize(part.vectors, 3);
    state.r.resize(part.vectors, 3);
    state.turned.resize(part.vectors, 3);
    state.f.resize(m);
    state.force.resize(m);
    for (Eigen::MatrixXd* w : {&state.U, &state.A, &state.C, &state.Gt, &state.KU, &state.cross, &state.GtE})
      w->resize(m, 3);
    state.SG.resize(9, m);
    m_parts.push_back(std::move(part));
  }
  m_hessian.resize(n, n);
}

Eigen::Matrix3d CorotatedRelaxedEnergy::deformation(const Part& part, const Eigen::VectorXd& q) const {
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity(); // I + G_p Δq, row-major vec
  for (Eigen::Index i = 0; i < 3 * part.vectors; ++i) {
    const double dq = q(part.order[static_cast<std::size_t>(i)]) - part.rest(i % part.vectors, i / part.vectors);
    for (int k = 0; k < 9; ++k)
      F(k / 3, k % 3) += part.G(k, i) * dq;
  }
  return F;
}

constitutive::RotationVariantSvd CorotatedRelaxedEnergy::deformation_svd(const Part& part,
                                                                         const Eigen::VectorXd& q) const {
  return constitutive::rotation_variant_svd(deformation(part, q));
}

void CorotatedRelaxedEnergy::evaluate(const Part& part, const Eigen::VectorXd& q, bool force) const {
  State& s = part.state;
  const Eigen::Index T = part.vectors;
  for (Eigen::Index i = 0; i < 3 * T; ++i)
    s.q(i % T, i / T) = q(part.order[static_cast<std::size_t>(i)]);
  const constitutive::RotationVariantSvd svd = deformation_svd(part, q);
  s.R = constitutive::polar_decomposition(svd).R;
  s.r.noalias() = s.q * s.R; // row b: (R_pᵀ q_b)ᵀ = q_bᵀ R_p
  s.r -= part.rest;
  const Eigen::Map<const Eigen::VectorXd> r(s.r.data(), 3 * T);
  s.f.noalias() = part.K * r;
  s.energy = 0.5 * r.dot(s.f);
  if (!force)
    return;
  // ∂E/∂q_b through r: R_p f_b (row form f_bᵀ R_pᵀ).
  const Eigen::Map<const Eigen::MatrixXd> f(s.f.data(), T, 3);
  s.turned.noalias() = f * s.R.transpose();
  s.force = Eigen::Map<const Eigen::VectorXd>(s.turned.data(), 3 * T);
  // Through R_p: dE = Σ_b f_b · (dRᵀ q_b) = Σ_ij dR_ij (Σ_b q_b f_bᵀ)_ij, then ∂R/∂F and F = I + G Δq.
  Eigen::Matrix3d dE_dR;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      dE_dR(i, j) = s.q.col(i).dot(f.col(j));
  const Vector9d dE_dF = constitutive::rotation_derivative(svd).transpose() * flatten(dE_dR);
  s.force.noalias() += part.G.transpose() * dE_dF;
}

double CorotatedRelaxedEnergy::value(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == dof_count(), "{} DOFs for {}", q.size(), dof_count());
  tbb::parallel_for(std::size_t{0}, m_parts.size(), [&](std::size_t p) { evaluate(m_parts[p], q, false); });
  double sum = 0.0; // in part order: the same bits whatever the threads
  for (const Part& part : m_parts)
    sum += part.state.energy;
  return sum;
}

Eigen::VectorXd CorotatedRelaxedEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dof_count());
  add_gradient(q, 1.0, g);
  return g;
}

void CorotatedRelaxedEnergy::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  FRAMESIM_CHECK(q.size() == dof_count() && g.size() == dof_count(), "{} DOFs, {} gradient entries for {}", q.size(),
                 g.size(), dof_count());
  tbb::parallel_for(std::size_t{0}, m_parts.size(), [&](std::size_t p) { evaluate(m_parts[p], q, true); });
  for (const Part& part : m_parts) // in part order: the same bits whatever the threads
    for (Eigen::Index i = 0; i < part.state.force.size(); ++i)
      g(part.order[static_cast<std::size_t>(i)]) += weight * part.state.force(i);
}

void CorotatedRelaxedEnergy::dense_hessian(const Eigen::VectorXd& q, bool stress) const {
  m_hessian.setZero();
  // Parts turned in parallel a batch at a time, added in part order (the same bits whatever the threads).
  constexpr std::size_t BATCH = 8;
  m_turn.resize(BATCH);
  m_turned.resize(BATCH);
  for (std::size_t first = 0; first < m_parts.size(); first += BATCH) {
    const std::size_t count = std::min(BATCH, m_parts.size() - first);
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) {
      const Part& part = m_parts[first + k];
      evaluate(part, q, false);
      const Eigen::Matrix3d& R = part.state.R;
      const Eigen::Index T = part.vectors;
      // (R ⊗ I_T) K (R ⊗ I_T)ᵀ in T × T blocks: H_ab = Σ_cd R_ac K_cd R_bd.
      Eigen::MatrixXd& KR = m_turn[k]; // blocks (c, b) = Σ_d K_cd R_bd
      Eigen::MatrixXd& out = m_turned[k];
      if (KR.rows() < 3 * T) { // grown once, to the largest part
        KR.resize(3 * T, 3 * T);
        out.resize(3 * T, 3 * T);
      }
      for (int c = 0; c < 3; ++c)
        for (int b = 0; b < 3; ++b) {
          auto block = KR.block(c * T, b * T, T, T);
          block = R(b, 0) * part.K.block(c * T, 0, T, T);
          for (int d = 1; d < 3; ++d)
            block += R(b, d) * part.K.block(c * T, d * T, T, T);
        }
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          auto block = out.block(a * T, b * T, T, T);
          block = R(a, 0) * KR.block(0, b * T, T, T);
          for (int c = 1; c < 3; ++c)
            block += R(a, c) * KR.block(c * T, b * T, T, T);
        }
      add_rotation_terms(part, q, stress, out.topLeftCorner(3 * T, 3 * T));
    });
    for (std::size_t k = 0; k < count; ++k) {
      const Part& part = m_parts[first + k];
      const auto m = static_cast<Eigen::Index>(part.order.size());
      for (Eigen::Index j = 0; j < m; ++j) {
        const Eigen::Index col = part.order[static_cast<std::size_t>(j)];
        for (Eigen::Index i = 0; i < m; ++i)
          m_hessian(part.order[static_cast<std::size_t>(i)], col) += m_turned[k](i, j);
      }
    }
  }
}

void CorotatedRelaxedEnergy::add_rotation_terms(const Part& part, const Eigen::VectorXd& q, bool stress,
                                                Eigen::Ref<Eigen::MatrixXd> H) const {
  // With w = G dq and dR = Σ_k λ_k (t_k · w) T_k (the three twist modes of ∂R/∂F), dr = Rᵀ ⊙ dq + dRᵀ ⊙ q, so
  // J_r = Rᵀ⊙ + Σ_k λ_k u_k g_kᵀ with u_k = T_kᵀ ⊙ q and g_k = Gᵀ t_k: Jᵀ K J adds
  // Σ_k λ_k (a_k g_kᵀ + g_k a_kᵀ) + Σ_kj λ_k λ_j (u_k · K u_j) g_k g_jᵀ, a_k = R ⊙ K u_k. The stress terms
  // d(R ⊙ f) ∋ dR ⊙ f and d(Gᵀ Dᵀ vec(Σ_b q_b f_bᵀ)) ∋ Gᵀ Dᵀ vec(Σ_b dq_b f_bᵀ) add Σ_k λ_k (c_k g_kᵀ + g_k c_kᵀ),
  // c_k = T_k ⊙ f. Left out: the derivative of ∂R/∂F itself, contracted with Σ_b q_b f_bᵀ, whose part that ∂R/∂F
  // sees is the parts' torque, second order in r.
  State& s = part.state;
  const Eigen::Index T = part.vectors;
  const constitutive::RotationDerivativeModes modes = constitutive::rotation_derivative_modes(deformation_svd(part, q));
  const Eigen::Map<const Eigen::MatrixXd> f(s.f.data(), T, 3);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Matrix3d Tk = unflatten(modes.twist[static_cast<std::size_t>(k)]);
    Eigen::Map<Eigen::MatrixXd>(s.U.col(k).data(), T, 3).noalias() = s.q * Tk;           // rows q_bᵀ T_k
    Eigen::Map<Eigen::MatrixXd>(s.C.col(k).data(), T, 3).noalias() = f * Tk.transpose(); // rows f_bᵀ T_kᵀ
    s.Gt.col(k).noalias() = part.G.transpose() * modes.twist[static_cast<std::size_t>(k)];
  }
  for (int k = 0; k < 3; ++k) // matrix-vector products: no blocking workspace
    s.KU.col(k).noalias() = part.K * s.U.col(k);
  for (int k = 0; k < 3; ++k)
    Eigen::Map<Eigen::MatrixXd>(s.A.col(k).data(), T, 3).noalias() =
        Eigen::Map<const Eigen::MatrixXd>(s.KU.col(k).data(), T, 3) * s.R.transpose();
  Eigen::Matrix3d E;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      E(k, j) = s.U.col(k).dot(s.KU.col(j));
  const Eigen::Vector3d& lambda = modes.eigenvalue;
  s.cross = s.A; // Σ_k λ_k (a_k + c_k) g_kᵀ, symmetrised
  if (stress)
    s.cross += s.C;
  for (int k = 0; k < 3; ++k)
    s.cross.col(k) *= lambda(k);
  H.noalias() += s.cross * s.Gt.transpose();
  H.noalias() += s.Gt * s.cross.transpose();
  const Eigen::Matrix3d weighted = lambda.asDiagonal() * E * lambda.asDiagonal();
  s.GtE.noalias() = s.Gt * weighted;
  H.noalias() += s.GtE * s.Gt.transpose();
  if (!stress)
    return;
  // The gradient's Gᵀ (∂R/∂F)ᵀ vec(M), M = Σ_b q_b f_bᵀ, differentiated through ∂R/∂F at fixed M: the Hessian
  // in F of ⟨R(F), M⟩, a 9×9 matrix of F alone, by central differences of the closed-form ∂R/∂F (its twist
  // modes' own derivative would need the SVD's second derivatives). M's symmetric part, first order in r, makes
  // this term as large as the others.
  const Eigen::Matrix3d F = deformation(part, q);
  Eigen::Matrix3d M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      M(i, j) = s.q.col(i).dot(f.col(j));
  const Vector9d m = flatten(M);
  const double step = 1e-6 * std::max(1.0, F.norm());
  Matrix9d second;
  for (int i = 0; i < 9; ++i) {
    Eigen::Matrix3d plus = F;
    Eigen::Matrix3d minus = F;
    plus(i / 3, i % 3) += step;
    minus(i / 3, i % 3) -= step;
    second.col(i) = (constitutive::rotation_derivative(constitutive::rotation_variant_svd(plus)).transpose() * m -
                     constitutive::rotation_derivative(constitutive::rotation_variant_svd(minus)).transpose() * m) /
                    (2.0 * step);
  }
  const Matrix9d symmetric = 0.5 * (second + second.transpose());
  s.SG.noalias() = symmetric * part.G;
  H.noalias() += part.G.transpose() * s.SG;
}

Eigen::SparseMatrix<double> CorotatedRelaxedEnergy::hessian(const Eigen::VectorXd& q) const {
  dense_hessian(q, true);
  Eigen::SparseMatrix<double> out = hessian_pattern();
  const Eigen::MatrixXd H = 0.5 * (m_hessian + m_hessian.transpose());
  std::copy(H.data(), H.data() + H.size(), out.valuePtr());
  return out;
}

Eigen::SparseMatrix<double> CorotatedRelaxedEnergy::hessian_pattern() const {
  // Dense: every part couples every DOF (the fine field of a frame reaches the whole object).
  const Eigen::Index n = dof_count();
  Eigen::SparseMatrix<double> pattern(n, n);
  pattern.reserve(Eigen::VectorXi::Constant(n, static_cast<int>(n)));
  for (Eigen::Index c = 0; c < n; ++c)
    for (Eigen::Index r = 0; r < n; ++r)
      pattern.insert(r, c) = 0.0;
  pattern.makeCompressed();
  return pattern;
}

void CorotatedRelaxedEnergy::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                                std::span<const std::int32_t> slots, std::span<double> values) const {
  const Eigen::Index n = dof_count();
  FRAMESIM_CHECK(static_cast<Eigen::Index>(slots.size()) == n * n, "{} slots for a dense {}x{} Hessian", slots.size(),
                 n, n);
  // The projected tangent leaves out the stress terms, which can make the tangent indefinite: Jᵀ K J is PSD.
  dense_hessian(q, tangent != solve::Tangent::PROJECTED);
  // The pattern is dense and column-major: its k-th entry is H(k % n, k / n); symmetrised on the fly.
  std::size_t k = 0;
  for (Eigen::Index col = 0; col < n; ++col)
    for (Eigen::Index row = 0; row < n; ++row, ++k)
      if (slots[k] >= 0)
        values[static_cast<std::size_t>(slots[k])] += weight * 0.5 * (m_hessian(row, col) + m_hessian(col, row));
}

CorotatedRelaxedEnergy::PartRotation CorotatedRelaxedEnergy::part_rotation(std::size_t p,
                                                                           const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(p < m_parts.size() && q.size() == dof_count(), "part {} of {}, {} DOFs for {}", p, m_parts.size(),
                 q.size(), dof_count());
  const constitutive::RotationVariantSvd svd = deformation_svd(m_parts[p], q);
  return {constitutive::polar_decomposition(svd).R, constitutive::rotation_derivative(svd)};
}

void CorotatedRelaxedEnergy::add_part_gradient_transpose(std::size_t p, const Eigen::Matrix<double, 9, 1>& v,
                                                         double weight, Eigen::VectorXd& g) const {
  FRAMESIM_CHECK(p < m_parts.size() && g.size() == dof_count(), "part {} of {}, {} entries for {}", p, m_parts.size(),
                 g.size(), dof_count());
  const Part& part = m_parts[p];
  for (Eigen::Index i = 0; i < part.G.cols(); ++i)
    g(part.order[static_cast<std::size_t>(i)]) += weight * part.G.col(i).dot(v);
}

void turn_dofs(kinematics::FrameType type, const Eigen::VectorXd& q, const Eigen::Matrix3d& M, Eigen::VectorXd& out) {
  const int dofs = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  FRAMESIM_CHECK(q.size() % dofs == 0 && &out != &q, "{} DOFs for frames of {}", q.size(), dofs);
  out.resize(q.size());
  for (Eigen::Index base = 0; base < q.size(); base += dofs)
    for (int v = 0; v <= monomials; ++v) {
      const auto index = [&](int c) { return frame_vector_dof(base, monomials, v, c); };
      const Eigen::Vector3d x(q(index(0)), q(index(1)), q(index(2)));
      const Eigen::Vector3d y = M * x;
      for (int c = 0; c < 3; ++c)
        out(index(c)) = y(c);
    }
}

std::vector<Eigen::Matrix3d> CorotatedRelaxedEnergy::rotations(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == dof_count(), "{} DOFs for {}", q.size(), dof_count());
  std::vector<Eigen::Matrix3d> out;
  for (const Part& part : m_parts)
    out.push_back(constitutive::polar_decomposition(deformation_svd(part, q)).R);
  return out;
}

} // namespace framesim::energy

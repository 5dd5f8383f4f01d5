// A stiffness by parts, each corotated: per-part rotations of the frames' DOFs.
#include "framesim/energy/corotated_parts_energy.hpp"

#include <algorithm>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <oneapi/tbb/parallel_for.h>

#include "framesim/constitutive/polar_decomposition.hpp"
#include "framesim/constitutive/rotation_variant_svd.hpp"
#include "framesim/core/error.hpp"
#include "framesim/core/tensor_layout.hpp"
#include "framesim/energy/frame_vectors.hpp"

namespace framesim::energy {

CorotatedPartsEnergy::CorotatedPartsEnergy(kinematics::FrameType type, Eigen::VectorXd rest,
                                           std::span<const StiffnessPart> parts, bool project_rigid_modes)
    : m_rest(std::move(rest)) {
  const int dofs = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  const Eigen::Index n = m_rest.size();
  FRAMESIM_CHECK(n % dofs == 0, "{} DOFs for frames of {}", n, dofs);
  m_dense =
      parts.empty() || std::any_of(parts.begin(), parts.end(), [](const StiffnessPart& p) { return p.dofs.empty(); });
  for (const StiffnessPart& source : parts) {
    std::vector<Eigen::Index> local = source.dofs; // local index -> DOF
    if (local.empty())
      for (Eigen::Index d = 0; d < n; ++d)
        local.push_back(d);
    const auto m = static_cast<Eigen::Index>(local.size());
    FRAMESIM_CHECK(m % dofs == 0 && source.K.rows() == m && source.K.cols() == m && source.gradient.rows() == 9 &&
                       source.gradient.cols() == m,
                   "a part of {} DOFs with a {}x{} stiffness and a {}x{} gradient", m, source.K.rows(), source.K.cols(),
                   source.gradient.rows(), source.gradient.cols());
    for (Eigen::Index k = 0; k < m; ++k) // whole frames, each in its DOF order
      FRAMESIM_CHECK(
          local[static_cast<std::size_t>(k)] == local[static_cast<std::size_t>(k - k % dofs)] + k % dofs &&
              local[static_cast<std::size_t>(k - k % dofs)] % dofs == 0 && local[static_cast<std::size_t>(k)] < n,
          "a part's DOF {} (entry {}) is not a whole frame's among {} DOFs", local[static_cast<std::size_t>(k)], k, n);
    Part part;
    part.vectors = m / 3;
    part.order.resize(static_cast<std::size_t>(m));
    part.slot.resize(static_cast<std::size_t>(m));
    part.within.resize(static_cast<std::size_t>(m));
    std::vector<Eigen::Index> position(static_cast<std::size_t>(m)); // component-major index of local DOF
    Eigen::Index b = 0;
    for (Eigen::Index frame = 0; frame < m / dofs; ++frame) {
      const Eigen::Index base = frame * dofs;
      // The frame's 3-vectors: its translation, then each column c of Q (DOFs 3 + r·M + c, r = 0..2).
      for (int v = 0; v <= monomials; ++v, ++b)
        for (int c = 0; c < 3; ++c) {
          const Eigen::Index k = frame_vector_dof(base, monomials, v, c);
          const auto i = static_cast<std::size_t>(c * part.vectors + b);
          position[static_cast<std::size_t>(k)] = static_cast<Eigen::Index>(i);
          part.order[i] = local[static_cast<std::size_t>(k)];
          part.slot[i] = static_cast<std::int32_t>(frame);
          part.within[i] = static_cast<std::int32_t>(k - base);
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
    part.rest.resize(part.vectors, 3);
    for (Eigen::Index i = 0; i < m; ++i)
      part.rest(i % part.vectors, i / part.vectors) = m_rest(part.order[static_cast<std::size_t>(i)]);
    // K_p ← P K_p P, P the orthogonal projector off the part's infinitesimal rigid motions at rest: the three
    // translations (each frame's translation moves, its Q does not) and the three rotations (every 3-vector q_b
    // turns, δq_b = e_k × q_b). K_p annihilates them in exact arithmetic (the fine elements do), but only to the
    // round-off of the fine solves, which a rigid motion of stiff parts by metres would turn into energy and
    // forces: a floor under the gradient that Newton cannot get below. P K_p P is K_p where that holds and sees
    // no rigid motion in floating point.
    if (project_rigid_modes) {
      const Eigen::Index T = part.vectors;
      Eigen::MatrixXd modes = Eigen::MatrixXd::Zero(m, 6);
      for (Eigen::Index v = 0; v < T; ++v) {
        if (v % (1 + monomials) == 0) // a frame's translation (its first 3-vector)
          for (int c = 0; c < 3; ++c)
            modes(c * T + v, c) = 1.0;
        const Eigen::Vector3d rest_v = part.rest.row(v).transpose();
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d turned = Eigen::Vector3d::Unit(k).cross(rest_v);
          for (int c = 0; c < 3; ++c)
            modes(c * T + v, 3 + k) = turned(c);
        }
      }
      // An orthonormal basis of their span (the rotations of a part at the origin may be dependent: rank-revealing).
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(modes);
      const Eigen::Index rank = qr.rank();
      const Eigen::MatrixXd Q = (qr.householderQ() * Eigen::MatrixXd::Identity(m, 6)).leftCols(rank);
      const Eigen::MatrixXd KQ = part.K * Q;
      const Eigen::MatrixXd QKQ = Q.transpose() * KQ;
      part.K -= Q * KQ.transpose() + KQ * Q.transpose();
      part.K += Q * QKQ * Q.transpose();
      part.K = (0.5 * (part.K + part.K.transpose())).eval();
    }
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
  if (m_dense) {
    m_hessian.resize(n, n);
    return;
  }
  // The block pattern of the frame pairs that share a part, and each part's block indices.
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  const auto frame_of = [&](const StiffnessPart& source, Eigen::Index k) {
    return static_cast<std::int32_t>(source.dofs[static_cast<std::size_t>(k * dofs)] / dofs);
  };
  for (const StiffnessPart& source : parts) {
    const auto frames = static_cast<Eigen::Index>(source.dofs.size()) / dofs;
    for (Eigen::Index a = 0; a < frames; ++a)
      for (Eigen::Index b = a; b < frames; ++b)
        pairs.emplace_back(frame_of(source, a), frame_of(source, b));
  }
  m_pattern = BlockPattern(static_cast<std::int32_t>(n / dofs), dofs, pairs);
  m_positions = m_pattern.assembled_positions();
  m_blocks.assign(m_pattern.value_count(), 0.0);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const auto frames = static_cast<Eigen::Index>(parts[p].dofs.size()) / dofs;
    Part& part = m_parts[p];
    part.blocks.resize(static_cast<std::size_t>(frames * frames));
    for (Eigen::Index b = 0; b < frames; ++b)
      for (Eigen::Index a = 0; a < frames; ++a)
        part.blocks[static_cast<std::size_t>(b * frames + a)] =
            m_pattern.block(frame_of(parts[p], a), frame_of(parts[p], b));
  }
}

Eigen::Matrix3d CorotatedPartsEnergy::deformation(const Part& part, const Eigen::VectorXd& q) const {
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity(); // I + G_p Δq, row-major vec
  for (Eigen::Index i = 0; i < 3 * part.vectors; ++i) {
    const double dq = q(part.order[static_cast<std::size_t>(i)]) - part.rest(i % part.vectors, i / part.vectors);
    for (int k = 0; k < 9; ++k)
      F(k / 3, k % 3) += part.G(k, i) * dq;
  }
  return F;
}

constitutive::RotationVariantSvd CorotatedPartsEnergy::deformation_svd(const Part& part,
                                                                       const Eigen::VectorXd& q) const {
  return constitutive::rotation_variant_svd(deformation(part, q));
}

void CorotatedPartsEnergy::evaluate(const Part& part, const Eigen::VectorXd& q, bool force) const {
  State& s = part.state;
  const Eigen::Index T = part.vectors;
  for (Eigen::Index i = 0; i < 3 * T; ++i)
    s.q(i % T, i / T) = q(part.order[static_cast<std::size_t>(i)]);
  s.F = deformation(part, q);
  s.svd = constitutive::rotation_variant_svd(s.F);
  const constitutive::RotationVariantSvd& svd = s.svd;
  s.R = constitutive::polar_decomposition(svd).R;
  s.r.noalias() = s.q * s.R; // row b: (R_pᵀ q_b)ᵀ = q_bᵀ R_p
  s.r -= part.rest;
  const Eigen::Map<const Eigen::VectorXd> r(s.r.data(), 3 * T);
  s.f.noalias() = part.K * r;
  s.energy = 0.5 * r.dot(s.f);
  if (force)
    evaluate_force(part);
}

void CorotatedPartsEnergy::evaluate_force(const Part& part) const {
  State& s = part.state;
  const Eigen::Index T = part.vectors;
  const constitutive::RotationVariantSvd& svd = s.svd;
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

void CorotatedPartsEnergy::evaluate_all(const Eigen::VectorXd& q, bool force) const {
  if (m_state_q.size() == q.size() && m_state_q == q && (m_state_force || !force))
    return; // every part's state is that of q already
  const bool same = m_state_q.size() == q.size() && m_state_q == q;
  // At the same q only the force is missing: the energy's evaluation (K_p r) stays.
  tbb::parallel_for(std::size_t{0}, m_parts.size(), [&](std::size_t p) {
    if (same)
      evaluate_force(m_parts[p]);
    else
      evaluate(m_parts[p], q, force);
  });
  m_state_q = q;
  m_state_force = force || (same && m_state_force);
  if (m_products_q.size() != q.size() || m_products_q != q)
    m_products_valid = false; // the rotation terms in the states are not those of the rotations now there
}

double CorotatedPartsEnergy::value(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == dof_count(), "{} DOFs for {}", q.size(), dof_count());
  evaluate_all(q, false);
  double sum = 0.0; // in part order: the same bits whatever the threads
  for (const Part& part : m_parts)
    sum += part.state.energy;
  return sum;
}

Eigen::VectorXd CorotatedPartsEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dof_count());
  add_gradient(q, 1.0, g);
  return g;
}

void CorotatedPartsEnergy::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  FRAMESIM_CHECK(q.size() == dof_count() && g.size() == dof_count(), "{} DOFs, {} gradient entries for {}", q.size(),
                 g.size(), dof_count());
  evaluate_all(q, true);
  for (const Part& part : m_parts) // in part order: the same bits whatever the threads
    for (Eigen::Index i = 0; i < part.state.force.size(); ++i)
      g(part.order[static_cast<std::size_t>(i)]) += weight * part.state.force(i);
}

void CorotatedPartsEnergy::part_hessian(const Part& part, const Eigen::VectorXd& q, bool stress, Eigen::MatrixXd& KR,
                                        Eigen::MatrixXd& out) const {
  (void)q; // evaluate_all(q, ...) came first (assemble_hessian())
  const Eigen::Matrix3d& R = part.state.R;
  const Eigen::Index T = part.vectors;
  if (KR.rows() < 3 * T) { // grown once, to the largest part
    KR.resize(3 * T, 3 * T);
    out.resize(3 * T, 3 * T);
  }
  // (R ⊗ I_T) K (R ⊗ I_T)ᵀ in T × T blocks: H_ab = Σ_cd R_ac K_cd R_bd; KR's blocks (c, b) = Σ_d K_cd R_bd.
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
  prepare_rotation_terms(part, stress, true);
  add_rotation_terms(part, stress, out.topLeftCorner(3 * T, 3 * T));
}

void CorotatedPartsEnergy::assemble_hessian(const Eigen::VectorXd& q, bool stress) const {
  evaluate_all(q, false);
  if (m_dense)
    m_hessian.setZero();
  else
    std::fill(m_blocks.begin(), m_blocks.end(), 0.0);
  const auto n = static_cast<std::size_t>(m_pattern.block_size());
  // Parts turned in parallel a batch at a time, added in part order (the same bits whatever the threads).
  const std::size_t batch = m_dense ? 8 : 64;
  m_turn.resize(batch);
  m_turned.resize(batch);
  for (std::size_t first = 0; first < m_parts.size(); first += batch) {
    const std::size_t count = std::min(batch, m_parts.size() - first);
    tbb::parallel_for(std::size_t{0}, count,
                      [&](std::size_t k) { part_hessian(m_parts[first + k], q, stress, m_turn[k], m_turned[k]); });
    for (std::size_t k = 0; k < count; ++k) {
      const Part& part = m_parts[first + k];
      const Eigen::MatrixXd& H = m_turned[k];
      const auto m = static_cast<Eigen::Index>(part.order.size());
      if (m_dense) {
        for (Eigen::Index j = 0; j < m; ++j) {
          const Eigen::Index col = part.order[static_cast<std::size_t>(j)];
          for (Eigen::Index i = 0; i < m; ++i)
            m_hessian(part.order[static_cast<std::size_t>(i)], col) += H(i, j);
        }
        continue;
      }
      // Block (slot a, slot b) of the pattern, column-major n × n: entry (within_i, within_j), symmetrised.
      const auto frames = static_cast<std::size_t>(m) / n;
      for (Eigen::Index j = 0; j < m; ++j) {
        const auto sj = static_cast<std::size_t>(part.slot[static_cast<std::size_t>(j)]);
        const auto wj = static_cast<std::size_t>(part.within[static_cast<std::size_t>(j)]);
        for (Eigen::Index i = 0; i < m; ++i) {
          const auto si = static_cast<std::size_t>(part.slot[static_cast<std::size_t>(i)]);
          const auto wi = static_cast<std::size_t>(part.within[static_cast<std::size_t>(i)]);
          const auto block = static_cast<std::size_t>(part.blocks[sj * frames + si]);
          m_blocks[block * n * n + wj * n + wi] += 0.5 * (H(i, j) + H(j, i));
        }
      }
    }
  }
  m_products_q = q; // the parts' states hold the rotation terms of (q, stress) now
  m_products_stress = stress;
  m_products_valid = true;
}

void CorotatedPartsEnergy::prepare_rotation_terms(const Part& part, bool stress, bool assembly) const {
  // With w = G dq and dR = Σ_k λ_k (t_k · w) T_k (the three twist modes of ∂R/∂F), dr = Rᵀ ⊙ dq + dRᵀ ⊙ q, so
  // J_r = Rᵀ⊙ + Σ_k λ_k u_k g_kᵀ with u_k = T_kᵀ ⊙ q and g_k = Gᵀ t_k: Jᵀ K J adds
  // Σ_k λ_k (a_k g_kᵀ + g_k a_kᵀ) + Σ_kj λ_k λ_j (u_k · K u_j) g_k g_jᵀ, a_k = R ⊙ K u_k. The stress terms
  // d(R ⊙ f) ∋ dR ⊙ f and d(Gᵀ Dᵀ vec(Σ_b q_b f_bᵀ)) ∋ Gᵀ Dᵀ vec(Σ_b dq_b f_bᵀ) add Σ_k λ_k (c_k g_kᵀ + g_k c_kᵀ),
  // c_k = T_k ⊙ f. Left out: the derivative of ∂R/∂F itself, contracted with Σ_b q_b f_bᵀ, whose part that ∂R/∂F
  // sees is the parts' torque, second order in r.
  State& s = part.state;
  const Eigen::Index T = part.vectors;
  // evaluate() at q came first (part_hessian()): its F_p and SVD are those of q.
  const constitutive::RotationDerivativeModes modes = constitutive::rotation_derivative_modes(s.svd);
  const Eigen::Map<const Eigen::MatrixXd> f(s.f.data(), T, 3);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Matrix3d Tk = unflatten(modes.twist[static_cast<std::size_t>(k)]);
    Eigen::Map<Eigen::MatrixXd>(s.U.col(k).data(), T, 3).noalias() = s.q * Tk;           // rows q_bᵀ T_k
    Eigen::Map<Eigen::MatrixXd>(s.C.col(k).data(), T, 3).noalias() = f * Tk.transpose(); // rows f_bᵀ T_kᵀ
    s.Gt.col(k).noalias() = part.G.transpose() * modes.twist[static_cast<std::size_t>(k)];
  }
  s.lambda = modes.eigenvalue;
  if (assembly) {
    prepare_assembly_terms(part, stress);
  }
  if (stress)
    prepare_stress_second(part);
}

void CorotatedPartsEnergy::prepare_assembly_terms(const Part& part, bool stress) const {
  State& s = part.state;
  const Eigen::Index T = part.vectors;
  for (int k = 0; k < 3; ++k) // matrix-vector products: no blocking workspace
    s.KU.col(k).noalias() = part.K * s.U.col(k);
  for (int k = 0; k < 3; ++k)
    Eigen::Map<Eigen::MatrixXd>(s.A.col(k).data(), T, 3).noalias() =
        Eigen::Map<const Eigen::MatrixXd>(s.KU.col(k).data(), T, 3) * s.R.transpose();
  Eigen::Matrix3d E;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      E(k, j) = s.U.col(k).dot(s.KU.col(j));
  const Eigen::Vector3d& lambda = s.lambda;
  s.cross = s.A; // Σ_k λ_k (a_k + c_k) g_kᵀ, symmetrised
  if (stress)
    s.cross += s.C;
  for (int k = 0; k < 3; ++k)
    s.cross.col(k) *= lambda(k);
  const Eigen::Matrix3d weighted = lambda.asDiagonal() * E * lambda.asDiagonal();
  s.GtE.noalias() = s.Gt * weighted;
}

void CorotatedPartsEnergy::prepare_stress_second(const Part& part) const {
  State& s = part.state;
  const Eigen::Map<const Eigen::MatrixXd> f(s.f.data(), part.vectors, 3);
  // The gradient's Gᵀ (∂R/∂F)ᵀ vec(M), M = Σ_b q_b f_bᵀ, differentiated through ∂R/∂F at fixed M: the Hessian
  // in F of ⟨R(F), M⟩, a 9×9 matrix of F alone, by central differences of the closed-form ∂R/∂F (its twist
  // modes' own derivative would need the SVD's second derivatives). M's symmetric part, first order in r, makes
  // this term as large as the others.
  const Eigen::Matrix3d& F = s.F;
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
  s.second = 0.5 * (second + second.transpose());
}

void CorotatedPartsEnergy::add_rotation_terms(const Part& part, bool stress, Eigen::Ref<Eigen::MatrixXd> H) const {
  State& s = part.state;
  H.noalias() += s.cross * s.Gt.transpose();
  H.noalias() += s.Gt * s.cross.transpose();
  H.noalias() += s.GtE * s.Gt.transpose();
  if (!stress)
    return;
  s.SG.noalias() = s.second * part.G;
  H.noalias() += part.G.transpose() * s.SG;
}

void CorotatedPartsEnergy::add_hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                             const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(q.size() == dof_count() && v.size() == dof_count() && out.size() == dof_count(),
                 "{}, {} and {} entries for {} DOFs", q.size(), v.size(), out.size(), dof_count());
  // The projected tangent leaves out the stress terms, as in the assembly.
  const bool stress = tangent != solve::Tangent::PROJECTED;
  if (!m_products_valid || m_products_q.size() != q.size() || m_products_q != q || m_products_stress != stress) {
    evaluate_all(q, false);
    tbb::parallel_for(std::size_t{0}, m_parts.size(),
                      [&](std::size_t p) { prepare_rotation_terms(m_parts[p], stress, false); });
    m_products_q = q;
    m_products_stress = stress;
    m_products_valid = true;
  }
  // Per part, in its local order (x: the part's share of v, T 3-vectors as the rows of x(b, c) = x[c·T + b]; R̃ turns
  // each), the terms of prepare_rotation_terms() regrouped around one multiplication by K_p:
  //   H_p x = R̃ z + C (λ∘g) + Gt (λ∘(Uᵀ z + Cᵀ x)) [+ Gᵀ S G x],  z = K_p (R̃ᵀ x + U (λ∘g)),  g = Gtᵀ x,
  // since a_k = R̃ K u_k gives A (λ∘g) = R̃ K U (λ∘g) and Aᵀ x = Uᵀ K R̃ᵀ x, and E = Uᵀ K U (the C terms with the
  // stress only).
  tbb::parallel_for(std::size_t{0}, m_parts.size(), [&](std::size_t p) {
    const Part& part = m_parts[p];
    State& s = part.state;
    const Eigen::Index T = part.vectors;
    s.x.resize(3 * T);
    s.y.resize(3 * T);
    s.z.resize(3 * T);
    for (Eigen::Index i = 0; i < 3 * T; ++i)
      s.x(i) = v(part.order[static_cast<std::size_t>(i)]);
    const Eigen::Map<const Eigen::MatrixXd> X(s.x.data(), T, 3);
    Eigen::Map<Eigen::MatrixXd> Y(s.y.data(), T, 3);
    const Eigen::Vector3d g = s.Gt.transpose() * s.x; // fixed-size results: no temporaries on the heap
    const Eigen::Vector3d lg = s.lambda.cwiseProduct(g);
    Y.noalias() = X * s.R; // rows: (R_pᵀ x_b)ᵀ
    s.y.noalias() += s.U * lg;
    s.z.noalias() = part.K * s.y;
    Y.noalias() = Eigen::Map<const Eigen::MatrixXd>(s.z.data(), T, 3) * s.R.transpose(); // R̃ z
    Eigen::Vector3d t = s.U.transpose() * s.z;
    if (stress) {
      const Eigen::Vector3d cx = s.C.transpose() * s.x;
      t += cx;
      s.y.noalias() += s.C * lg;
      const Vector9d Gx = part.G * s.x;
      const Vector9d SGx = s.second * Gx;
      s.y.noalias() += part.G.transpose() * SGx;
    }
    const Eigen::Vector3d lt = s.lambda.cwiseProduct(t);
    s.y.noalias() += s.Gt * lt;
  });
  for (const Part& part : m_parts) // in part order: the same bits whatever the threads
    for (Eigen::Index i = 0; i < part.state.y.size(); ++i)
      out(part.order[static_cast<std::size_t>(i)]) += weight * part.state.y(i);
}

Eigen::SparseMatrix<double> CorotatedPartsEnergy::hessian(const Eigen::VectorXd& q) const {
  assemble_hessian(q, true);
  if (!m_dense)
    return m_pattern.assemble(m_blocks);
  Eigen::SparseMatrix<double> out = hessian_pattern();
  const Eigen::MatrixXd H = 0.5 * (m_hessian + m_hessian.transpose());
  std::copy(H.data(), H.data() + H.size(), out.valuePtr());
  return out;
}

Eigen::SparseMatrix<double> CorotatedPartsEnergy::hessian_pattern() const {
  if (!m_dense) // the frame pairs that share a part
    return m_pattern.assemble(std::vector<double>(m_pattern.value_count(), 0.0));
  // Dense: every part couples every DOF (the fine field of a frame reaches the whole object).
  const Eigen::Index n = dof_count();
  std::vector<Eigen::Triplet<double>> entries; // explicit zeros: setFromTriplets keeps them
  entries.reserve(static_cast<std::size_t>(n * n));
  for (Eigen::Index c = 0; c < n; ++c)
    for (Eigen::Index r = 0; r < n; ++r)
      entries.emplace_back(r, c, 0.0);
  Eigen::SparseMatrix<double> pattern(n, n);
  pattern.setFromTriplets(entries.begin(), entries.end());
  return pattern;
}

void CorotatedPartsEnergy::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                              std::span<const std::int32_t> slots, std::span<double> values) const {
  // The projected tangent leaves out the stress terms, which can make the tangent indefinite: Jᵀ K J is PSD.
  const bool stress = tangent != solve::Tangent::PROJECTED;
  if (!m_dense) {
    FRAMESIM_CHECK(slots.size() == m_blocks.size(), "{} slots for a pattern of {} entries", slots.size(),
                   m_blocks.size());
    assemble_hessian(q, stress);
    for (std::size_t v = 0; v < m_blocks.size(); ++v)
      if (const std::int32_t slot = slots[static_cast<std::size_t>(m_positions[v])]; slot >= 0)
        values[static_cast<std::size_t>(slot)] += weight * m_blocks[v];
    return;
  }
  const Eigen::Index n = dof_count();
  FRAMESIM_CHECK(static_cast<Eigen::Index>(slots.size()) == n * n, "{} slots for a dense {}x{} Hessian", slots.size(),
                 n, n);
  assemble_hessian(q, stress);
  // The pattern is dense and column-major: its k-th entry is H(k % n, k / n); symmetrised on the fly.
  std::size_t k = 0;
  for (Eigen::Index col = 0; col < n; ++col)
    for (Eigen::Index row = 0; row < n; ++row, ++k)
      if (slots[k] >= 0)
        values[static_cast<std::size_t>(slots[k])] += weight * 0.5 * (m_hessian(row, col) + m_hessian(col, row));
}

CorotatedPartsEnergy::PartRotation CorotatedPartsEnergy::part_rotation(std::size_t p, const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(p < m_parts.size() && q.size() == dof_count(), "part {} of {}, {} DOFs for {}", p, m_parts.size(),
                 q.size(), dof_count());
  if (m_state_q.size() == q.size() && m_state_q == q) { // the part's state has F_p's SVD at q
    const constitutive::RotationVariantSvd& svd = m_parts[p].state.svd;
    return {m_parts[p].state.R, constitutive::rotation_derivative(svd)};
  }
  const constitutive::RotationVariantSvd svd = deformation_svd(m_parts[p], q);
  return {constitutive::polar_decomposition(svd).R, constitutive::rotation_derivative(svd)};
}

void CorotatedPartsEnergy::add_part_gradient_transpose(std::size_t p, const Eigen::Matrix<double, 9, 1>& v,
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

std::vector<Eigen::Matrix3d> CorotatedPartsEnergy::rotations(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == dof_count(), "{} DOFs for {}", q.size(), dof_count());
  std::vector<Eigen::Matrix3d> out;
  for (const Part& part : m_parts)
    out.push_back(constitutive::polar_decomposition(deformation_svd(part, q)).R);
  return out;
}

} // namespace framesim::energy

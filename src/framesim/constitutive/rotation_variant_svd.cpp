#include "framesim/constitutive/rotation_variant_svd.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/LU>

namespace framesim::constitutive {

namespace {

/// Cyclic Jacobi eigen-decomposition of the symmetric S = FᵀF in place: S ← VᵀSV (diagonal on return), V
/// accumulated. Each rotation annihilates S(p, q) exactly (Golub & Van Loan, Alg. 8.5.2); a pair is skipped when
/// |S(p, q)| <= ε √(S(p, p) S(q, q)), the criterion of high relative accuracy (Demmel & Veselić 1992). Converges
/// quadratically: 3–5 sweeps in double precision.
void symmetric_jacobi(Eigen::Matrix3d& S, Eigen::Matrix3d& V) {
  constexpr double EPS = std::numeric_limits<double>::epsilon();
  constexpr int PAIRS[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  const double tiny = std::numeric_limits<double>::min() / EPS;
  for (int sweep = 0; sweep < 12; ++sweep) {
    bool rotated = false;
    for (const auto& pair : PAIRS) {
      const int p = pair[0];
      const int q = pair[1];
      const double apq = S(p, q);
      if (std::abs(apq) <= EPS * std::sqrt(std::abs(S(p, p) * S(q, q))) || std::abs(apq) < tiny)
        continue;
      rotated = true;
      const double theta = (S(q, q) - S(p, p)) / (2.0 * apq);
      const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
      const double c = 1.0 / std::sqrt(t * t + 1.0);
      const double s = t * c;
      // S ← JᵀSJ with J the rotation in the (p, q) plane; S stays symmetric, only rows/columns p, q change.
      const int r = 3 - p - q; // the third index
      const double srp = S(r, p), srq = S(r, q);
      S(r, p) = S(p, r) = c * srp - s * srq;
      S(r, q) = S(q, r) = s * srp + c * srq;
      S(p, p) -= t * apq;
      S(q, q) += t * apq;
      S(p, q) = S(q, p) = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double vkp = V(k, p), vkq = V(k, q);
        V(k, p) = c * vkp - s * vkq;
        V(k, q) = s * vkp + c * vkq;
      }
    }
    if (!rotated)
      break;
  }
}

/// A Givens rotation zeroing b in (a, b): c a + s b = r >= 0, −s a + c b = 0.
void givens(double a, double b, double& c, double& s) {
  const double r = std::sqrt(a * a + b * b); // no overflow: F is scaled to entries <= 1
  if (r == 0.0) {
    c = 1.0;
    s = 0.0;
  } else {
    c = a / r;
    s = b / r;
  }
}

/// Applies the rotation to rows i and k of B (left) and to columns i and k of U (so that U B stays constant).
void rotate_rows(Eigen::Matrix3d& B, Eigen::Matrix3d& U, int i, int k, double c, double s) {
  for (int j = 0; j < 3; ++j) {
    const double bi = B(i, j), bk = B(k, j);
    B(i, j) = c * bi + s * bk;
    B(k, j) = -s * bi + c * bk;
    const double ui = U(j, i), uk = U(j, k);
    U(j, i) = c * ui + s * uk;
    U(j, k) = -s * ui + c * uk;
  }
}

} // namespace

RotationVariantSvd rotation_variant_svd(const Eigen::Matrix3d& F) {
  // McAdams et al. 2011, in double precision with exact Jacobi rotations: V from the eigenvectors of FᵀF, then
  // U and Σ from the Givens QR of F V = U R, R ≈ diag(Σ) upper triangular. The QR keeps the small singular values
  // accurate in absolute terms (as a two-sided Jacobi SVD of F), with no division by σ.
  // Scale by a power of two (exact) so that the largest entry is in [0.5, 1]: FᵀF neither overflows nor underflows.
  const double largest = F.cwiseAbs().maxCoeff();
  if (largest == 0.0)
    return {Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()};
  if (!std::isfinite(largest)) // NaN or inf in F: NaN values, so that energies and stresses report it
    return {Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()),
            Eigen::Matrix3d::Identity()};
  int exponent = 0;
  (void)std::frexp(largest, &exponent);
  const Eigen::Matrix3d Fs = F * std::ldexp(1.0, -exponent);
  Eigen::Matrix3d S = Fs.transpose() * Fs;
  Eigen::Matrix3d V = Eigen::Matrix3d::Identity();
  symmetric_jacobi(S, V);
  // Sort the eigenvalues (σ²) descending, with their vectors.
  Eigen::Vector3d lambda = S.diagonal();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2 - i; ++j)
      if (lambda[j] < lambda[j + 1]) {
        std::swap(lambda[j], lambda[j + 1]);
        V.col(j).swap(V.col(j + 1));
      }
  if (V.determinant() < 0.0)
    V.col(2) *= -1.0;
  // Givens QR of B = F V: zero B(1, 0), B(2, 0), then B(2, 1); U = product of the rotations, a proper rotation.
  Eigen::Matrix3d B = Fs * V;
  Eigen::Matrix3d U = Eigen::Matrix3d::Identity();
  double c = 1.0, s = 0.0;
  givens(B(0, 0), B(1, 0), c, s);
  rotate_rows(B, U, 0, 1, c, s);
  givens(B(0, 0), B(2, 0), c, s);
  rotate_rows(B, U, 0, 2, c, s);
  givens(B(1, 1), B(2, 1), c, s);
  rotate_rows(B, U, 1, 2, c, s);
  // B is now R: σ0 = R(0, 0) >= 0 and σ1 = R(1, 1) >= 0 by the Givens convention, σ2 = R(2, 2) carries det F.
  RotationVariantSvd out;
  out.U = U;
  out.V = V;
  out.sigma = std::ldexp(1.0, exponent) * B.diagonal();
  // Round-off can leave |σ1| a few ulps below |σ2| for (nearly) equal values: order them as documented.
  if (out.sigma[1] < std::abs(out.sigma[2]))
    out.sigma[1] = std::abs(out.sigma[2]);
  if (out.sigma[0] < out.sigma[1])
    out.sigma[0] = out.sigma[1];
  return out;
}

} // namespace framesim::constitutive

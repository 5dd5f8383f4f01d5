// BodyContactEnergy: gradient and exact Hessian against finite differences on two small plates, PSD projected
// Hessians on a fixed pattern, action = reaction, the continuous-collision step bound (no tunnelling through
// thin triangles), +inf on contact and the broad phase against brute force on a random cloud.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include <Eigen/Eigenvalues>

#include "framesim/contact/barrier.hpp"
#include "framesim/contact/body_contact_energy.hpp"
#include "framesim/contact/conservative_advancement.hpp"
#include "framesim/contact/edge_edge_distance.hpp"
#include "framesim/contact/point_triangle_distance.hpp"
#include "framesim/core/error.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "support/finite_difference.hpp"

namespace framesim::contact {
namespace {

constexpr double DHAT = 0.1;
constexpr Eigen::Index BODY_DOFS = 24; // two affine frames

std::vector<Eigen::Vector3d> frames_at(const Eigen::Vector3d& origin) {
  return {origin, origin + Eigen::Vector3d::UnitX()};
}

/// A body of two affine frames at its first point `rest[0]` and `rest[0]` + (1, 0, 0) blending its points by their
/// x offset s (weights 1 − s, s, clamped to [0, 1]), as the obstacle test's bar_points(); areas 0.01 to 0.05 m².
ContactSurface make_surface(const std::vector<Eigen::Vector3d>& rest,
                            std::vector<std::array<std::int32_t, 3>> triangles, Eigen::Index dof_offset) {
  const Eigen::Vector3d origin = rest.front();
  std::vector<kinematics::PointInfluences> points;
  std::vector<double> areas;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    kinematics::PointInfluences p;
    const double s = std::clamp(rest[i].x() - origin.x(), 0.0, 1.0);
    p.rest_position = rest[i];
    p.influences = {{0, 1.0 - s, {-1, 0, 0}, Eigen::Matrix3d::Zero()}, {1, s, {1, 0, 0}, Eigen::Matrix3d::Zero()}};
    points.push_back(p);
    areas.push_back(0.01 * static_cast<double>(1 + i % 5));
  }
  ContactSurface surface;
  surface.points.map =
      kinematics::LinearMap(kinematics::FrameType::AFFINE, frames_at(origin), points, kinematics::MapOrder::POINT);
  surface.points.areas = areas;
  surface.triangles = std::move(triangles);
  surface.dof_offset = dof_offset;
  return surface;
}

/// A 3×3 grid of points at spacing 0.5 from `corner` in the plane z = corner.z, eight triangles, CCW seen from
/// +z when `up` (else reversed).
ContactSurface plate(const Eigen::Vector3d& corner, bool up, Eigen::Index dof_offset) {
  std::vector<Eigen::Vector3d> rest;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      rest.push_back(corner + Eigen::Vector3d(0.5 * i, 0.5 * j, 0.0));
  std::vector<std::array<std::int32_t, 3>> triangles;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const std::int32_t v = 3 * j + i;
      triangles.push_back({v, v + 1, v + 4});
      triangles.push_back({v, v + 4, v + 3});
    }
  if (!up)
    for (auto& t : triangles)
      std::swap(t[1], t[2]);
  return make_surface(rest, triangles, dof_offset);
}

ContactParameters parameters(double dhat = DHAT) {
  ContactParameters p;
  p.dhat = dhat;
  p.stiffness = 1e3;
  return p;
}

/// Body 0: a plate in z = 0; body 1: a plate 5 cm above it, shifted by (0.04, 0.06) so that its points lie over
/// the lower plate's faces, near its edges and beyond its corner (all three kinds of regions, both ways).
BodyContactEnergy two_plates() {
  return BodyContactEnergy({plate({0, 0, 0}, true, 0), plate({0.04, 0.06, 0.05}, false, BODY_DOFS)}, 2 * BODY_DOFS,
                           {{0, 1}}, parameters(), true);
}

Eigen::VectorXd rest_q(const BodyContactEnergy& energy) {
  Eigen::VectorXd q(energy.dof_count());
  for (const ContactSurface& s : energy.surfaces()) {
    const Eigen::Vector3d origin = s.points.map.rest_position(0);
    q.segment(s.dof_offset, BODY_DOFS) = kinematics::rest_dofs(kinematics::FrameType::AFFINE, frames_at(origin));
  }
  return q;
}

Eigen::VectorXd perturbed(const Eigen::VectorXd& q, double scale, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd r = q;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    r[i] += scale * u(rng);
  return r;
}

using Positions = std::vector<std::vector<Eigen::Vector3d>>;

Positions positions(const BodyContactEnergy& energy, const Eigen::VectorXd& q) {
  Positions x;
  for (const ContactSurface& s : energy.surfaces())
    x.push_back(s.points.map.points(Eigen::VectorXd(q.segment(s.dof_offset, s.points.map.dof_count()))));
  return x;
}

/// Calls f(point_body, point, triangle_body, triangle, distance) for every point–triangle pair of every colliding
/// body pair: the brute force the broad phase must agree with.
template <class F>
void for_all_pairs(const BodyContactEnergy& energy, const Positions& x, const F& f) {
  for (const auto& [i, j] : energy.pairs())
    for (const auto& [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
      const ContactSurface& tb = energy.surfaces()[static_cast<std::size_t>(b)];
      for (std::size_t p = 0; p < x[static_cast<std::size_t>(a)].size(); ++p)
        for (std::size_t t = 0; t < tb.triangles.size(); ++t) {
          const auto& tri = tb.triangles[t];
          const auto& xb = x[static_cast<std::size_t>(b)];
          f(a, p, b, t,
            point_triangle_distance_value(x[static_cast<std::size_t>(a)][p], xb[static_cast<std::size_t>(tri[0])],
                                          xb[static_cast<std::size_t>(tri[1])], xb[static_cast<std::size_t>(tri[2])]));
        }
    }
}

/// The unique edges of a surface's triangles.
std::vector<std::array<std::int32_t, 2>> edges_of(const ContactSurface& s) {
  std::vector<std::array<std::int32_t, 2>> edges;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k)
      edges.push_back({std::min(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]),
                       std::max(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)])});
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

/// Calls f(body a, edge a, body b, edge b, distance, [a0, a1, b0, b1] indices) for every edge pair of every
/// colliding body pair (a < b).
template <class F>
void for_all_edge_pairs(const BodyContactEnergy& energy, const Positions& x, const F& f) {
  for (const auto& [i, j] : energy.pairs()) {
    const auto ei = edges_of(energy.surfaces()[static_cast<std::size_t>(i)]);
    const auto ej = edges_of(energy.surfaces()[static_cast<std::size_t>(j)]);
    const auto& xi = x[static_cast<std::size_t>(i)];
    const auto& xj = x[static_cast<std::size_t>(j)];
    for (const auto& a : ei)
      for (const auto& b : ej)
        f(i, a, j, b,
          edge_edge_distance_value(xi[static_cast<std::size_t>(a[0])], xi[static_cast<std::size_t>(a[1])],
                                   xj[static_cast<std::size_t>(b[0])], xj[static_cast<std::size_t>(b[1])]));
  }
}

/// The energy summed pair by pair over every point–triangle and edge–edge pair, the edges' mollifier written out.
double brute_force_value(const BodyContactEnergy& energy, const Eigen::VectorXd& q) {
  double sum = 0.0;
  const double dhat = energy.parameters().dhat;
  const Positions x = positions(energy, q);
  for_all_pairs(energy, x, [&](int a, std::size_t p, int, std::size_t, double d) {
    sum += energy.surfaces()[static_cast<std::size_t>(a)].points.areas[p] * barrier(d, dhat);
  });
  for_all_edge_pairs(energy, x, [&](int i, const auto& a, int j, const auto& b, double d) {
    if (d >= dhat)
      return;
    const ContactSurface& si = energy.surfaces()[static_cast<std::size_t>(i)];
    const ContactSurface& sj = energy.surfaces()[static_cast<std::size_t>(j)];
    const auto rest = [](const ContactSurface& s, const std::array<std::int32_t, 2>& e) {
      return (s.points.map.rest_position(static_cast<std::size_t>(e[1])) -
              s.points.map.rest_position(static_cast<std::size_t>(e[0])))
          .squaredNorm();
    };
    const auto now = [&](int body, const std::array<std::int32_t, 2>& e) {
      const auto& y = x[static_cast<std::size_t>(body)];
      return Eigen::Vector3d(y[static_cast<std::size_t>(e[1])] - y[static_cast<std::size_t>(e[0])]);
    };
    const double c = now(i, a).cross(now(j, b)).squaredNorm();
    const double epsilon = 1e-3 * rest(si, a) * rest(sj, b);
    const double m = c < epsilon ? (2.0 - c / epsilon) * c / epsilon : 1.0;
    const double w =
        0.25 * (si.points.areas[static_cast<std::size_t>(a[0])] + si.points.areas[static_cast<std::size_t>(a[1])] +
                sj.points.areas[static_cast<std::size_t>(b[0])] + sj.points.areas[static_cast<std::size_t>(b[1])]);
    sum += w * m * barrier(d, dhat);
  });
  return energy.parameters().stiffness * sum;
}

TEST(BodyContactEnergy, GradientAndExactHessianMatchFiniteDifferences) {
  const std::uint32_t seed = 20261219;
  SCOPED_TRACE(seed);
  const BodyContactEnergy energy = two_plates();
  const Eigen::VectorXd q = perturbed(rest_q(energy), 2e-3, seed);
  ASSERT_GT(energy.min_distance(q), 0.0);
  // Active pairs of all three kinds, in both directions.
  int kinds[3] = {0, 0, 0}; // face, edge, vertex
  bool directions[2] = {false, false};
  std::int64_t active = 0;
  const Positions x = positions(energy, q);
  for_all_pairs(energy, x, [&](int a, std::size_t p, int b, std::size_t t, double d) {
    if (d >= DHAT)
      return;
    ++active;
    directions[a] = true;
    const auto& tri = energy.surfaces()[static_cast<std::size_t>(b)].triangles[t];
    const auto& xb = x[static_cast<std::size_t>(b)];
    const PointTriangleRegion region =
        point_triangle_distance(x[static_cast<std::size_t>(a)][p], xb[static_cast<std::size_t>(tri[0])],
                                xb[static_cast<std::size_t>(tri[1])], xb[static_cast<std::size_t>(tri[2])], false)
            .region;
    ++kinds[region == PointTriangleRegion::FACE ? 0 : region <= PointTriangleRegion::EDGE_CA ? 1 : 2];
  });
  EXPECT_GT(kinds[0], 0);
  EXPECT_GT(kinds[1], 0);
  EXPECT_GT(kinds[2], 0);
  EXPECT_TRUE(directions[0] && directions[1]);
  EXPECT_EQ(energy.forces(q).active, active);
  EXPECT_GT(energy.forces(q).active_edges, 0); // crossing edges (parallel ones are mollified away)
  // Without the edge term (the default) the same plates have point–triangle pairs only.
  const BodyContactEnergy points_only({plate({0, 0, 0}, true, 0), plate({0.04, 0.06, 0.05}, false, BODY_DOFS)},
                                      2 * BODY_DOFS, {{0, 1}}, parameters());
  EXPECT_FALSE(points_only.edge_edge());
  EXPECT_EQ(points_only.forces(q).active_edges, 0);
  EXPECT_EQ(points_only.forces(q).active, active);
  EXPECT_LT(points_only.value(q), energy.value(q));
  EXPECT_NEAR(energy.value(q), brute_force_value(energy, q), 1e-12 * energy.value(q));
  // h = 1e-7 on energies of order 0.1 J, DOFs of order 1 and distances >= 0.04: truncation ~(h/d)² ~1e-11,
  // round-off ~1e-16/1e-7 = 1e-9 relative.
  const auto value = [&](const Eigen::VectorXd& y) { return energy.value(y); };
  const auto gradient = [&](const Eigen::VectorXd& y) { return energy.gradient(y); };
  EXPECT_LT(testing::relative_error(energy.gradient(q), testing::finite_difference_gradient(value, q, 1e-7)), 1e-6);
  const Eigen::MatrixXd H = Eigen::MatrixXd(energy.unprojected_hessian(q));
  EXPECT_LT(testing::relative_error(H, testing::finite_difference_jacobian(gradient, q, 1e-7)), 1e-5);
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
}

TEST(BodyContactEnergy, ProjectedHessianIsPsdSymmetricAndOnTheFixedPattern) {
  const BodyContactEnergy energy = two_plates();
  const Eigen::VectorXd q = perturbed(rest_q(energy), 2e-3, 11);
  const Eigen::SparseMatrix<double> Hs = energy.hessian(q);
  const Eigen::MatrixXd H = Eigen::MatrixXd(Hs);
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(H);
  EXPECT_GE(eigen.eigenvalues().minCoeff(), -1e-9 * eigen.eigenvalues().cwiseAbs().maxCoeff());
  // The exact Hessian is indefinite here (b' < 0 times the distance's curvature): the projection did something.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> exact(Eigen::MatrixXd(energy.unprojected_hessian(q)));
  EXPECT_LT(exact.eigenvalues().minCoeff(), -1e-6 * exact.eigenvalues().cwiseAbs().maxCoeff());
  // Clamping each pair's negative eigenvalues only adds PSD terms: projected ⪰ exact.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> added(H - Eigen::MatrixXd(energy.unprojected_hessian(q)));
  EXPECT_GE(added.eigenvalues().minCoeff(), -1e-9 * eigen.eigenvalues().cwiseAbs().maxCoeff());

  // Same structure as hessian_pattern() at any state (two frames per body: all 4 frames couple, 48×48 dense).
  Eigen::SparseMatrix<double> pattern = energy.hessian_pattern();
  EXPECT_EQ(pattern.nonZeros(), Hs.nonZeros());
  EXPECT_EQ(pattern.nonZeros(), 48 * 48);
  Eigen::VectorXd apart = rest_q(energy);
  apart[BODY_DOFS + 2] += 10.0; // no pair active
  apart[BODY_DOFS + 14] += 10.0;
  EXPECT_EQ(energy.hessian(apart).nonZeros(), pattern.nonZeros());
  EXPECT_EQ(energy.hessian(apart).norm(), 0.0);

  // add_hessian_values() writes the same values through slots, scaled.
  std::vector<std::int32_t> slots(static_cast<std::size_t>(pattern.nonZeros()));
  for (std::size_t i = 0; i < slots.size(); ++i)
    slots[i] = static_cast<std::int32_t>(i);
  std::vector<double> values(slots.size(), 0.0);
  energy.add_hessian_values(q, solve::Tangent::CONFIGURED, 2.0, slots, values);
  std::copy(values.begin(), values.end(), pattern.valuePtr());
  EXPECT_LT((Eigen::MatrixXd(pattern) - 2.0 * H).norm(), 1e-12 * H.norm());
}

TEST(BodyContactEnergy, PatternCouplesOnlyFramesThatShareAPointTriangleOrPair) {
  // Three bodies, pairs (0, 1) only: body 2 is not coupled to anything (only its diagonal blocks).
  const BodyContactEnergy energy(
      {plate({0, 0, 0}, true, 0), plate({0.04, 0.06, 0.05}, false, BODY_DOFS), plate({5, 5, 5}, true, 2 * BODY_DOFS)},
      3 * BODY_DOFS, {{1, 0}, {0, 1}}, parameters(), true);
  EXPECT_EQ(energy.pairs().size(), 1u);
  const Eigen::SparseMatrix<double> pattern = energy.hessian_pattern();
  EXPECT_EQ(pattern.nonZeros(), 48 * 48 + 2 * 12 * 12);
}

TEST(BodyContactEnergy, APointAboveAFaceHasTheExactHessianAndAStiffNormal) {
  // One point of body 1 straight above the middle of the one triangle of body 0: the only active pair is
  // point–plane.
  const BodyContactEnergy energy(
      {make_surface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}, 0),
       make_surface({{0.25, 0.25, 0.04}, {0.25, 3.0, 0.5}, {3.0, 0.25, 0.5}}, {}, BODY_DOFS)},
      2 * BODY_DOFS, {{0, 1}}, parameters(), true);
  const Eigen::VectorXd q = rest_q(energy);
  ASSERT_EQ(energy.forces(q).active, 1);
  const auto gradient = [&](const Eigen::VectorXd& y) { return energy.gradient(y); };
  const Eigen::MatrixXd fd = testing::finite_difference_jacobian(gradient, q, 1e-7);
  EXPECT_LT(testing::relative_error(Eigen::MatrixXd(energy.unprojected_hessian(q)), fd), 1e-5);
  // Even this pair's 12×12 is indefinite (the plane's normal turns with its vertices, and b' < 0), so the projected
  // Hessian is not the exact one. Lifting body 1 alone moves only the point, along the normal, where ∇²d vanishes:
  // there the exact curvature is κ a b'' > 0 and the projection (which only adds PSD terms) barely changes it.
  Eigen::VectorXd lift = Eigen::VectorXd::Zero(q.size());
  lift[BODY_DOFS + 2] = lift[BODY_DOFS + 12 + 2] = 1.0;
  const double exact = lift.dot(fd * lift);
  const double projected = lift.dot(Eigen::MatrixXd(energy.hessian(q)) * lift);
  const double normal_stiffness = 1e3 * 0.01 * barrier_second_derivative(0.04, DHAT); // κ a_0 b''(d)
  EXPECT_NEAR(exact, normal_stiffness, 1e-6 * normal_stiffness);
  EXPECT_GE(projected, exact * (1 - 1e-6));
  EXPECT_NEAR(projected, exact, 1e-2 * exact); // 4e-4 relative at d = 0.4 d̂
}

TEST(BodyContactEnergy, ForcesBalanceAndAreMinusTheGradient) {
  const BodyContactEnergy energy = two_plates();
  const Eigen::VectorXd q = perturbed(rest_q(energy), 2e-3, 5);
  const BodyContactEnergy::Forces f = energy.forces(q);
  ASSERT_EQ(f.totals.size(), 2u);
  EXPECT_GT(f.totals[1].z(), 0.0); // the upper plate is pushed up
  EXPECT_LT((f.totals[0] + f.totals[1]).norm(), 1e-12 * f.totals[1].norm());
  Eigen::VectorXd generalised(energy.dof_count());
  for (std::size_t i = 0; i < 2; ++i) {
    const ContactSurface& s = energy.surfaces()[i];
    generalised.segment(s.dof_offset, BODY_DOFS) = s.points.map.points_transpose_times(f.on_points[i]);
  }
  EXPECT_LT((generalised + energy.gradient(q)).norm(), 1e-12 * energy.gradient(q).norm());
}

/// Every pair keeps d >= CCD_SEPARATION · d₀ at sampled steps α' <= α, or stays beyond d̂ (pairs whose swept
/// boxes never come within d̂ are not limited); returns the smallest d(α)/d₀ over pairs that started within d̂.
double check_step(const BodyContactEnergy& energy, const Eigen::VectorXd& q, const Eigen::VectorXd& dq, double alpha) {
  std::vector<double> d0;
  for_all_pairs(energy, positions(energy, q), [&](int, std::size_t, int, std::size_t, double d) { d0.push_back(d); });
  double closest = std::numeric_limits<double>::infinity();
  const double dhat = energy.parameters().dhat;
  for (int k = 1; k <= 20; ++k) {
    const double a = alpha * k / 20.0;
    std::size_t i = 0;
    for_all_pairs(energy, positions(energy, Eigen::VectorXd(q + a * dq)),
                  [&](int pb, std::size_t p, int tb, std::size_t t, double d) {
                    const double start = d0[i++];
                    EXPECT_GE(d, std::min(CCD_SEPARATION * start, dhat) * (1 - 1e-9))
                        << "pair " << pb << ":" << p << " – " << tb << ":" << t << " at α " << a;
                    if (k == 20 && start < dhat)
                      closest = std::min(closest, d / start);
                  });
  }
  return closest;
}

TEST(BodyContactEnergy, TheStepBoundStopsPointsBeforeTheOtherBodysTriangles) {
  const BodyContactEnergy energy = two_plates();
  const Eigen::VectorXd q = rest_q(energy);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(q.size());
  dq[BODY_DOFS + 2] = -1.0; // the upper plate down by 1 m (0.8 m at its far end): through the lower one
  dq[BODY_DOFS + 12 + 2] = -0.8;
  const double alpha = energy.max_step(q, dq);
  ASSERT_GT(alpha, 0.0);
  ASSERT_LT(alpha, 0.1);
  // ... and the bound is tight: some pair reaches the separation floor (within the advancement's tolerance).
  EXPECT_LT(check_step(energy, q, dq, alpha), CCD_SEPARATION * 1.01);
  EXPECT_TRUE(std::isfinite(energy.value(q + alpha * dq)));
  EXPECT_EQ(energy.max_step(q, -dq), 1.0); // lifting is never limited
  EXPECT_EQ(energy.max_step(q, Eigen::VectorXd::Zero(q.size())), 1.0);
}

TEST(BodyContactEnergy, ThinTrianglesAreNotTunnelled) {
  // A 1 mm triangle in the plane x = 0.5 and a point 5 cm in front of it that one step would carry 1 m through
  // it. With d̂ = 1 mm < CCD_SEPARATION · 5 cm the point may come as close as d̂; the sweep is 300 triangle boxes
  // long, so the step is broad-phased in 16 sub-steps.
  const BodyContactEnergy energy({make_surface({{0.5, 0, 0}, {0.5, 1e-3, 0}, {0.5, 0, 1e-3}}, {{0, 1, 2}}, 0),
                                  make_surface({{0.45, 2e-4, 2e-4}}, {}, BODY_DOFS)},
                                 2 * BODY_DOFS, {{0, 1}}, parameters(1e-3), true);
  const Eigen::VectorXd q = rest_q(energy);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(q.size());
  dq[BODY_DOFS] = dq[BODY_DOFS + 12] = 1.0; // body 1 along +x by 1 m
  const double alpha = energy.max_step(q, dq);
  const std::vector<Eigen::Vector3d> y =
      energy.surfaces()[1].points.map.points(Eigen::VectorXd((q + alpha * dq).segment(BODY_DOFS, BODY_DOFS)));
  // Stopped at d̂ in front of the triangle, within the advancement's tolerance (1e-3 of 10 d̂ − d̂).
  EXPECT_LE(y[0].x(), 0.5 - 1e-3 * (1 - 1e-9)) << alpha;
  EXPECT_GT(y[0].x(), 0.5 - 1e-3 - 1e-5) << alpha;
  check_step(energy, q, dq, alpha);
  // Moving the triangle instead (the point still): the same bound.
  Eigen::VectorXd dq_triangle = Eigen::VectorXd::Zero(q.size());
  dq_triangle[0] = dq_triangle[12] = -1.0;
  EXPECT_NEAR(energy.max_step(q, dq_triangle), alpha, 1e-12);
}

TEST(BodyContactEnergy, APointOnATriangleHasInfiniteEnergy) {
  const BodyContactEnergy energy(
      {plate({0, 0, 0}, true, 0), make_surface({{0.3, 0.2, 0}, {0.3, 0.2, 0.5}}, {}, BODY_DOFS)}, 2 * BODY_DOFS,
      {{0, 1}}, parameters(), true);
  const Eigen::VectorXd q = rest_q(energy);
  EXPECT_EQ(energy.value(q), std::numeric_limits<double>::infinity());
  EXPECT_EQ(energy.min_distance(q), 0.0);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(q.size());
  dq[BODY_DOFS + 2] = dq[BODY_DOFS + 14] = 1.0;
  EXPECT_EQ(energy.max_step(q, dq), 0.0);
  EXPECT_TRUE(energy.gradient(q).allFinite());
}

TEST(BodyContactEnergy, NonFiniteStatesGiveNanNotSilentNumbers) {
  const BodyContactEnergy energy = two_plates();
  Eigen::VectorXd q = rest_q(energy);
  const Eigen::VectorXd dq = Eigen::VectorXd::Ones(q.size());
  q[BODY_DOFS + 3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(energy.value(q)));
  EXPECT_TRUE(energy.gradient(q).array().isNaN().all());
  EXPECT_TRUE(Eigen::MatrixXd(energy.hessian(q)).array().isNaN().all());
  EXPECT_EQ(energy.max_step(q, dq), 0.0);
  EXPECT_EQ(
      energy.max_step(rest_q(energy), Eigen::VectorXd::Constant(q.size(), std::numeric_limits<double>::infinity())),
      0.0);
  EXPECT_THROW(static_cast<void>(energy.forces(q)), InternalError);
}

TEST(BodyContactEnergy, BroadPhaseAgreesWithBruteForceOnARandomCloud) {
  const std::uint32_t seed = 4242;
  SCOPED_TRACE(seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Two bodies of 100 random points each, overlapping over three quarters of their extent; 50 triangles per body, each
  // a random point and its two nearest neighbours (small triangles, as on a surface).
  const auto cloud = [&](const Eigen::Vector3d& origin, Eigen::Index offset) {
    std::vector<Eigen::Vector3d> rest(100);
    for (Eigen::Vector3d& p : rest)
      p = origin + Eigen::Vector3d(u(rng), u(rng), u(rng));
    std::vector<std::array<std::int32_t, 3>> triangles;
    for (int t = 0; t < 50; ++t) {
      const auto i = static_cast<std::int32_t>(rng() % rest.size());
      std::vector<std::int32_t> order(rest.size());
      for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = static_cast<std::int32_t>(k);
      std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
        return (rest[static_cast<std::size_t>(a)] - rest[static_cast<std::size_t>(i)]).squaredNorm() <
               (rest[static_cast<std::size_t>(b)] - rest[static_cast<std::size_t>(i)]).squaredNorm();
      });
      triangles.push_back({i, order[1], order[2]});
    }
    return make_surface(rest, triangles, offset);
  };
  const BodyContactEnergy energy({cloud({0, 0, 0}, 0), cloud({0.25, 0, 0}, BODY_DOFS)}, 2 * BODY_DOFS, {{0, 1}},
                                 parameters(), true);
  const Eigen::VectorXd q = perturbed(rest_q(energy), 1e-3, seed);
  const Positions x = positions(energy, q);
  double closest = std::numeric_limits<double>::infinity();
  double closest_within = std::numeric_limits<double>::infinity();
  std::int64_t active = 0;
  for_all_pairs(energy, x, [&](int, std::size_t, int, std::size_t, double d) {
    closest = std::min(closest, d);
    if (d < DHAT) {
      closest_within = std::min(closest_within, d);
      ++active;
    }
  });
  std::int64_t active_edges = 0;
  for_all_edge_pairs(energy, x, [&](int, const auto&, int, const auto&, double d) {
    closest = std::min(closest, d);
    if (d < DHAT) {
      closest_within = std::min(closest_within, d);
      ++active_edges;
    }
  });
  EXPECT_EQ(energy.forces(q).active_edges, active_edges);
  ASSERT_GT(active, 50);
  ASSERT_GT(closest, 0.0);
  EXPECT_EQ(energy.forces(q).active, active);
  EXPECT_NEAR(energy.value(q), brute_force_value(energy, q), 1e-12 * energy.value(q));
  EXPECT_EQ(energy.min_distance(q), closest_within);
  EXPECT_EQ(energy.min_distance(q, std::numeric_limits<double>::infinity()), closest);
  EXPECT_EQ(energy.min_distance(q, 10.0), closest);
  // A random step: the swept-box candidates keep every pair above its floor.
  const Eigen::VectorXd dq = perturbed(Eigen::VectorXd::Zero(q.size()), 0.3, seed + 1);
  const double alpha = energy.max_step(q, dq);
  EXPECT_GT(alpha, 0.0);
  check_step(energy, q, dq, alpha);
}

TEST(BodyContactEnergy, PairsSharingAVertexOrEdgeCountEachAndMatchFiniteDifferences) {
  // The upper plate's points right above the lower plate's vertices (and the lower's below the upper's): every
  // active pair has its closest point on a vertex shared by up to six triangles, evaluated once and weighted by
  // its multiplicity. The energy still counts every pair.
  const BodyContactEnergy energy({plate({0, 0, 0}, true, 0), plate({0, 0, 0.05}, false, BODY_DOFS)}, 2 * BODY_DOFS,
                                 {{0, 1}}, parameters(), true);
  const Eigen::VectorXd q = rest_q(energy);
  std::int64_t active = 0;
  int shared = 0;
  const Positions x = positions(energy, q);
  std::map<std::tuple<int, std::size_t>, int> per_point;
  for_all_pairs(energy, x, [&](int a, std::size_t p, int, std::size_t, double d) {
    if (d < DHAT) {
      ++active;
      shared = std::max(shared, ++per_point[{a, p}]);
    }
  });
  ASSERT_GE(shared, 6); // the centre point sees six triangles meeting under it
  EXPECT_EQ(energy.forces(q).active, active);
  EXPECT_EQ(static_cast<std::int64_t>(energy.active_pairs(q).size()), active);
  EXPECT_NEAR(energy.value(q), brute_force_value(energy, q), 1e-12 * energy.value(q));
  const auto value = [&](const Eigen::VectorXd& y) { return energy.value(y); };
  EXPECT_LT(testing::relative_error(energy.gradient(q), testing::finite_difference_gradient(value, q, 1e-7)), 1e-6);
  // Shifted off the lattice by (1, 2) mm: each point's projection falls inside one face, the neighbours across its
  // edges see those edges and the rest of the triangles round the vertex still share it (away from every region
  // boundary, where the Hessian jumps).
  Eigen::VectorXd shifted = q;
  shifted[BODY_DOFS] += 1e-3;
  shifted[BODY_DOFS + 1] += 2e-3;
  int merged_vertex = 0;
  const Positions xs = positions(energy, shifted);
  std::map<std::tuple<int, std::size_t, std::int32_t>, int> per_vertex;
  for_all_pairs(energy, xs, [&](int a, std::size_t p, int b, std::size_t t, double d) {
    if (d >= DHAT)
      return;
    const auto& tri = energy.surfaces()[static_cast<std::size_t>(b)].triangles[t];
    const auto& xb = xs[static_cast<std::size_t>(b)];
    const PointTriangleRegion region =
        point_triangle_distance(xs[static_cast<std::size_t>(a)][p], xb[static_cast<std::size_t>(tri[0])],
                                xb[static_cast<std::size_t>(tri[1])], xb[static_cast<std::size_t>(tri[2])], false)
            .region;
    if (region >= PointTriangleRegion::VERTEX_A)
      merged_vertex =
          std::max(merged_vertex, ++per_vertex[{a, p, tri[static_cast<std::size_t>(static_cast<int>(region) - 4)]}]);
  });
  ASSERT_GE(merged_vertex, 2); // some vertex is the closest feature of several triangles
  EXPECT_NEAR(energy.value(shifted), brute_force_value(energy, shifted), 1e-12 * energy.value(shifted));
  EXPECT_LT(
      testing::relative_error(energy.gradient(shifted), testing::finite_difference_gradient(value, shifted, 1e-7)),
      1e-6);
  // (The unprojected Hessian's finite-difference check is the first test's: here it is off by 1–8% with and
  // without the merging alike, so it is a property of this lattice-aligned configuration, not of the merge.)
}

TEST(BodyContactEnergy, TheVerletListGivesTheFreshBroadPhasesAnswers) {
  // One term evaluated along a path (its candidate list reused within the margin and rebuilt beyond it) against
  // a fresh term at every state.
  const BodyContactEnergy reused = two_plates();
  const Eigen::VectorXd q0 = perturbed(rest_q(reused), 2e-3, 5);
  Eigen::VectorXd down = Eigen::VectorXd::Zero(q0.size());
  down[BODY_DOFS + 2] = down[BODY_DOFS + 12 + 2] = -1.0;
  const std::vector<Eigen::VectorXd> path{q0, q0 + 0.01 * down, q0 + 0.02 * down, perturbed(q0, 0.3, 6),
                                          q0, q0 - 0.2 * down};
  for (std::size_t k = 0; k < path.size(); ++k) {
    SCOPED_TRACE(k);
    const BodyContactEnergy fresh = two_plates();
    const Eigen::VectorXd& q = path[k];
    EXPECT_EQ(reused.value(q), fresh.value(q));
    EXPECT_EQ(reused.forces(q).active, fresh.forces(q).active);
    EXPECT_LE((reused.gradient(q) - fresh.gradient(q)).norm(), 1e-14 * (1.0 + fresh.gradient(q).norm()));
    EXPECT_EQ(reused.min_distance(q), fresh.min_distance(q));
  }
}

TEST(BodyContactEnergy, TheStepBoundWithinTheVerletMarginKeepsTheFloor) {
  // The upper plate 5 cm above the lower, d̂ = 0.1: a 6 cm step down (within the list's margin of d̂) would cross
  // it. The bound from the reused candidate list keeps every pair above its floor, as the fresh broad phase does.
  const BodyContactEnergy reused({plate({0, 0, 0}, true, 0), plate({0.04, 0.06, 0.05}, false, BODY_DOFS)},
                                 2 * BODY_DOFS, {{0, 1}}, parameters(), true);
  const Eigen::VectorXd q = rest_q(reused);
  (void)reused.value(q); // builds the list at q
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(q.size());
  dq[BODY_DOFS + 2] = dq[BODY_DOFS + 12 + 2] = -0.06;
  const double alpha = reused.max_step(q, dq);
  ASSERT_GT(alpha, 0.0);
  ASSERT_LT(alpha, 1.0);
  EXPECT_LT(check_step(reused, q, dq, alpha), CCD_SEPARATION * 1.01); // tight: some pair reaches its floor
  const BodyContactEnergy fresh({plate({0, 0, 0}, true, 0), plate({0.04, 0.06, 0.05}, false, BODY_DOFS)}, 2 * BODY_DOFS,
                                {{0, 1}}, parameters(), true);
  EXPECT_NEAR(alpha, fresh.max_step(q, dq), 1e-3 * alpha);
}

/// Two blades that only their edges can bring together: body 0 a triangle in the plane y = 0 with its top edge along
/// x at z = 0, body 1 a triangle in the plane x = 0 with its bottom edge along y at height `gap`. Every point is at
/// least 0.5 m from the other's triangle.
BodyContactEnergy crossing_blades(double gap, double dhat) {
  return BodyContactEnergy({make_surface({{-1, 0, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, 1, 2}}, 0),
                            make_surface({{0, -1, gap}, {0, 1, gap}, {0, 0.2, 1 + gap}}, {{0, 1, 2}}, BODY_DOFS)},
                           2 * BODY_DOFS, {{0, 1}}, parameters(dhat), true);
}

/// The distance between the two blades' crossing edges at q.
double blade_edge_distance(const BodyContactEnergy& energy, const Eigen::VectorXd& q) {
  const Positions x = positions(energy, q);
  return edge_edge_distance_value(x[0][0], x[0][1], x[1][0], x[1][1]);
}

TEST(BodyContactEnergy, EdgesCannotCrossEachOther) {
  constexpr double dhat = 1e-2;
  Eigen::VectorXd down = Eigen::VectorXd::Zero(2 * BODY_DOFS);
  down[BODY_DOFS + 2] = down[BODY_DOFS + 12 + 2] = -1.0; // body 1 down, both frames
  {
    // A long step through (fresh broad phase over swept edge boxes): stopped at the floor, 10% of 5 cm.
    const BodyContactEnergy energy = crossing_blades(0.05, dhat);
    const Eigen::VectorXd q = rest_q(energy);
    EXPECT_EQ(energy.forces(q).active, 0);
    EXPECT_EQ(energy.forces(q).active_edges, 0);
    const double alpha = energy.max_step(q, 0.5 * down);
    ASSERT_LT(alpha, 0.1);
    const double d = blade_edge_distance(energy, q + alpha * 0.5 * down);
    EXPECT_GE(d, CCD_SEPARATION * 0.05 * (1 - 1e-9));
    EXPECT_LT(d, CCD_SEPARATION * 0.05 * 1.01);
  }
  {
    // Within d̂ (8 mm apart): the edge pair is active and pushes the blades apart, action = reaction; a 9.9 mm step
    // through, within the Verlet list's margin, stops at 10% of the gap.
    const BodyContactEnergy energy = crossing_blades(0.008, dhat);
    const Eigen::VectorXd q = rest_q(energy);
    const BodyContactEnergy::Forces f = energy.forces(q);
    EXPECT_EQ(f.active, 0);
    EXPECT_EQ(f.active_edges, 1);
    EXPECT_GT(f.totals[1].z(), 0.0);
    EXPECT_LT((f.totals[0] + f.totals[1]).norm(), 1e-12 * f.totals[1].norm());
    EXPECT_NEAR(energy.value(q), brute_force_value(energy, q), 1e-12 * energy.value(q));
    const double alpha = energy.max_step(q, 0.0099 * down);
    ASSERT_LT(alpha, 1.0);
    const double d = blade_edge_distance(energy, q + alpha * 0.0099 * down);
    EXPECT_GE(d, CCD_SEPARATION * 0.008 * (1 - 1e-9));
    EXPECT_LT(d, CCD_SEPARATION * 0.008 * 1.01);
    // The edges touching: infinite energy.
    EXPECT_EQ(energy.value(q + 0.008 * down), std::numeric_limits<double>::infinity());
    EXPECT_NEAR(energy.min_distance(q), 0.008, 1e-15);
  }
}

TEST(BodyContactEnergy, NearlyParallelEdgesAreMollified) {
  // Body 1's bottom edge 5 mm above body 0's top edge, turned from crossing it towards parallel to it: the energy
  // matches the pair-by-pair sum with the mollifier written out, the gradient matches finite differences inside the
  // mollified range (|e × f|² < ε×) and nothing is infinite or NaN, down to exactly parallel.
  constexpr double dhat = 1e-2;
  for (const double angle : {1.0, 0.1, 0.01, 0.001, 0.0}) {
    SCOPED_TRACE(angle);
    const Eigen::Vector3d e(std::cos(angle), std::sin(angle), 0.0);
    const BodyContactEnergy energy(
        {make_surface({{-1, 0, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, 1, 2}}, 0),
         make_surface({Eigen::Vector3d(0, 0, 0.005) - 0.3 * e, Eigen::Vector3d(0, 0, 0.005) + 0.3 * e, {0, 0.2, 1}},
                      {{0, 1, 2}}, BODY_DOFS)},
        2 * BODY_DOFS, {{0, 1}}, parameters(dhat), true);
    const Eigen::VectorXd q = rest_q(energy);
    const double E = energy.value(q);
    ASSERT_TRUE(std::isfinite(E));
    EXPECT_NEAR(E, brute_force_value(energy, q), 1e-12 * E);
    const Eigen::VectorXd g = energy.gradient(q);
    EXPECT_TRUE(g.allFinite());
    EXPECT_TRUE(Eigen::MatrixXd(energy.hessian(q)).allFinite());
    if (angle > 0.0 && angle <= 0.01) {
      const auto value = [&](const Eigen::VectorXd& y) { return energy.value(y); };
      EXPECT_LT(testing::relative_error(g, testing::finite_difference_gradient(value, q, 1e-8)), 1e-5);
    }
  }
}

TEST(BodyContactEnergy, RejectsBadInput) {
  EXPECT_THROW(BodyContactEnergy({plate({0, 0, 0}, true, 0), plate({0, 0, 1}, true, BODY_DOFS)}, 2 * BODY_DOFS,
                                 {{1, 1}}, parameters()),
               InternalError);
  EXPECT_THROW(
      BodyContactEnergy({plate({0, 0, 0}, true, 0), plate({0, 0, 1}, true, 12)}, 2 * BODY_DOFS, {{0, 1}}, parameters()),
      InternalError); // overlapping DOFs
  EXPECT_THROW(BodyContactEnergy({plate({0, 0, 0}, true, 0)}, BODY_DOFS, {{0, 1}}, parameters()), InternalError);
}

} // namespace
} // namespace framesim::contact

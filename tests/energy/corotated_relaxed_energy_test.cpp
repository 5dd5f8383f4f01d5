// The corotated relaxed stiffness (energy/corotated_parts_energy.hpp, relaxed_parts.cpp, fine_parts.hpp), checked by
// what its definition implies: its parts sum to the linear relaxed stiffness; it is invariant under rigid motions of
// any size and equals the linear relaxed energy to second order at small displacements; its gradient is the
// derivative of its energy (central differences); its Hessian is K_c at rest and turns with a rigid rotation; its
// fine field moves rigidly with the frames; and on a bent cantilever it solves the corotational FEM's problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "framesim/energy/corotated_fine_load.hpp"
#include "framesim/energy/corotated_parts_energy.hpp"
#include "framesim/energy/fine_parts.hpp"
#include "framesim/energy/relaxed_field.hpp"
#include "framesim/energy/relaxed_stiffness.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/model/fem_fine_model.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/validation/model_comparison.hpp"
#include "support/built_scene.hpp"

namespace framesim::energy {
namespace {

using testing::Built;

/// A block of 5 × 3 × 3 voxels (h = 0.1 m) with a stiff insert (E ratio 100), a region frame on the first voxel
/// layer and `frames` automatic frames of `type`.
nlohmann::json small_block(int frames, const std::string& type) {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.1, "bounds": {"min": [0, 0, 0], "max": [0.5, 0.3, 0.3]}},
    "materials": [{"name": "soft", "E": 1e5, "nu": 0.3, "rho": 1000},
                  {"name": "stiff", "E": 1e7, "nu": 0.25, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.5, 0.3, 0.3], "material": "soft"},
               {"type": "box", "min": [0.2, 0.1, 0.1], "max": [0.3, 0.2, 0.2], "material": "stiff"}],
    "elasticity": {"law": "corotational"}
  })");
  doc["frames"] = {{"count", frames},
                   {"user", {{{"name", "root"}, {"region", {{"min", {0, 0, 0}}, {"max", {0.1, 0.3, 0.3}}}}}}}};
  doc["model"] = {{"frame_type", type}};
  return doc;
}

struct Corotated {
  kinematics::FrameType type;
  Eigen::VectorXd rest;
  RelaxedStiffness relaxed;
  std::unique_ptr<CorotatedPartsEnergy> energy;
};

/// The corotated relaxed stiffness of `b` with the "hex8" or "hex20" fine model, parts capped at `max_parts`.
Corotated corotated(const Built& b, kinematics::FrameType type, bool hex20, std::int32_t max_parts = 1000) {
  const auto& frames = b.pre.shape_functions.frame_positions;
  const VoxelParts parts = voxel_parts(b.pre.shape_functions, frames, b.pre.material.inside, max_parts);
  FineModel fine =
      hex20 ? model::fem_fine_model(type, frames, b.pre.material, b.pre.shape_functions, 1, parts.part_of_voxel)
            : voxel_fine_model(type, frames, b.pre.material, b.pre.shape_functions, 1.0, parts.part_of_voxel);
  Corotated c{type, kinematics::rest_dofs(type, frames), relaxed_stiffness(type, frames, std::move(fine)), nullptr};
  c.energy = std::make_unique<CorotatedPartsEnergy>(type, c.rest, c.relaxed.parts);
  return c;
}

/// The frames' DOFs of the frame field moved by x -> Q x + t: every 3-vector turned by Q, translations shifted by t.
Eigen::VectorXd moved(kinematics::FrameType type, const Eigen::VectorXd& q, const Eigen::Matrix3d& Q,
                      const Eigen::Vector3d& t) {
  const int dofs = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  Eigen::VectorXd out = q;
  for (Eigen::Index base = 0; base < q.size(); base += dofs) {
    out.segment<3>(base) = Q * q.segment<3>(base) + t;
    for (int c = 0; c < monomials; ++c) {
      const Eigen::Vector3d column(q(base + 3 + c), q(base + 3 + monomials + c), q(base + 3 + 2 * monomials + c));
      const Eigen::Vector3d turned = Q * column;
      for (int r = 0; r < 3; ++r)
        out(base + 3 + r * monomials + c) = turned(r);
    }
  }
  return out;
}

/// A small random deformation of the rest state (coefficient changes of 1e-3 for the linear parts, the
/// translations and quadratic coefficients scaled alike), the same for every call with one seed.
Eigen::VectorXd deformed(const Eigen::VectorXd& rest, unsigned seed, double size = 1e-3) {
  std::srand(seed);
  return rest + size * Eigen::VectorXd::Random(rest.size());
}

const Eigen::Matrix3d& large_rotation() {
  static const Eigen::Matrix3d Q = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  return Q;
}

/// The term's Hessian for `tangent`, through add_hessian_values.
Eigen::SparseMatrix<double> hessian_of(const EnergyTerm& term, const Eigen::VectorXd& q, solve::Tangent tangent) {
  Eigen::SparseMatrix<double> H = term.hessian_pattern();
  std::vector<std::int32_t> slots(static_cast<std::size_t>(H.nonZeros()));
  for (std::size_t k = 0; k < slots.size(); ++k)
    slots[k] = static_cast<std::int32_t>(k);
  std::fill(H.valuePtr(), H.valuePtr() + H.nonZeros(), 0.0);
  term.add_hessian_values(q, tangent, 1.0, slots,
                          std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())));
  return H;
}

class CorotatedRelaxed : public ::testing::TestWithParam<std::tuple<std::string, bool>> {
protected:
  [[nodiscard]] kinematics::FrameType type() const {
    return kinematics::frame_type_from_name(std::get<0>(GetParam()), "test");
  }
  [[nodiscard]] bool hex20() const { return std::get<1>(GetParam()); }
};

TEST_P(CorotatedRelaxed, PartsSumToTheLinearRelaxedStiffness) {
  const auto b = testing::build(small_block(3, std::get<0>(GetParam())), "corotated.json");
  const Corotated c = corotated(*b, type(), hex20());
  const Eigen::MatrixXd K(c.relaxed.matrix);
  // 4 frame cells (the region frame's voxels that are not all held count as its cell), the region frame's rigid
  // elements, the remainder.
  ASSERT_GE(c.relaxed.parts.size(), 3u);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(K.rows(), K.cols());
  for (std::size_t p = 0; p + 1 < c.relaxed.parts.size(); ++p) {
    const RelaxedPart& part = c.relaxed.parts[p];
    if (part.dofs.empty()) {
      sum += part.K;
      continue;
    }
    for (std::size_t i = 0; i < part.dofs.size(); ++i)
      for (std::size_t j = 0; j < part.dofs.size(); ++j)
        sum(part.dofs[i], part.dofs[j]) += part.K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  }
  // The remainder is only round-off here (the frames' basis is independent on the nodes).
  EXPECT_LT((sum - K).norm(), 1e-9 * K.norm());
  EXPECT_LT(c.relaxed.parts.back().K.norm(), 1e-9 * K.norm());
  // At rest the Gauss–Newton Hessian is exactly K_c, and the gradient zero.
  EXPECT_LT((Eigen::MatrixXd(c.energy->hessian(c.rest)) - K).norm(), 1e-12 * K.norm());
  EXPECT_LT(c.energy->gradient(c.rest).norm(), 1e-12 * K.norm());
  // Each part's mean gradient is that of the frames' field: an affine field x = A p + t gives F_p = A.
  const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() + 1e-2 * Eigen::Matrix3d::Random();
  const Eigen::VectorXd affine = moved(c.type, c.rest, A, Eigen::Vector3d(0.1, -0.2, 0.3));
  for (const RelaxedPart& part : c.relaxed.parts) {
    if (part.volume == 0.0)
      continue;
    Eigen::VectorXd dq = affine - c.rest;
    if (!part.dofs.empty()) {
      Eigen::VectorXd own(static_cast<Eigen::Index>(part.dofs.size()));
      for (std::size_t i = 0; i < part.dofs.size(); ++i)
        own(static_cast<Eigen::Index>(i)) = dq(part.dofs[i]);
      dq = own;
    }
    const Eigen::Matrix<double, 9, 1> F = part.gradient * dq;
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col)
        EXPECT_NEAR(F(3 * r + col), A(r, col) - (r == col ? 1.0 : 0.0), 1e-12);
  }
}

TEST_P(CorotatedRelaxed, IsInvariantUnderRigidMotionsAndLinearAtSmallDisplacements) {
  const auto b = testing::build(small_block(3, std::get<0>(GetParam())), "corotated.json");
  const Corotated c = corotated(*b, type(), hex20());
  const Eigen::Vector3d t(0.3, -0.1, 0.7);
  const Eigen::VectorXd q = deformed(c.rest, 5);
  const double E = c.energy->value(q);
  ASSERT_GT(E, 0.0);
  // A rigid motion costs nothing, to round-off: 1e-12 of what the linear relaxed energy charges for it.
  const Eigen::VectorXd rigid = moved(c.type, c.rest, large_rotation(), t) - c.rest;
  const double charged = 0.5 * rigid.dot(Eigen::MatrixXd(c.relaxed.matrix) * rigid);
  EXPECT_LT(std::abs(c.energy->value(c.rest + rigid)), 1e-12 * charged);
  EXPECT_NEAR(c.energy->value(moved(c.type, q, large_rotation(), t)), E, 1e-9 * E);
  // The gradient turns with the motion (the forces of a rotated state are the rotated forces) and the Hessian
  // with it on both sides.
  const Eigen::VectorXd g = c.energy->gradient(q);
  const Eigen::VectorXd g_moved = c.energy->gradient(moved(c.type, q, large_rotation(), t));
  EXPECT_LT((g_moved - moved(c.type, g, large_rotation(), Eigen::Vector3d::Zero())).norm(), 1e-8 * g.norm());
  // Small displacements: the linear relaxed energy ½ Δqᵀ K_c Δq, to relative order |Δq|.
  const Eigen::MatrixXd K(c.relaxed.matrix);
  for (const double size : {1e-4, 1e-6}) {
    const Eigen::VectorXd dq = deformed(c.rest, 7, size) - c.rest;
    const double linear = 0.5 * dq.dot(K * dq);
    EXPECT_NEAR(c.energy->value(c.rest + dq), linear, 30.0 * size * linear) << size;
  }
}

TEST_P(CorotatedRelaxed, RigidMotionsCostNothingWhenThePartsHoldThemOnlyApproximately) {
  // Parts whose K_p charges the infinitesimal rotations a little (as fine solves do to round-off, here 1e-6 of
  // |K_p|): projected off, a rigid motion still costs nothing; kept, it costs energy and forces.
  const auto b = testing::build(small_block(3, std::get<0>(GetParam())), "corotated.json");
  const Corotated c = corotated(*b, type(), hex20());
  std::vector<StiffnessPart> parts = c.relaxed.parts;
  for (StiffnessPart& part : parts) {
    if (!part.dofs.empty())
      continue; // the rigid regions' own parts
    for (int k = 0; k < 3; ++k) {
      const double delta = 1e-7;
      const Eigen::Matrix3d turn = Eigen::AngleAxisd(delta, Eigen::Vector3d::Unit(k)).toRotationMatrix();
      const Eigen::VectorXd mode = (moved(c.type, c.rest, turn, Eigen::Vector3d::Zero()) - c.rest) / delta;
      part.K += (1e-6 * part.K.norm() / mode.squaredNorm()) * (mode * mode.transpose());
    }
  }
  const CorotatedPartsEnergy projected(c.type, c.rest, parts);
  const CorotatedPartsEnergy kept(c.type, c.rest, parts, false);
  const Eigen::VectorXd rigid = moved(c.type, c.rest, large_rotation(), Eigen::Vector3d(0.3, -0.1, 0.7));
  const Eigen::VectorXd dq = rigid - c.rest;
  const double charged = 0.5 * dq.dot(Eigen::MatrixXd(c.relaxed.matrix) * dq);
  const double scale = c.energy->gradient(deformed(c.rest, 5)).norm(); // forces of a 1e-3 deformation
  EXPECT_LT(std::abs(projected.value(rigid)), 1e-12 * charged);
  EXPECT_LT(projected.gradient(rigid).norm(), 1e-8 * scale);
  EXPECT_GT(kept.value(rigid), 1e-9 * charged);
  EXPECT_GT(kept.gradient(rigid).norm(), 1e-3 * scale);
}

TEST_P(CorotatedRelaxed, GradientIsTheEnergysDerivative) {
  const auto b = testing::build(small_block(3, std::get<0>(GetParam())), "corotated.json");
  const Corotated c = corotated(*b, type(), hex20());
  // A strained state, turned far from the rest rotation, with each DOF perturbed by central differences.
  const Eigen::VectorXd q = moved(c.type, deformed(c.rest, 11, 2e-2), large_rotation(), Eigen::Vector3d(0.1, 0, 0));
  const Eigen::VectorXd g = c.energy->gradient(q);
  const double h = 1e-6;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    Eigen::VectorXd plus = q;
    Eigen::VectorXd minus = q;
    plus(k) += h;
    minus(k) -= h;
    const double fd = (c.energy->value(plus) - c.energy->value(minus)) / (2 * h);
    worst = std::max(worst, std::abs(fd - g(k)));
  }
  EXPECT_LT(worst, 1e-6 * g.cwiseAbs().maxCoeff());
  // The Hessian against central differences of the gradient, and the Gauss–Newton part alone (the projected
  // tangent, symmetric PSD), which leaves out the terms of the force times the rotation's derivatives.
  const Eigen::Index n = q.size();
  Eigen::MatrixXd fd(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::VectorXd plus = q;
    Eigen::VectorXd minus = q;
    plus(k) += h;
    minus(k) -= h;
    fd.col(k) = (c.energy->gradient(plus) - c.energy->gradient(minus)) / (2 * h);
  }
  const Eigen::MatrixXd H(c.energy->hessian(q));
  const Eigen::MatrixXd GN = Eigen::MatrixXd(hessian_of(*c.energy, q, solve::Tangent::PROJECTED));
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
  EXPECT_LT((H - fd).norm(), 1e-6 * fd.norm());
  EXPECT_GT((GN - fd).norm(), 1e-3 * fd.norm()); // what the stress terms are worth at this strain
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(GN);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), -1e-9 * eigen.eigenvalues().maxCoeff());
}

TEST_P(CorotatedRelaxed, HessianProductsEqualTheAssembledHessianTimesAVector) {
  const auto b = testing::build(small_block(3, std::get<0>(GetParam())), "corotated.json");
  const Corotated c = corotated(*b, type(), hex20());
  ASSERT_TRUE(c.energy->hessian_products());
  const Eigen::VectorXd q = moved(c.type, deformed(c.rest, 11, 2e-2), large_rotation(), Eigen::Vector3d(0.1, 0, 0));
  for (const solve::Tangent tangent : {solve::Tangent::CONFIGURED, solve::Tangent::PROJECTED}) {
    const Eigen::MatrixXd H(hessian_of(*c.energy, q, tangent));
    for (unsigned seed = 0; seed < 3; ++seed) {
      std::srand(100 + seed);
      const Eigen::VectorXd v = Eigen::VectorXd::Random(q.size());
      Eigen::VectorXd out = Eigen::VectorXd::Ones(q.size()); // it adds
      c.energy->add_hessian_times(q, tangent, -0.5, v, out);
      EXPECT_LT(((out.array() - 1.0).matrix() + 0.5 * H * v).norm(), 1e-11 * (H * v).norm()) << "seed " << seed;
    }
  }
  // Another q: the rotation terms are formed again.
  const Eigen::VectorXd q2 = deformed(c.rest, 12, 2e-2);
  const Eigen::VectorXd v = Eigen::VectorXd::Ones(q.size());
  Eigen::VectorXd out = Eigen::VectorXd::Zero(q.size());
  c.energy->add_hessian_times(q2, solve::Tangent::CONFIGURED, 1.0, v, out);
  const Eigen::VectorXd at_q2 = c.energy->hessian(q2) * v;
  EXPECT_LT((out - at_q2).norm(), 1e-11 * out.norm());
  // Back at q after an assembly and an energy at q2 (which rewrite the parts' states): the products follow q.
  const Eigen::VectorXd at_q = Eigen::MatrixXd(c.energy->hessian(q)) * v;
  (void)c.energy->hessian(q2);
  (void)c.energy->value(q2);
  out.setZero();
  c.energy->add_hessian_times(q, solve::Tangent::CONFIGURED, 1.0, v, out);
  EXPECT_LT((out - at_q).norm(), 1e-11 * at_q.norm());
  out.setZero();
  (void)c.energy->value(q2);
  c.energy->add_hessian_times(q2, solve::Tangent::CONFIGURED, 1.0, v, out);
  EXPECT_LT((out - at_q2).norm(), 1e-11 * at_q2.norm());
}

TEST_P(CorotatedRelaxed, FineFieldMovesRigidlyWithTheFrames) {
  const auto b = testing::build(small_block(3, std::get<0>(GetParam())), "corotated.json");
  const Corotated c = corotated(*b, type(), hex20());
  const RelaxedField& field = *c.relaxed.field;
  const std::vector<Eigen::Vector3d> points = {{0.45, 0.15, 0.15}, {0.5, 0.3, 0.0}, {0.2, 0.05, 0.3}};
  const auto where = [](std::size_t) { return std::string("point"); };
  const Eigen::Vector3d t(0.3, -0.1, 0.7);
  const Eigen::VectorXd rigid = moved(c.type, c.rest, large_rotation(), t);
  const std::vector<Eigen::Vector3d> u = field.interpolate(
      field.rotated_fine_displacement(c.type, rigid, c.rest, c.energy->rotations(rigid)), points, where);
  for (std::size_t p = 0; p < points.size(); ++p)
    EXPECT_LT((u[p] - (large_rotation() * points[p] + t - points[p])).norm(), 1e-9) << p;
  // A deformed state moved rigidly: its fine field is the deformed one, moved.
  const Eigen::VectorXd q = deformed(c.rest, 5);
  const Eigen::VectorXd qm = moved(c.type, q, large_rotation(), t);
  const std::vector<Eigen::Vector3d> u0 =
      field.interpolate(field.rotated_fine_displacement(c.type, q, c.rest, c.energy->rotations(q)), points, where);
  const std::vector<Eigen::Vector3d> um =
      field.interpolate(field.rotated_fine_displacement(c.type, qm, c.rest, c.energy->rotations(qm)), points, where);
  for (std::size_t p = 0; p < points.size(); ++p)
    EXPECT_LT((um[p] + points[p] - (large_rotation() * (points[p] + u0[p]) + t)).norm(), 1e-9) << p;
  // At small displacements it is the linear fine field, to second order.
  const Eigen::VectorXd dq = deformed(c.rest, 9, 1e-6) - c.rest;
  const Eigen::VectorXd linear = field.fine_displacement(dq, {});
  const Eigen::VectorXd rotated =
      field.rotated_fine_displacement(c.type, c.rest + dq, c.rest, c.energy->rotations(c.rest + dq));
  EXPECT_LT((rotated - linear).norm(), 1e-4 * linear.norm());
}

TEST_P(CorotatedRelaxed, LoadIsTheWorkOnTheTurnedFineField) {
  const auto b = testing::build(small_block(3, std::get<0>(GetParam())), "corotated.json");
  Corotated c = corotated(*b, type(), hex20());
  const RelaxedField& field = *c.relaxed.field;
  const std::vector<Eigen::Vector3d> points = {{0.45, 0.15, 0.15}, {0.5, 0.3, 0.0}, {0.3, 0.05, 0.3}};
  const std::vector<Eigen::Vector3d> forces = {{1.0, -2.0, 0.5}, {0.0, 0.3, -1.0}, {0.7, 0.0, 0.2}};
  const Eigen::VectorXd f = field.spread(points, forces);
  const std::shared_ptr<const CorotatedPartsEnergy> parts(std::move(c.energy));
  const CorotatedFineLoad load(c.type, c.rest, parts, field, f);
  // E = −fᵀ u(q) with u the turned fine field, at a strained state turned far from rest.
  const Eigen::VectorXd q = moved(c.type, deformed(c.rest, 11, 2e-2), large_rotation(), Eigen::Vector3d(0.1, 0, 0));
  const Eigen::VectorXd u = field.rotated_fine_displacement(c.type, q, c.rest, parts->rotations(q));
  EXPECT_NEAR(load.value(q), -f.dot(u), 1e-9 * f.norm() * u.norm());
  // At rest its gradient is minus the linear relaxed load Xᵀ f.
  EXPECT_LT((load.gradient(c.rest) + field.generalised_force(f)).norm(), 1e-9 * field.generalised_force(f).norm());
  // The gradient is the derivative of the work (central differences).
  const Eigen::VectorXd g = load.gradient(q);
  const double h = 1e-6;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    Eigen::VectorXd plus = q;
    Eigen::VectorXd minus = q;
    plus(k) += h;
    minus(k) -= h;
    worst = std::max(worst, std::abs((load.value(plus) - load.value(minus)) / (2 * h) - g(k)));
  }
  EXPECT_LT(worst, 1e-6 * g.cwiseAbs().maxCoeff());
}

INSTANTIATE_TEST_SUITE_P(FrameTypeAndFineModel, CorotatedRelaxed,
                         ::testing::Combine(::testing::Values("affine", "quadratic"), ::testing::Bool()));

TEST(CorotatedRelaxedParts, FramesAreGroupedWhenTheyAreMoreThanTheLimit) {
  const auto b = testing::build(small_block(6, "affine"), "corotated.json");
  const auto& frames = b->pre.shape_functions.frame_positions;
  const VoxelParts all = voxel_parts(b->pre.shape_functions, frames, b->pre.material.inside, 100);
  EXPECT_EQ(all.count, static_cast<std::int32_t>(frames.size()));
  const VoxelParts two = voxel_parts(b->pre.shape_functions, frames, b->pre.material.inside, 2);
  EXPECT_EQ(two.count, 2);
  std::vector<int> seen(2, 0);
  for (std::size_t v = 0; v < two.part_of_voxel.size(); ++v) {
    ASSERT_EQ(two.part_of_voxel[v] >= 0, b->pre.material.inside[v] != 0);
    if (two.part_of_voxel[v] >= 0)
      seen[static_cast<std::size_t>(two.part_of_voxel[v])] = 1;
  }
  EXPECT_EQ(seen, std::vector<int>({1, 1}));
  // Fewer parts still sum to the same stiffness.
  const Corotated c = corotated(*b, kinematics::FrameType::AFFINE, false, 2);
  EXPECT_EQ(c.energy->part_count(), 2u + 1u + 1u); // two groups, the region frame's rigid elements, the remainder
  const Eigen::VectorXd q = deformed(c.rest, 3, 1e-7);
  const Eigen::MatrixXd K(c.relaxed.matrix);
  const double linear = 0.5 * (q - c.rest).dot(K * (q - c.rest));
  EXPECT_NEAR(c.energy->value(q), linear, 1e-4 * linear);
}

TEST(CorotatedRelaxedScene, CapturesTheRotationsOfABentCantilever) {
  // A heterogeneous cantilever (a stiff insert 100× the matrix) clamped by its region frame and bent by a tip load
  // to about 0.2 rad at the tip, where the linear law is off by the rotation's second order (0.8% L2 whatever the
  // frames). The corotated relaxed frames on the FEM's own hexahedra against the corotational FEM on the same
  // voxels: one rotation per part is exact for a part that moves rigidly, and what is left grows with the rotation
  // (each part turns the whole fine field by its own rotation), so at a tenth of the load it is at most a fifth.
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.05, "bounds": {"min": [0, 0, 0], "max": [1.0, 0.1, 0.1]}},
    "materials": [{"name": "soft", "E": 1e5, "nu": 0.3, "rho": 1000}, {"name": "stiff", "E": 1e7, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [1.0, 0.1, 0.1], "material": "soft"},
               {"type": "box", "min": [0.4, 0.0, 0.05], "max": [0.6, 0.05, 0.1], "material": "stiff"}],
    "frames": {"count": 3, "user": [{"name": "root", "region": {"min": [0, 0, 0], "max": [0.05, 0.1, 0.1]}}]},
    "elasticity": {"law": "corotational", "fine_element": "hex20"},
    "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.05, 0.1, 0.1]}}],
    "loads": [{"type": "force", "region": {"min": [0.95, 0, 0], "max": [1.0, 0.1, 0.1]}, "force": [0, 0, -0.05]}],
    "analysis": {"type": "static", "steps": 1}
  })");
  const auto error = [&](int frames, const std::string& law, double load) {
    nlohmann::json d = doc;
    d["loads"][0]["force"] = {0.0, 0.0, -load};
    auto fem_doc = d;
    fem_doc["elasticity"]["law"] = "corotational";
    fem_doc["model"] = {{"kind", "fem"}, {"subdivision", 1}, {"gauss_points", 3}};
    const auto fem = testing::build(fem_doc, "corotated_fem.json");
    simulation::Simulation reference(fem->scene, fem->pre);
    EXPECT_TRUE(reference.step().ok());
    d["frames"]["count"] = frames;
    d["elasticity"]["law"] = law;
    const auto b = testing::build(d, "corotated.json");
    simulation::Simulation sim(b->scene, b->pre);
    EXPECT_TRUE(sim.has_fine_field());
    EXPECT_TRUE(sim.step().ok());
    return validation::compare_models(sim, reference).l2_error;
  };
  const double linear = error(6, "linear", 0.05);
  EXPECT_GT(linear, 5e-3); // the nonlinearity the corotation must capture
  for (const int frames : {3, 6, 12})
    EXPECT_LT(error(frames, "corotational", 0.05), 0.15 * linear) << frames << " frames";
  EXPECT_LT(error(6, "corotational", 0.005), 0.2 * error(6, "corotational", 0.05));
}

} // namespace
} // namespace framesim::energy

// The relaxed stiffness (energy/relaxed_stiffness.hpp), checked by what its definition implies: rigid motions cost
// nothing; it is never stiffer than the frames' own hexahedral energy; its energy is the minimum of a constrained
// fine problem solved here independently (a dense KKT system); and for loads carried by rigid grips the frames'
// answer is exact on a heterogeneous 1D bar whatever frames are added.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/energy/relaxed_stiffness.hpp"
#include "framesim/energy/voxel_hexahedron.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/validation/model_comparison.hpp"
#include "support/built_scene.hpp"

namespace framesim::energy {
namespace {

using testing::Built;

std::unique_ptr<Built> build(const nlohmann::json& document) {
  return testing::build(document, "relaxed_stiffness_test.json");
}

/// A block of 5 × 3 × 3 voxels (h = 0.1 m) with a stiff insert in the middle voxel (E ratio 100), a region frame
/// on the first voxel layer and `frames` automatic frames of `type`.
nlohmann::json small_block(int frames, const std::string& type) {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.1, "bounds": {"min": [0, 0, 0], "max": [0.5, 0.3, 0.3]}},
    "materials": [{"name": "soft", "E": 1e5, "nu": 0.3, "rho": 1000},
                  {"name": "stiff", "E": 1e7, "nu": 0.25, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.5, 0.3, 0.3], "material": "soft"},
               {"type": "box", "min": [0.2, 0.1, 0.1], "max": [0.3, 0.2, 0.2], "material": "stiff"}],
    "elasticity": {"law": "linear", "relaxation": true}
  })");
  doc["frames"] = {{"count", frames},
                   {"user", {{{"name", "root"}, {"region", {{"min", {0, 0, 0}}, {"max", {0.1, 0.3, 0.3}}}}}}}};
  doc["model"] = {{"frame_type", type}};
  return doc;
}

/// The fine model built here from the public pieces, as the derivation states it: hexahedra with incompatible
/// modes on the voxels, lumped nodal volumes D, the frames' basis Φ at the corners with E-weighted mean weights
/// (w = 1 for the region frame at the corners of its region).
struct FineModel {
  Eigen::MatrixXd K, Phi;
  Eigen::VectorXd D;
};

FineModel fine_model(const Built& b, kinematics::FrameType type) {
  const material::MaterialImage& m = b.pre.material;
  const shape_functions::ShapeFunctions& sf = b.pre.shape_functions;
  const geometry::VoxelGrid& grid = m.grid;
  const Eigen::Vector3i lattice = grid.dims + Eigen::Vector3i::Ones();
  const auto node = [&](const Eigen::Vector3i& n) { return n.x() + lattice.x() * (n.y() + lattice.y() * n.z()); };
  const int nodes = lattice.prod(); // every voxel of small_block is inside
  FineModel f;
  f.K = Eigen::MatrixXd::Zero(3 * nodes, 3 * nodes);
  f.D = Eigen::VectorXd::Zero(3 * nodes);
  std::vector<std::vector<shape_functions::Influence>> influences(static_cast<std::size_t>(nodes));
  std::vector<double> total(static_cast<std::size_t>(nodes), 0.0);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const double E = m.youngs_modulus[static_cast<std::size_t>(v)];
    const Matrix24d Ke = voxel_stiffness(grid.spacing, E, m.poisson_ratio[static_cast<std::size_t>(v)]);
    for (int a = 0; a < 8; ++a) {
      const int na = node(grid.coords(v) + voxel_corner(a));
      f.D.segment<3>(3 * na).array() += grid.spacing.prod() / 8.0;
      for (int c = 0; c < 8; ++c)
        f.K.block<3, 3>(3 * na, 3 * node(grid.coords(v) + voxel_corner(c))) += Ke.block<3, 3>(3 * a, 3 * c);
      total[static_cast<std::size_t>(na)] += E;
      for (const shape_functions::Influence& i : sf.at(v)) {
        auto& list = influences[static_cast<std::size_t>(na)];
        auto it = std::find_if(list.begin(), list.end(), [&](const auto& x) { return x.frame == i.frame; });
        if (it == list.end())
          list.push_back({i.frame, E * i.weight});
        else
          it->weight += E * i.weight;
      }
    }
  }
  // A corner of a rigid-region voxel moves with its region: w = 1 for the region's frame.
  std::vector<std::int32_t> owner(static_cast<std::size_t>(nodes), -1);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (sf.rigid_owner_of(v) >= 0)
      for (int a = 0; a < 8; ++a)
        owner[static_cast<std::size_t>(node(grid.coords(v) + voxel_corner(a)))] = sf.rigid_owner_of(v);
  std::vector<kinematics::PointInfluences> points(static_cast<std::size_t>(nodes));
  for (int k = 0; k < lattice.z(); ++k)
    for (int j = 0; j < lattice.y(); ++j)
      for (int i = 0; i < lattice.x(); ++i) {
        const auto n = static_cast<std::size_t>(node({i, j, k}));
        for (auto& inf : influences[n])
          inf.weight /= total[n];
        if (owner[n] >= 0)
          influences[n] = {{owner[n], 1.0}};
        points[n] = {grid.origin + Eigen::Vector3d(i, j, k).cwiseProduct(grid.spacing), influences[n]};
      }
  const kinematics::LinearMap map(type, sf.frame_positions, points, kinematics::MapOrder::POINT);
  f.Phi = Eigen::MatrixXd(map.point_matrix());
  return f;
}

/// The DOF increments of the infinitesimal rigid motions u(p) = a + ω × p of frames of `type` at `frames`:
/// dof_count × 6, columns a = e_x, e_y, e_z, then ω = e_x, e_y, e_z (x = t + Q m(p − c): t moves by u(c), the
/// linear columns of Q by [ω]×).
Eigen::MatrixXd rigid_motion_dofs(kinematics::FrameType type, std::span<const Eigen::Vector3d> frames) {
  const int dofs = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(frames.size()) * dofs, 6);
  for (int m = 0; m < 6; ++m) {
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
    if (m < 3) {
      b(m) = 1.0;
    } else {
      const Eigen::Vector3d w = Eigen::Vector3d::Unit(m - 3);
      W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    }
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Eigen::Index base = static_cast<Eigen::Index>(i) * dofs;
      R.block<3, 1>(base, m) = b + W * frames[i];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          R(base + 3 + r * monomials + c, m) = W(r, c);
    }
  }
  return R;
}

/// The n × #rows matrix whose columns are the unit vectors of `rows`.
Eigen::MatrixXd selection(Eigen::Index n, const std::vector<Eigen::Index>& rows) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k)
    P(rows[k], static_cast<Eigen::Index>(k)) = 1.0;
  return P;
}

class RelaxedStiffnessProperties : public ::testing::TestWithParam<std::string> {};

TEST_P(RelaxedStiffnessProperties, RigidMotionsCostNothingAndTheMatrixIsPositiveSemiDefinite) {
  const auto b = build(small_block(3, GetParam()));
  const kinematics::FrameType type = kinematics::frame_type_from_name(GetParam(), "test");
  const RelaxedStiffness relaxed =
      relaxed_stiffness(type, b->pre.shape_functions.frame_positions, b->pre.material, b->pre.shape_functions);
  const Eigen::MatrixXd K(relaxed.matrix);
  EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm());
  const Eigen::MatrixXd R = rigid_motion_dofs(type, b->pre.shape_functions.frame_positions);
  EXPECT_LT((K * R).norm(), 1e-9 * K.norm() * R.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(K);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), -1e-9 * eigen.eigenvalues().maxCoeff());
  EXPECT_EQ(relaxed.nodes, 6u * 4u * 4u);
  // Consistent loads: a rigid motion's work is the loads' resultant and moment, whatever the fine correction.
  const std::vector<Eigen::Vector3d> points = {{0.45, 0.15, 0.15}, {0.5, 0.3, 0.0}, {0.2, 0.05, 0.3}};
  const std::vector<Eigen::Vector3d> forces = {{1.0, -2.0, 0.5}, {0.0, 0.3, -1.0}, {0.7, 0.0, 0.2}};
  const Eigen::VectorXd g = relaxed.field->generalised_force(points, forces);
  Eigen::Matrix<double, 6, 1> resultant = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t p = 0; p < points.size(); ++p) {
    resultant.head<3>() += forces[p];
    resultant.tail<3>() += points[p].cross(forces[p]);
  }
  EXPECT_LT((R.transpose() * g - resultant).norm(), 1e-9 * resultant.norm());
  EXPECT_EQ(relaxed.dependent_directions, 0u);
  // The fine field is the frames' field plus a fluctuation: a rigid motion of the frames moves it rigidly, and
  // the consistent forces are the adjoint of the field, gᵀ dq = fᵀ X dq.
  const RelaxedField& field = *relaxed.field;
  for (int m = 0; m < 6; ++m) {
    const Eigen::VectorXd u = field.fine_displacement(R.col(m), {});
    const std::vector<Eigen::Vector3d> at = field.interpolate(u, points, [](std::size_t) { return "point"; });
    for (std::size_t p = 0; p < points.size(); ++p) {
      const Eigen::Vector3d rigid = m < 3 ? Eigen::Vector3d(Eigen::Vector3d::Unit(m))
                                          : Eigen::Vector3d(Eigen::Vector3d::Unit(m - 3).cross(points[p]));
      EXPECT_LT((at[p] - rigid).norm(), 1e-9) << "motion " << m << ", point " << p;
    }
  }
  std::srand(3);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd dq = Eigen::VectorXd::Random(K.rows());
    const Eigen::VectorXd f = field.spread(points, forces);
    const double work = f.dot(field.fine_displacement(dq, {}));
    EXPECT_NEAR(field.generalised_force(f).dot(dq), work, 1e-9 * std::abs(work) + 1e-12);
  }
  EXPECT_THROW((void)field.interpolate(Eigen::VectorXd::Zero(field.fine_dofs()),
                                       std::vector<Eigen::Vector3d>{{2.0, 0.1, 0.1}},
                                       [](std::size_t) { return "far point"; }),
               InputError);
}

TEST_P(RelaxedStiffnessProperties, StaticAnswerIsTheFineSolution) {
  // The block clamped by its region frame (every one of its DOFs fixed) under point loads: the relaxed static
  // answer's fine field is the fine model's own solution with the region's nodes held, solved here densely.
  const auto b = build(small_block(3, GetParam()));
  const kinematics::FrameType type = kinematics::frame_type_from_name(GetParam(), "test");
  const std::int32_t region = b->pre.shape_functions.rigid_owner_of(0);
  ASSERT_GE(region, 0);
  const int n = kinematics::dof_count(type);
  RelaxationOptions options;
  options.fixed_dofs.assign(b->pre.shape_functions.frame_positions.size() * static_cast<std::size_t>(n), 0);
  for (int k = 0; k < n; ++k)
    options.fixed_dofs[static_cast<std::size_t>(region * n + k)] = 1;
  const RelaxedStiffness relaxed =
      relaxed_stiffness(type, b->pre.shape_functions.frame_positions, b->pre.material, b->pre.shape_functions, options);
  const std::vector<Eigen::Vector3d> points = {{0.45, 0.15, 0.15}, {0.5, 0.3, 0.0}, {0.3, 0.05, 0.3}};
  const std::vector<Eigen::Vector3d> forces = {{1.0, -2.0, 0.5}, {0.0, 0.3, -1.0}, {0.7, 0.0, 0.2}};
  const Eigen::VectorXd f = relaxed.field->spread(points, forces);
  const Eigen::VectorXd g = relaxed.field->generalised_force(f);
  std::vector<Eigen::Index> free;
  for (Eigen::Index k = 0; k < g.size(); ++k)
    if (options.fixed_dofs[static_cast<std::size_t>(k)] == 0 && relaxed.held_dofs[static_cast<std::size_t>(k)] == 0)
      free.push_back(k);
  const Eigen::MatrixXd K(relaxed.matrix);
  Eigen::VectorXd dq;
  const Eigen::MatrixXd P = selection(g.size(), free);
  dq = P * (P.transpose() * K * P).ldlt().solve(P.transpose() * g);
  const Eigen::VectorXd u = relaxed.field->fine_displacement(dq, f);
  const FineModel fine = fine_model(*b, type);
  std::vector<Eigen::Index> loose; // the nodes off the region: x >= 0.1 (node i has x index i % 6)
  for (Eigen::Index k = 0; k < fine.K.rows(); ++k)
    if ((k / 3) % 6 >= 2)
      loose.push_back(k);
  const Eigen::MatrixXd L = selection(fine.K.rows(), loose);
  const Eigen::VectorXd exact = L * (L.transpose() * fine.K * L).ldlt().solve(L.transpose() * f);
  EXPECT_LT((u - exact).norm(), 1e-8 * exact.norm());
}

TEST(RelaxedStiffness, IsTheMinimumOfTheFineEnergyWithTheFramesFieldAsProjection) {
  // Affine frames (no quadratic coefficients to hold), stiffening off: E(q) = min ½ uᵀ K u subject to u = Φq on
  // the region's nodes and (Φᵀ D)_free u = (Φᵀ D Φ q)_free for the frames without a region, solved as one dense
  // KKT system; and E(q) <= ½ (Φq)ᵀ K (Φq), Φq being feasible.
  const auto b = build(small_block(3, "affine"));
  const kinematics::FrameType type = kinematics::FrameType::AFFINE;
  RelaxationOptions options;
  options.rigid_stiffening = 1.0;
  const RelaxedStiffness relaxed =
      relaxed_stiffness(type, b->pre.shape_functions.frame_positions, b->pre.material, b->pre.shape_functions, options);
  const FineModel f = fine_model(*b, type);
  const Eigen::Index n = f.K.rows();
  const Eigen::Index dofs = f.Phi.cols();
  // Held nodes: the corners of the region's voxels (x < 0.1 + round-off); the region frame is the first user frame.
  std::vector<Eigen::Index> held;
  for (Eigen::Index i = 0; i < n / 3; ++i)
    if (i % 6 <= 1)
      for (int k = 0; k < 3; ++k)
        held.push_back(3 * i + k);
  const std::int32_t region = b->pre.shape_functions.rigid_owner_of(0);
  ASSERT_GE(region, 0);
  std::vector<Eigen::Index> constrained;
  for (Eigen::Index k = 0; k < dofs; ++k)
    if (k / 12 != region)
      constrained.push_back(k);
  const auto h = static_cast<Eigen::Index>(held.size());
  const auto c = static_cast<Eigen::Index>(constrained.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(h + c, n); // the constraint rows, each scaled to K's magnitude
  Eigen::MatrixXd Aq = Eigen::MatrixXd::Zero(h + c, dofs);
  const Eigen::MatrixXd PhiD = f.Phi.transpose() * f.D.asDiagonal();
  for (Eigen::Index r = 0; r < h; ++r) {
    A(r, held[static_cast<std::size_t>(r)]) = 1.0;
    Aq.row(r) = f.Phi.row(held[static_cast<std::size_t>(r)]);
  }
  for (Eigen::Index r = 0; r < c; ++r) {
    A.row(h + r) = PhiD.row(constrained[static_cast<std::size_t>(r)]);
    Aq.row(h + r) = PhiD.row(constrained[static_cast<std::size_t>(r)]) * f.Phi;
  }
  const double unit = f.K.norm();
  for (Eigen::Index r = 0; r < h + c; ++r) {
    const double s = unit / A.row(r).norm();
    A.row(r) *= s;
    Aq.row(r) *= s;
  }
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + h + c, n + h + c);
  kkt.topLeftCorner(n, n) = f.K;
  kkt.topRightCorner(n, h + c) = A.transpose();
  kkt.bottomLeftCorner(h + c, n) = A;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
  ASSERT_EQ(lu.rank(), n + h + c);
  std::srand(7);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = 1e-3 * Eigen::VectorXd::Random(dofs);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + h + c);
    rhs.tail(h + c) = Aq * q;
    const Eigen::VectorXd u = lu.solve(rhs).head(n);
    const double fine = 0.5 * u.dot(f.K * u);
    const double frames = 0.5 * q.dot(relaxed.matrix * q);
    EXPECT_NEAR(frames, fine, 1e-8 * fine) << "trial " << trial;
    // The minimiser is the fine field of q.
    EXPECT_LT((relaxed.field->fine_displacement(q, {}) - u).norm(), 1e-7 * u.norm()) << "trial " << trial;
    EXPECT_LE(frames, 0.5 * (f.Phi * q).dot(f.K * (f.Phi * q)) * (1.0 + 1e-12));
  }
}

INSTANTIATE_TEST_SUITE_P(FrameTypes, RelaxedStiffnessProperties, ::testing::Values("affine", "quadratic"));

/// The three-segment bar of the validation suite (E = 1e5, 1e7, 1e6 Pa, ν = 0, 0.2 m each, section 0.02 m)
/// between two grips held by region frames, the left one clamped, 25 Pa pulling the right end face, with `extra`
/// automatic frames.
nlohmann::json three_segment_bar(int extra) {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.01, "bounds": {"min": [0, 0, 0], "max": [0.62, 0.02, 0.02]}},
    "materials": [{"name": "grip", "E": 1e11, "nu": 0.0, "rho": 1000}, {"name": "soft", "E": 1e5, "nu": 0.0, "rho": 1000},
                  {"name": "stiff", "E": 1e7, "nu": 0.0, "rho": 1000}, {"name": "medium", "E": 1e6, "nu": 0.0, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0.0, 0, 0], "max": [0.01, 0.02, 0.02], "material": "grip"},
               {"type": "box", "min": [0.01, 0, 0], "max": [0.21, 0.02, 0.02], "material": "soft"},
               {"type": "box", "min": [0.21, 0, 0], "max": [0.41, 0.02, 0.02], "material": "stiff"},
               {"type": "box", "min": [0.41, 0, 0], "max": [0.61, 0.02, 0.02], "material": "medium"},
               {"type": "box", "min": [0.61, 0, 0], "max": [0.62, 0.02, 0.02], "material": "grip"}],
    "frames": {"user": [{"name": "left_grip", "region": {"min": [0.0, 0, 0], "max": [0.01, 0.02, 0.02]}},
                        {"name": "right_grip", "region": {"min": [0.61, 0, 0], "max": [0.62, 0.02, 0.02]}}]},
    "elasticity": {"law": "linear", "relaxation": true},
    "boundary_conditions": [{"type": "fixed_frames", "frames": ["left_grip"]}],
    "loads": [{"type": "traction", "region": {"min": [0.62, 0, 0], "max": [0.62, 0.02, 0.02]}, "face": "+x",
               "traction": [25, 0, 0]}],
    "analysis": {"type": "static", "steps": 1}
  })");
  doc["frames"]["count"] = extra;
  return doc;
}

class RelaxedBar : public ::testing::TestWithParam<int> {};

TEST_P(RelaxedBar, IsExactWhateverFramesAreAdded) {
  // Exact: uniform stress σ = 25 Pa, so the right grip moves by σ Σ L_i / E_i (the grips' own strain, 25/1e11 over
  // 1.5 cm, is 1e-7 of it). The grips carry the load and the clamp, so both lie in the frames' dual space and the
  // frames' answer is the projection of the fine one, which is exact for a uniaxial ν = 0 state on hexahedra.
  const auto b = build(three_segment_bar(GetParam()));
  simulation::Simulation sim(b->scene, b->pre);
  const simulation::StepReport r = sim.step();
  ASSERT_TRUE(r.ok()) << r.solve.summary();
  const double exact = 25.0 * (0.2 / 1e5 + 0.2 / 1e7 + 0.2 / 1e6);
  const Eigen::Vector3d tip(0.615, 0.01, 0.01);
  const kinematics::LinearMap map(sim.model().frame_type(), sim.model().rest_positions(),
                                  std::vector<kinematics::PointInfluences>{sim.model().point_influences(tip, "tip")},
                                  kinematics::MapOrder::POINT);
  const Eigen::Vector3d u = map.points(sim.q())[0] - tip;
  EXPECT_NEAR(u.x(), exact, 1e-5 * exact) << GetParam() << " extra frames";
  // No lateral motion but round-off. The grips (1e6 times the soft segment) are rigid elements whose energy is
  // written in their frame's linear coefficients, so their 4e9 N/m of stretch stiffness does not leak into the
  // translations. What is left is ε·|K_e| of the segments' 248 elements (up to 1e5 N/m each) against the bar's
  // lateral stiffness (3EI/L³ ≈ 0.02 N/m): at most 248 · 2e-16 · 1e5 / 0.02 ≈ 2.5e-7 of the axial motion. Through
  // K_e the grips gave 1.2e-5.
  EXPECT_LT(std::abs(u.y()) + std::abs(u.z()), 1e-6 * exact);
  // The model's displacement field is the fine one, which is exact everywhere: u(x) = σ ∫ dx / E, with the grips
  // rigid.
  ASSERT_TRUE(sim.has_fine_field());
  const auto exact_at = [](double x) {
    const double soft = std::clamp(x - 0.01, 0.0, 0.2), stiff = std::clamp(x - 0.21, 0.0, 0.2),
                 medium = std::clamp(x - 0.41, 0.0, 0.2);
    return 25.0 * (soft / 1e5 + stiff / 1e7 + medium / 1e6);
  };
  std::vector<Eigen::Vector3d> centres;
  for (int i = 0; i < 62; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        centres.emplace_back(0.005 + 0.01 * i, 0.005 + 0.01 * j, 0.005 + 0.01 * k);
  const std::vector<Eigen::Vector3d> field =
      sim.displacements_at(sim.q(), centres, [](std::size_t) { return std::string("voxel centre"); });
  double worst = 0.0, lateral = 0.0;
  for (std::size_t p = 0; p < centres.size(); ++p) {
    worst = std::max(worst, std::abs(field[p].x() - exact_at(centres[p].x())));
    lateral = std::max(lateral, field[p].tail<2>().norm());
  }
  EXPECT_LT(lateral, 1e-6 * exact) << "round-off, as at the tip";
  // 20 quadratic frames (600 DOFs) on this 2 × 2-voxel section are nearly dependent at the voxel resolution: the
  // constraints' compliance S' is then ill-conditioned and its round-off reaches the field. The bound is the
  // suite's target for the bar (0.5% L2), with a margin of 5.
  const double bound = GetParam() >= 20 ? 1e-3 : 1e-5;
  EXPECT_LT(worst, bound * exact) << GetParam() << " extra frames";
}

INSTANTIATE_TEST_SUITE_P(ExtraFrames, RelaxedBar, ::testing::Values(0, 1, 3, 10, 20));

TEST(RelaxedStiffnessScene, TheTwentyNodeFineModelReproducesTheReferenceFem) {
  // A heterogeneous block (ν = 0.3, a stiff insert 100× the matrix) between two grips 1e6× stiffer than the matrix,
  // the left one fixed, the right one pulled and twisted. The relaxed frames on the FEM's own 20-node hexahedra
  // (fine_element "hex20") solve that FEM's problem whatever frames are added; the only difference left is the
  // FEM's grips, which are stiff material rather than rigid (their strain is about 1e-6 of the matrix's).
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.05, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1]}},
    "materials": [{"name": "grip", "E": 1e11, "nu": 0.3, "rho": 1000}, {"name": "soft", "E": 1e5, "nu": 0.3, "rho": 1000},
                  {"name": "stiff", "E": 1e7, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "soft"},
               {"type": "box", "min": [0.15, 0.0, 0.05], "max": [0.25, 0.05, 0.1], "material": "stiff"},
               {"type": "box", "min": [0, 0, 0], "max": [0.05, 0.1, 0.1], "material": "grip"},
               {"type": "box", "min": [0.35, 0, 0], "max": [0.4, 0.1, 0.1], "material": "grip"}],
    "frames": {"user": [{"name": "left", "region": {"min": [0, 0, 0], "max": [0.05, 0.1, 0.1]}},
                        {"name": "right", "region": {"min": [0.35, 0, 0], "max": [0.4, 0.1, 0.1]}}]},
    "elasticity": {"law": "linear", "fine_element": "hex20"},
    "boundary_conditions": [{"type": "fixed_frames", "frames": ["left"]}],
    "loads": [{"type": "point_force", "point": [0.4, 0.1, 0.1], "force": [2, -1, 1]}],
    "analysis": {"type": "static", "steps": 1}
  })");
  auto fem_doc = doc;
  fem_doc["model"] = {{"kind", "fem"}, {"subdivision", 1}, {"gauss_points", 3}};
  const auto fem = build(fem_doc);
  simulation::Simulation reference(fem->scene, fem->pre);
  ASSERT_TRUE(reference.step().ok());
  for (const int extra : {0, 3}) {
    doc["frames"]["count"] = extra;
    const auto b = build(doc);
    simulation::Simulation frames(b->scene, b->pre);
    ASSERT_TRUE(frames.has_fine_field());
    ASSERT_TRUE(frames.step().ok());
    const validation::ModelComparison c = validation::compare_models(frames, reference);
    EXPECT_LT(c.l2_error, 1e-5) << extra << " extra frames";
  }
}

TEST(RelaxedStiffnessScene, IsChosenAutomaticallyForTheLinearAndCorotationalLaws) {
  nlohmann::json doc = small_block(2, "affine");
  doc["elasticity"].erase("relaxation"); // "auto"
  {
    const auto b = build(doc);
    const simulation::Simulation sim(b->scene, b->pre);
    EXPECT_NE(static_cast<const void*>(&sim.elastic()), static_cast<const void*>(&sim.sample_elastic()));
  }
  doc["elasticity"]["law"] = "corotational";
  {
    const auto b = build(doc);
    const simulation::Simulation sim(b->scene, b->pre);
    EXPECT_NE(static_cast<const void*>(&sim.elastic()), static_cast<const void*>(&sim.sample_elastic()));
    EXPECT_TRUE(sim.has_fine_field());
  }
  doc["elasticity"]["law"] = "stable_neo_hookean";
  {
    const auto b = build(doc);
    const simulation::Simulation sim(b->scene, b->pre);
    EXPECT_EQ(static_cast<const void*>(&sim.elastic()), static_cast<const void*>(&sim.sample_elastic()));
  }
  doc["elasticity"]["law"] = "linear";
  doc["elasticity"]["relaxation"] = false;
  {
    const auto b = build(doc);
    const simulation::Simulation sim(b->scene, b->pre);
    EXPECT_EQ(static_cast<const void*>(&sim.elastic()), static_cast<const void*>(&sim.sample_elastic()));
  }
}

TEST(RelaxedStiffnessScene, NeedsTheLinearOrCorotationalLawAndFrames) {
  nlohmann::json doc = small_block(2, "affine");
  doc["elasticity"]["law"] = "stable_neo_hookean";
  const auto b = build(doc);
  try {
    simulation::Simulation sim(b->scene, b->pre);
    FAIL() << "accepted the stable Neo-Hookean law";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/elasticity/relaxation"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("linear"), std::string::npos) << e.what();
  }
  nlohmann::json bad = small_block(2, "affine");
  bad["elasticity"]["relaxation"] = "yes";
  EXPECT_THROW((void)scenefile::parse_scene(bad.dump(), "bad.json"), InputError);
  nlohmann::json element = small_block(2, "affine");
  element["elasticity"]["fine_element"] = "hex27";
  try {
    (void)scenefile::parse_scene(element.dump(), "bad.json");
    FAIL() << "accepted fine_element hex27";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/elasticity/fine_element"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hex20"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace framesim::energy

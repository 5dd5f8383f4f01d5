// The relaxed stiffness (energy/relaxed_stiffness.hpp), checked by what its definition implies: rigid motions cost
// nothing; it is never stiffer than the frames' own hexahedral energy; its energy is the minimum of a constrained
// fine problem solved here independently (a dense KKT system); and for loads carried by rigid grips the frames'
// answer is exact on a heterogeneous 1D bar whatever frames are added.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/energy/relaxed_stiffness.hpp"
#include "framesim/energy/voxel_hexahedron.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::energy {
namespace {

struct Built {
  scenefile::Scene scene;
  model::Precomputation pre;
};

std::unique_ptr<Built> build(const nlohmann::json& document) {
  auto b = std::make_unique<Built>();
  b->scene = scenefile::parse_scene(document.dump(), "relaxed_stiffness_test.json");
  b->pre = pipeline::precompute(b->scene);
  return b;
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
  const Eigen::VectorXd g = relaxed.loads->generalised_force(points, forces);
  Eigen::Matrix<double, 6, 1> resultant = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t p = 0; p < points.size(); ++p) {
    resultant.head<3>() += forces[p];
    resultant.tail<3>() += points[p].cross(forces[p]);
  }
  EXPECT_LT((R.transpose() * g - resultant).norm(), 1e-9 * resultant.norm());
  EXPECT_EQ(relaxed.dependent_directions, 0u);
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
  // No lateral motion but round-off: the grips are 1e8 times stiffer than the soft segment, which with (L/h)² =
  // 3600 puts the fine factor's condition near 4e11, so 1e-16 of it is about 4e-5 of the solution.
  EXPECT_LT(std::abs(u.y()) + std::abs(u.z()), 1e-3 * exact);
}

INSTANTIATE_TEST_SUITE_P(ExtraFrames, RelaxedBar, ::testing::Values(0, 1, 3, 10));

TEST(RelaxedStiffnessScene, IsChosenAutomaticallyForTheLinearLawOnly) {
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

TEST(RelaxedStiffnessScene, NeedsTheLinearLawAndFrames) {
  nlohmann::json doc = small_block(2, "affine");
  doc["elasticity"]["law"] = "corotational";
  const auto b = build(doc);
  try {
    simulation::Simulation sim(b->scene, b->pre);
    FAIL() << "accepted the corotational law";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/elasticity/relaxation"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("linear"), std::string::npos) << e.what();
  }
  nlohmann::json bad = small_block(2, "affine");
  bad["elasticity"]["relaxation"] = "yes";
  EXPECT_THROW((void)scenefile::parse_scene(bad.dump(), "bad.json"), InputError);
}

} // namespace
} // namespace framesim::energy

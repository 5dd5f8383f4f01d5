// The model interface for every discretisation (frames, affine and quadratic, the 20-node FEM and the composite FEM):
// point influences reproduce x = J q at a random state, affine DOFs give x and F exactly (patch test), the DOFs a FRAME
// region prescribes, named frames, and InputErrors for points outside the object.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/model/model.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "support/built_scene.hpp"

namespace framesim::model {
namespace {

using testing::Built;

/// A block 0.2 × 0.1 × 0.1 m (voxel 0.025 m: 8 × 4 × 4) with two materials, clamped at x <= 0.025 m, and a user
/// frame "tip" at a point; `kind` "affine", "quadratic" (3 automatic frames), "fem" or "composite" (bricks of 2³
/// voxels, boundaries at the even voxel indices).
std::unique_ptr<Built> block(const std::string& kind) {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.025, "bounds": {"min": [0, 0, 0], "max": [0.2, 0.1, 0.1]}},
    "materials": [{"name": "soft", "E": 1e5, "nu": 0.3, "rho": 1000},
                  {"name": "hard", "E": 1e7, "nu": 0.3, "rho": 3000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.2, 0.1, 0.1], "material": "soft"},
               {"type": "box", "min": [0.1, 0, 0], "max": [0.15, 0.1, 0.1], "material": "hard"}],
    "frames": {"count": 3, "user": [{"name": "tip", "point": [0.19, 0.05, 0.05]}]},
    "boundary_conditions": [{"type": "clamp", "name": "root", "region": {"min": [0, 0, 0], "max": [0.025, 0.1, 0.1]}}]
  })");
  if (kind == "fem")
    doc["model"] = {{"kind", "fem"}};
  else if (kind == "composite")
    doc["model"] = {{"kind", "composite_fem"}, {"coarsening", 2}};
  else
    doc["model"] = {{"frame_type", kind}};
  auto b = testing::build(doc, "model_interface_test.json");
  b->model = make_model(b->scene, b->pre);
  return b;
}

/// Points inside the block, on its surface and up to half a voxel outside it.
std::vector<Eigen::Vector3d> test_points() {
  return {{0.013, 0.05, 0.05}, {0.1, 0.05, 0.05}, {0.137, 0.021, 0.083}, {0.2, 0.1, 0.1},
          {0.0, 0.0, 0.0},     {0.07, 0.0, 0.04}, {0.19, 0.099, 0.001}};
}

class ModelInterface : public ::testing::TestWithParam<std::string> {};

TEST_P(ModelInterface, TheFactoryBuildsTheModelTheSceneAsksFor) {
  const auto b = block(GetParam());
  const Model& m = *b->model;
  if (GetParam() == "fem" || GetParam() == "composite") {
    EXPECT_EQ(m.frame_type(), kinematics::FrameType::NODE);
    ASSERT_NE(m.hex_mesh(), nullptr);
    EXPECT_EQ(m.voxel_shape_functions(), nullptr);
    EXPECT_FALSE(m.has_frame_axes());
    EXPECT_EQ(m.frame_count(), m.hex_mesh()->nodes.size());
  } else {
    EXPECT_EQ(m.frame_type(),
              GetParam() == "affine" ? kinematics::FrameType::AFFINE : kinematics::FrameType::QUADRATIC);
    EXPECT_EQ(m.hex_mesh(), nullptr);
    EXPECT_EQ(m.voxel_shape_functions(), &b->pre.shape_functions);
    EXPECT_TRUE(m.has_frame_axes());
    EXPECT_EQ(m.frame_count(), b->pre.placement.frames.size());
  }
  EXPECT_EQ(m.dof_count(), static_cast<Eigen::Index>(m.frame_count()) * kinematics::dof_count(m.frame_type()));
  EXPECT_EQ(m.rest_dofs().size(), m.dof_count());
  EXPECT_GT(m.samples().size(), 0U);
  double mass = 0.0;
  for (std::size_t v = 0; v < b->pre.material.density.size(); ++v)
    if (b->pre.material.inside[v] != 0)
      mass += b->pre.material.density[v] * b->pre.material.grid.voxel_volume();
  EXPECT_NEAR(m.mass_points().total_mass(), mass, 1e-9 * mass) << "the mass points hold the object's mass";
}

TEST_P(ModelInterface, PointInfluencesReproduceTheDofToPositionMap) {
  // x(p) = Σ_i w_i(p) [t_i + Q_i m(p − c_i)] (kinematics/frame_type.hpp), evaluated here from the influences by
  // hand, against the LinearMap built on them, at a random state.
  const auto b = block(GetParam());
  const Model& m = *b->model;
  const kinematics::FrameType type = m.frame_type();
  const int n = kinematics::dof_count(type), M = kinematics::monomial_count(type);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 0.1);
  Eigen::VectorXd q = m.rest_dofs();
  for (Eigen::Index i = 0; i < q.size(); ++i)
    q[i] += normal(rng);
  std::vector<kinematics::PointInfluences> points;
  for (const Eigen::Vector3d& p : test_points())
    points.push_back(m.point_influences(p, "test point"));
  const kinematics::LinearMap map(type, m.rest_positions(), points, kinematics::MapOrder::POINT);
  const std::vector<Eigen::Vector3d> x = map.points(q);
  for (std::size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(points[k].rest_position, test_points()[k]);
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    double weights = 0.0;
    for (const shape_functions::Influence& inf : points[k].influences) {
      const Eigen::Index o = static_cast<Eigen::Index>(inf.frame) * n;
      const Eigen::Vector3d u = points[k].rest_position - m.rest_positions()[static_cast<std::size_t>(inf.frame)];
      const double mono[9] = {u.x(),         u.y(),         u.z(),         u.x() * u.x(), u.y() * u.y(),
                              u.z() * u.z(), u.x() * u.y(), u.y() * u.z(), u.x() * u.z()};
      Eigen::Vector3d d = q.segment<3>(o);
      for (int r = 0; r < 3; ++r)
        for (int j = 0; j < M; ++j)
          d[r] += q[o + 3 + r * M + j] * mono[j];
      expected += inf.weight * d;
      weights += inf.weight;
    }
    EXPECT_NEAR(weights, 1.0, 1e-12) << "partition of unity at point " << k;
    EXPECT_LT((x[k] - expected).norm(), 1e-12) << "point " << k;
  }
  // Voxel centres: the same map from voxel_influences.
  const geometry::VoxelGrid& grid = b->pre.material.grid;
  for (std::int64_t v : {std::int64_t{0}, grid.voxel_count() / 2, grid.voxel_count() - 1}) {
    const kinematics::PointInfluences at_voxel = m.voxel_influences(v);
    EXPECT_EQ(at_voxel.rest_position, grid.centre(v));
    const kinematics::PointInfluences at_point = m.point_influences(grid.centre(v), "voxel centre");
    const std::vector<kinematics::PointInfluences> both = {at_voxel, at_point};
    const auto xs = kinematics::LinearMap(type, m.rest_positions(), both, kinematics::MapOrder::POINT).points(q);
    EXPECT_LT((xs[0] - xs[1]).norm(), 1e-9) << "voxel " << v;
  }
}

TEST_P(ModelInterface, AffineDofsGiveAffinePositionsAndGradientsExactly) {
  // Patch test: every carrier at t_i = B c_i + b with linear part B (higher monomials 0) is the affine field
  // x = B p + b, so every point moves to B p + b with F = B, for the FEM and for partition-of-unity weights.
  const auto b = block(GetParam());
  const Model& m = *b->model;
  const kinematics::FrameType type = m.frame_type();
  const int n = kinematics::dof_count(type), M = kinematics::monomial_count(type);
  Eigen::Matrix3d B;
  B << 1.1, 0.2, -0.1, 0.05, 0.9, 0.3, -0.2, 0.1, 1.3;
  const Eigen::Vector3d shift(0.01, -0.02, 0.03);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.dof_count());
  for (std::size_t i = 0; i < m.frame_count(); ++i) {
    const Eigen::Index o = static_cast<Eigen::Index>(i) * n;
    q.segment<3>(o) = B * m.rest_positions()[i] + shift;
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < M && j < 3; ++j)
        q[o + 3 + r * M + j] = B(r, j);
  }
  std::vector<kinematics::PointInfluences> points;
  for (const Eigen::Vector3d& p : test_points())
    points.push_back(m.point_influences(p, "test point"));
  for (std::size_t s = 0; s < m.samples().size(); s += 7)
    points.push_back({m.samples().samples[s].position, m.samples().samples[s].influences});
  const kinematics::LinearMap map(type, m.rest_positions(), points, kinematics::MapOrder::DEFORMATION_GRADIENT);
  const std::vector<Eigen::Vector3d> x = map.points(q);
  const std::vector<Eigen::Matrix3d> F = map.deformation_gradients(q);
  for (std::size_t k = 0; k < points.size(); ++k) {
    EXPECT_LT((x[k] - (B * points[k].rest_position + shift)).norm(), 1e-12) << "point " << k;
    EXPECT_LT((F[k] - B).norm(), 1e-9) << "point " << k;
  }
}

TEST_P(ModelInterface, AFrameRegionPrescribesTheCarriersOfItsVoxels) {
  const auto b = block(GetParam());
  const Model& m = *b->model;
  const scenefile::BoundaryConditionSpec& clamp = b->scene.simulation.boundary_conditions.at(0);
  ASSERT_EQ(clamp.method, scenefile::ConstraintMethod::FRAME);
  const std::vector<std::int32_t> frames = m.region_frames(clamp);
  const geometry::VoxelGrid& grid = b->pre.material.grid;
  if (GetParam() == "fem") {
    // The nodes of the 4 × 4 voxels of the layer x <= 0.025 m: 2·5·5 corners + 5·5 + 2·4·5 + 2·5·4 mid-edge nodes.
    EXPECT_EQ(frames.size(), 155U);
    for (std::int32_t a : frames)
      EXPECT_LE(m.rest_positions()[static_cast<std::size_t>(a)].x(), 0.025 + 1e-12);
  } else if (GetParam() == "composite") {
    // The brick nodes in the clamped layer's extent x <= 0.025 m: on the bricks' face x = 0 (2 × 2 bricks) 3·3
    // corners + 2·3·2 mid-edge nodes, and the 3·3 mid-edge nodes of the x edges at x = 0.025 m.
    EXPECT_EQ(frames.size(), 30U);
    for (std::int32_t a : frames)
      EXPECT_LE(m.rest_positions()[static_cast<std::size_t>(a)].x(), 0.025 + 1e-12);
  } else {
    // The frame sourced on the region: weight 1 at every voxel whose centre lies in it.
    ASSERT_EQ(frames.size(), 1U);
    EXPECT_EQ(b->pre.placement.frames[static_cast<std::size_t>(frames[0])].name, clamp.frame);
    int seeds = 0;
    for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
      if (!clamp.box.contains(grid.centre(v)))
        continue;
      ++seeds;
      double w = 0.0;
      for (const shape_functions::Influence& inf : m.voxel_influences(v).influences)
        if (inf.frame == frames[0])
          w = inf.weight;
      EXPECT_DOUBLE_EQ(w, 1.0) << "voxel " << v;
    }
    EXPECT_EQ(seeds, 16);
  }
  // A fixed_frames name: the frame itself, or the nodes of the voxel holding the user frame's point.
  const std::vector<std::int32_t> tip = m.named_frames("tip", "/boundary_conditions/1");
  EXPECT_EQ(tip.size(), GetParam() == "fem" || GetParam() == "composite" ? 20U : 1U);
  // The point's voxel starts at x = 0.175 m, its brick at 0.15 m.
  for (std::int32_t a : tip)
    EXPECT_GE(m.rest_positions()[static_cast<std::size_t>(a)].x(), (GetParam() == "composite" ? 0.15 : 0.175) - 1e-12);
}

TEST_P(ModelInterface, BadPointsAndNamesAreInputErrorsNamingTheKey) {
  const auto b = block(GetParam());
  const Model& m = *b->model;
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.5, 0.05, 0.05), Eigen::Vector3d(0.1, 0.05, -0.2)})
    EXPECT_EQ(message([&] { (void)m.point_influences(p, "/output/probes/2"); })
                  .rfind(fmt::format("/output/probes/2: point [{:g}, {:g}, {:g}] lies outside the object", p.x(), p.y(),
                                     p.z()),
                         0),
              0U);
  EXPECT_NE(message([&] {
              (void)m.named_frames("nowhere", "/boundary_conditions/3/frames/0");
            }).find("/boundary_conditions/3/frames/0: no "),
            std::string::npos);
  if (GetParam() == "fem" || GetParam() == "composite") {
    EXPECT_NE(message([&] { (void)m.named_frames("auto_0", "/x"); }).find("automatic frames do not exist"),
              std::string::npos);
  }
  scenefile::BoundaryConditionSpec empty = b->scene.simulation.boundary_conditions.at(0);
  empty.box = Eigen::AlignedBox3d(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2));
  empty.frame = "no_such_frame";
  empty.where = "/boundary_conditions/0";
  EXPECT_EQ(message([&] { (void)m.region_frames(empty); }).rfind("/boundary_conditions/0: ", 0), 0U);
}

INSTANTIATE_TEST_SUITE_P(Kinds, ModelInterface, ::testing::Values("affine", "quadratic", "fem", "composite"));

} // namespace
} // namespace framesim::model

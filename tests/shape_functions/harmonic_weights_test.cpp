// Material-aware harmonic weights (harmonic_weights.hpp): exact 1D compliance interpolation, partition of unity and
// the maximum principle, mirror symmetry, the flux continuity across stiff inclusions, failure paths, and the 1D
// validation bar end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "apps/cli_runner.hpp"
#include "framesim/core/error.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/shape_functions/harmonic_weights.hpp"
#include "framesim/shape_functions/rigid_regions.hpp"
#include "shape_functions/shape_test_scenes.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

constexpr int NX = 60;
constexpr double H = 0.01;

// Three segments, E ratio 100 between the softest and the stiffest.
double segment_E(int i) {
  return i < 20 ? 1e5 : (i < 40 ? 1e7 : 1e6);
}
int segment_label(int i) {
  return i < 20 ? 0 : (i < 40 ? 1 : 2);
}

// ∫ ds/E from the centre of column 0 to the centre of column i (E constant per voxel: exact by halves).
double compliance_between_centres(int i) {
  double c = 0.0;
  for (int j = 0; j < i; ++j)
    c += 0.5 * H * (1.0 / segment_E(j) + 1.0 / segment_E(j + 1));
  return c;
}

// ∫ ds/E from the inner face of column 0 (x = H) to the centre of column i >= 1: a rigid end column adds none.
double compliance_from_face(int i) {
  double c = 0.5 * H / segment_E(1);
  for (int j = 1; j < i; ++j)
    c += 0.5 * H * (1.0 / segment_E(j) + 1.0 / segment_E(j + 1));
  return c;
}

// ∫ ds/E between the inner faces of the two end columns.
double inner_compliance() {
  double c = 0.0;
  for (int j = 1; j < NX - 1; ++j)
    c += H / segment_E(j);
  return c;
}

class HarmonicBar : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(HarmonicBar, RigidEndsInterpolateLinearlyInComplianceFromTheirFaces) {
  const auto [ny, nz] = GetParam();
  const auto material = testing::bar(NX, ny, nz, H, segment_E, segment_label);
  const std::vector<placement::Frame> frames = {testing::column_frame(material, 0),
                                                testing::column_frame(material, NX - 1)};
  const auto owners = shape_functions::rigid_region_owners(material.grid, frames);
  const Eigen::MatrixXd W = shape_functions::harmonic_weight_fields(material, frames, owners);
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v) {
    const int i = material.grid.coords(v).x();
    const double right = i == 0 ? 0.0 : (i == NX - 1 ? 1.0 : compliance_from_face(i) / inner_compliance());
    EXPECT_NEAR(W(v, 1), right, 1e-12) << "column " << i;
    EXPECT_NEAR(W(v, 0), 1.0 - right, 1e-12) << "column " << i;
  }
}

TEST_P(HarmonicBar, DeformableEndsInterpolateLinearlyInComplianceBetweenCentres) {
  const auto [ny, nz] = GetParam();
  const auto material = testing::bar(NX, ny, nz, H, segment_E, segment_label);
  const std::vector<placement::Frame> frames = {testing::column_frame(material, 0),
                                                testing::column_frame(material, NX - 1)};
  const Eigen::MatrixXd W = shape_functions::harmonic_weight_fields(material, frames);
  const double total = compliance_between_centres(NX - 1);
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v) {
    const int i = material.grid.coords(v).x();
    EXPECT_NEAR(W(v, 1), compliance_between_centres(i) / total, 1e-12) << "column " << i;
  }
}

TEST_P(HarmonicBar, StageGivesTheExactWeightsAndSlopes) {
  const auto [ny, nz] = GetParam();
  const auto material = testing::bar(NX, ny, nz, H, segment_E, segment_label);
  const std::vector<placement::Frame> frames = {testing::column_frame(material, 0),
                                                testing::column_frame(material, NX - 1)};
  shape_functions::ShapeFunctionOptions options;
  options.kind = shape_functions::ShapeFunctionKind::HARMONIC;
  const auto sf = shape_functions::build_shape_functions(material, frames, options);
  EXPECT_EQ(sf.kind, shape_functions::ShapeFunctionKind::HARMONIC);
  ASSERT_EQ(sf.rigid_owner.size(), static_cast<std::size_t>(material.grid.voxel_count()));
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v) {
    const int i = material.grid.coords(v).x();
    if (i == 0 || i == NX - 1)
      continue;
    EXPECT_NEAR(sf.weight_of(v, 1), compliance_from_face(i) / inner_compliance(), 1e-12);
    // Inside a segment w is linear in x with slope (1/E)/C'' (the fit uses the same segment's voxels only).
    const int s = sf.find(v, 1);
    ASSERT_GE(s, 0);
    const double slope = (1.0 / segment_E(i)) / inner_compliance();
    EXPECT_NEAR(sf.gradients[sf.slot(v, s)].x(), slope, 1e-9 * slope) << "column " << i;
    EXPECT_NEAR(sf.gradients[sf.slot(v, s)].y(), 0.0, 1e-9 * slope);
  }
}

INSTANTIATE_TEST_SUITE_P(Sections, HarmonicBar,
                         ::testing::Values(std::make_pair(1, 1), std::make_pair(3, 2), std::make_pair(4, 4)));

TEST(HarmonicWeights, PartitionOfUnityAndMaximumPrincipleBeforeTruncation) {
  for (std::uint64_t seed : {1U, 7U, 23U}) {
    const auto scene = testing::random_scene(seed, 14, 9);
    const Eigen::MatrixXd W = shape_functions::harmonic_weight_fields(scene.material, scene.frames);
    for (std::int64_t v = 0; v < scene.material.grid.voxel_count(); ++v) {
      if (!scene.material.inside[static_cast<std::size_t>(v)]) {
        EXPECT_EQ(W.row(v).cwiseAbs().maxCoeff(), 0.0);
        continue;
      }
      EXPECT_NEAR(W.row(v).sum(), 1.0, 1e-10) << "seed " << seed << " voxel " << v;
      EXPECT_GE(W.row(v).minCoeff(), -1e-12);
      EXPECT_LE(W.row(v).maxCoeff(), 1.0 + 1e-12);
    }
    for (std::size_t i = 0; i < scene.frames.size(); ++i)
      for (const std::int64_t v : scene.frames[i].seed_voxels)
        for (std::size_t j = 0; j < scene.frames.size(); ++j)
          EXPECT_EQ(W(v, static_cast<Eigen::Index>(j)), i == j ? 1.0 : 0.0);
  }
}

TEST(HarmonicWeights, TruncatedStageKeepsPartitionOfUnityAndInterpolates) {
  const auto scene = testing::random_scene(5, 14, 9);
  shape_functions::ShapeFunctionOptions options;
  options.kind = shape_functions::ShapeFunctionKind::HARMONIC;
  options.influences = 3;
  options.hessians = true;
  const auto sf = shape_functions::build_shape_functions(scene.material, scene.frames, options);
  const Eigen::MatrixXd W = shape_functions::harmonic_weight_fields(scene.material, scene.frames);
  for (std::int64_t v = 0; v < sf.grid.voxel_count(); ++v) {
    if (!scene.material.inside[static_cast<std::size_t>(v)])
      continue;
    const int count = sf.count(v);
    ASSERT_GE(count, 1);
    double sum = 0.0;
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    for (int s = 0; s < count; ++s) {
      sum += sf.weights[sf.slot(v, s)];
      gradient += sf.gradients[sf.slot(v, s)];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_LT(gradient.norm(), 1e-9);
    // The kept frames are the largest ones of the untruncated fields.
    Eigen::VectorXd row = W.row(v);
    std::sort(row.data(), row.data() + row.size(), std::greater<>());
    EXPECT_GE(W(v, sf.frames[sf.slot(v, count - 1)]), row[count - 1] - 1e-12);
  }
  for (std::size_t i = 0; i < scene.frames.size(); ++i)
    for (const std::int64_t v : scene.frames[i].seed_voxels) {
      EXPECT_EQ(sf.count(v), 1);
      EXPECT_EQ(sf.weight_of(v, static_cast<std::int32_t>(i)), 1.0);
    }
}

// A homogeneous block whose grid and frame sources are mirrored onto themselves by x → (nx − 1 − x): frames 0 and 1
// swap, frame 2 lies on the mirror plane.
TEST(HarmonicWeights, MirrorSymmetricSourcesGiveMirroredWeights) {
  const int nx = 11, ny = 6, nz = 5;
  auto material = testing::bar(
      nx, ny, nz, 0.02, [](int) { return 3e5; }, [](int) { return 0; });
  const geometry::VoxelGrid& g = material.grid;
  // Carve a notch symmetric in x to make the domain non-trivial.
  for (std::int64_t v = 0; v < g.voxel_count(); ++v) {
    const Eigen::Vector3i c = g.coords(v);
    if (std::abs(c.x() - nx / 2) <= 1 && c.y() >= 4 && c.z() <= 2)
      material.inside[static_cast<std::size_t>(v)] = 0;
  }
  placement::Frame region = testing::column_frame(material, 0);
  placement::Frame mirrored = testing::column_frame(material, nx - 1);
  const std::vector<placement::Frame> frames = {region, mirrored,
                                                testing::voxel_frame(material, g.index({nx / 2, 1, 3}))};
  auto mirror = [&](std::int64_t v) {
    const Eigen::Vector3i c = g.coords(v);
    return g.index({nx - 1 - c.x(), c.y(), c.z()});
  };
  for (const bool rigid : {true, false}) {
    const auto owners = rigid ? shape_functions::rigid_region_owners(g, frames) : std::vector<std::int32_t>{};
    const Eigen::MatrixXd W = shape_functions::harmonic_weight_fields(material, frames, owners);
    for (std::int64_t v = 0; v < g.voxel_count(); ++v) {
      EXPECT_NEAR(W(v, 0), W(mirror(v), 1), 1e-12);
      EXPECT_NEAR(W(v, 2), W(mirror(v), 2), 1e-12);
    }
  }
}

// A stiff slab across a bar between two rigid end columns: the flux q = −E ∂w/∂x is the same in every column, so the
// slope inside the slab is E_soft/E_stiff times the slope outside. Across a face between soft voxels the drop is
// q h/E_soft; between stiff ones, q h/E_stiff.
TEST(HarmonicWeights, StiffSlabCarriesTheSoftSlopeTimesTheStiffnessRatio) {
  for (const double ratio : {10.0, 1e3}) {
    const double e_soft = 2e4;
    const auto material = testing::bar(
        30, 3, 3, H, [&](int i) { return i >= 12 && i < 18 ? ratio * e_soft : e_soft; },
        [](int i) { return i >= 12 && i < 18 ? 1 : 0; });
    const std::vector<placement::Frame> frames = {testing::column_frame(material, 0),
                                                  testing::column_frame(material, 29)};
    const Eigen::MatrixXd W = shape_functions::harmonic_weight_fields(
        material, frames, shape_functions::rigid_region_owners(material.grid, frames));
    const geometry::VoxelGrid& g = material.grid;
    const double soft = W(g.index({6, 1, 1}), 1) - W(g.index({5, 1, 1}), 1);
    const double stiff = W(g.index({15, 2, 0}), 1) - W(g.index({14, 2, 0}), 1);
    EXPECT_NEAR(stiff / soft, 1.0 / ratio, 1e-9 / ratio);
  }
}

// A stiff ball (E ratio r) in a soft block between two rigid end faces. For a sphere of conductivity σ_i in a
// matrix σ_m under a uniform far gradient G, the field inside is uniform, G_in = 3σ_m/(σ_i + 2σ_m) G (the
// Clausius-Mossotti / Maxwell solution): the ball carries nearly constant weights, its slope smaller than the slab's
// 1/r bound by the factor 3r/(r + 2) since the flux bends around it. The voxelised ball and the finite block
// (insulating sides 2.5 radii from it) move the factor by some ten per cent; the homogeneous block gives G.
TEST(HarmonicWeights, StiffBallSlopeFollowsTheMaxwellFactor) {
  const int nx = 41, n = 21;
  const double ratio = 100.0, e_soft = 1e4, radius = 4.5;
  auto build = [&](bool ball) {
    geometry::VoxelGrid grid;
    grid.dims = {nx, n, n};
    grid.spacing = Eigen::Vector3d::Constant(H);
    auto m = material::MaterialImage::empty(grid);
    for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
      const Eigen::Vector3d d = (grid.coords(v) - Eigen::Vector3i(nx / 2, n / 2, n / 2)).cast<double>();
      const bool in_ball = ball && d.norm() < radius;
      const auto u = static_cast<std::size_t>(v);
      m.inside[u] = 1;
      m.youngs_modulus[u] = in_ball ? ratio * e_soft : e_soft;
      m.poisson_ratio[u] = 0.3;
      m.density[u] = 1000.0;
      m.label[u] = in_ball ? 1 : 0;
    }
    return m;
  };
  auto slope_at_centre = [&](const material::MaterialImage& m) {
    const std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, nx - 1)};
    const Eigen::MatrixXd W =
        shape_functions::harmonic_weight_fields(m, frames, shape_functions::rigid_region_owners(m.grid, frames));
    const geometry::VoxelGrid& g = m.grid;
    return (W(g.index({nx / 2 + 2, n / 2, n / 2}), 1) - W(g.index({nx / 2 - 2, n / 2, n / 2}), 1)) / (4.0 * H);
  };
  const double far = slope_at_centre(build(false));
  EXPECT_NEAR(far, 1.0 / ((nx - 2) * H), 1e-9 * far); // homogeneous: linear between the inner faces
  const double inside = slope_at_centre(build(true));
  const double maxwell = 3.0 / (ratio + 2.0);
  EXPECT_GT(inside / far, 0.75 * maxwell);
  EXPECT_LT(inside / far, 1.33 * maxwell);
}

TEST(HarmonicWeights, OneFrameHasWeightOneEverywhere) {
  const auto scene = testing::random_scene(3, 12, 1);
  shape_functions::ShapeFunctionOptions options;
  options.kind = shape_functions::ShapeFunctionKind::HARMONIC;
  options.hessians = true;
  const auto sf = shape_functions::build_shape_functions(scene.material, scene.frames, options);
  for (std::int64_t v = 0; v < sf.grid.voxel_count(); ++v) {
    if (!scene.material.inside[static_cast<std::size_t>(v)])
      continue;
    ASSERT_EQ(sf.count(v), 1);
    EXPECT_EQ(sf.weight_of(v, 0), 1.0);
    EXPECT_EQ(sf.gradients[sf.slot(v, 0)].norm(), 0.0);
    EXPECT_EQ(sf.hessians[sf.slot(v, 0)].norm(), 0.0);
  }
}

TEST(HarmonicWeights, BadSourcesAreInputErrors) {
  const auto scene = testing::random_scene(11, 14, 4);
  const material::MaterialImage& m = scene.material;
  std::int64_t outside = -1;
  for (std::int64_t v = 0; v < m.grid.voxel_count() && outside < 0; ++v)
    if (!m.inside[static_cast<std::size_t>(v)])
      outside = v;
  ASSERT_GE(outside, 0);
  auto expect_error = [&](std::vector<placement::Frame> frames, const std::string& needle) {
    try {
      (void)shape_functions::harmonic_weight_fields(m, frames);
      ADD_FAILURE() << "no error for '" << needle << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  {
    auto frames = scene.frames;
    frames[2].name = "lost";
    frames[2].seed_voxels.push_back(outside);
    expect_error(frames, "frame 2 'lost' has its source voxel");
  }
  {
    auto frames = scene.frames;
    frames[3].seed_voxels.push_back(frames[1].seed_voxels[0]);
    expect_error(frames, "is a source of both frame 1 and frame 3");
  }
  {
    auto frames = scene.frames;
    frames[0].seed_voxels.clear();
    expect_error(frames, "frame 0 has no seed voxel");
  }
  {
    // A second block of material, separated from the first by an empty layer, with no frame in it.
    auto material = testing::bar(
        9, 2, 2, H, [](int) { return 1e5; }, [](int) { return 0; });
    for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v)
      if (material.grid.coords(v).x() == 4)
        material.inside[static_cast<std::size_t>(v)] = 0;
    const std::vector<placement::Frame> frames = {testing::column_frame(material, 0)};
    EXPECT_THROW((void)shape_functions::harmonic_weight_fields(material, frames), InputError);
    shape_functions::ShapeFunctionOptions options;
    options.kind = shape_functions::ShapeFunctionKind::HARMONIC;
    try {
      (void)shape_functions::build_shape_functions(material, frames, options);
      ADD_FAILURE() << "no error for a part without a frame";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("not connected to any frame"), std::string::npos) << e.what();
    }
  }
}

// The validation bar with harmonic weights: the two grips are rigid sources, so the weights are linear in compliance
// between the grip faces and the frame model is exact (the suite's bar_1d tolerance, 1e-6).
TEST(HarmonicWeights, ValidationBarIsExact) {
  const auto out = testing::fresh_temp_dir();
  const auto r =
      testing::run_cli("-q validate " + (testing::source_dir() / "validation/scenes/bar_1d.json").string() + " -o " +
                       out.string() + " --set shape_functions.type=harmonic --set elasticity.relaxation=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json run = testing::read_json(out / "validation.json").at("runs")[0];
  EXPECT_LT(run.at("l2_error").get<double>(), 1e-6);
  const double analytic = 0.01 / (0.02 * 0.02) * (0.2 / 1e5 + 0.2 / 1e7 + 0.2 / 1e6);
  const double tip = run.at("probes").at("tip").at("frames")[0].get<double>();
  EXPECT_NEAR(tip, analytic, 1e-6 * analytic);
}

TEST(HarmonicWeights, SceneTypeIsParsedAndBadTypesNamed) {
  const auto out = testing::fresh_temp_dir();
  const auto r = testing::run_cli("validate " + (testing::source_dir() / "validation/scenes/bar_1d.json").string() +
                                  " -o " + out.string() + " --set shape_functions.type=harmonics");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("harmonic"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/shape_functions/type"), std::string::npos) << r.output;
}

} // namespace
} // namespace framesim

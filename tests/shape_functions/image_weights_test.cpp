// Shape functions read from volume images (image_weights.hpp): computed Voronoi weights written out and read back
// reproduce the model (weights and fitted gradients), the partition-of-unity tolerance, the top-k truncation with
// and without normalisation, and every error path naming the key, the file and the voxel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/io/metaimage.hpp"
#include "framesim/io/nrrd.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/shape_functions/image_weights.hpp"
#include "shape_functions/shape_test_scenes.hpp"
#include "support/paths.hpp"

namespace framesim::shape_functions {
namespace {

#define EXPECT_HAS(message, part) EXPECT_NE(std::string(message).find(part), std::string::npos) << (message)

/// The number in `message` right after `key`.
double number_after(const std::string& message, const std::string& key) {
  const std::size_t at = message.find(key);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no '" << key << "' in: " << message;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return std::stod(message.substr(at + key.size()));
}

/// Frame i's weight on every voxel of `sf` (0 where it has no influence).
std::vector<double> weight_volume(const ShapeFunctions& sf, std::int32_t frame) {
  std::vector<double> w(static_cast<std::size_t>(sf.grid.voxel_count()), 0.0);
  for (std::int64_t v = 0; v < sf.grid.voxel_count(); ++v)
    w[static_cast<std::size_t>(v)] = sf.weight_of(v, frame);
  return w;
}

/// Writes each frame's weight volume of `sf` into `dir`, NRRD for even frames and MetaImage (.mha) for odd ones.
ImageWeightOptions write_weights(const ShapeFunctions& sf, const std::filesystem::path& dir) {
  ImageWeightOptions image;
  image.where = "scene.json: /shape_functions/weights";
  for (std::int32_t i = 0; i < sf.frame_count(); ++i) {
    const auto path = dir / fmt::format("w{}.{}", i, i % 2 == 0 ? "nrrd" : "mha");
    if (i % 2 == 0)
      io::write_scalar_nrrd(sf.grid, weight_volume(sf, i), path);
    else
      io::write_metaimage(sf.grid, weight_volume(sf, i), path);
    image.volumes.push_back({path, fmt::format("{}/{}", image.where, i)});
  }
  return image;
}

/// Expects `b` to hold the same frames, weights and gradients as `a` on every voxel, to `tolerance`.
void expect_same(const ShapeFunctions& a, const ShapeFunctions& b, double tolerance) {
  ASSERT_EQ(a.grid.voxel_count(), b.grid.voxel_count());
  EXPECT_EQ(a.rigid_owner, b.rigid_owner);
  EXPECT_EQ(b.kind, ShapeFunctionKind::IMAGE);
  double worst_w = 0.0, worst_g = 0.0;
  for (std::int64_t v = 0; v < a.grid.voxel_count(); ++v) {
    ASSERT_EQ(a.count(v), b.count(v)) << "voxel " << v;
    for (int s = 0; s < a.count(v); ++s) {
      const std::size_t i = a.slot(v, s);
      const int t = b.find(v, a.frames[i]);
      ASSERT_GE(t, 0) << "voxel " << v << " frame " << a.frames[i];
      worst_w = std::max(worst_w, std::abs(a.weights[i] - b.weights[b.slot(v, t)]));
      worst_g = std::max(worst_g, (a.gradients[i] - b.gradients[b.slot(v, t)]).norm());
    }
  }
  EXPECT_LE(worst_w, tolerance);
  EXPECT_LE(worst_g, tolerance);
}

struct Case {
  material::MaterialImage material;
  std::vector<placement::Frame> frames;
  double region_transition = 2.0;
};

Case random_case() {
  testing::RandomScene s = testing::random_scene(7, 10, 5);
  return {std::move(s.material), std::move(s.frames)};
}

// A heterogeneous bar with a rigid end column (a region frame, with the region transition) and point frames.
Case bar_case() {
  Case c;
  c.material = testing::bar(
      16, 3, 2, 0.01, [](int i) { return i < 8 ? 1e5 : 1e6; }, [](int i) { return i < 8 ? 0 : 1; });
  c.frames = {testing::column_frame(c.material, 0), testing::voxel_frame(c.material, c.material.grid.index({7, 1, 0})),
              testing::voxel_frame(c.material, c.material.grid.index({15, 2, 1}))};
  c.frames[0].name = "clamp";
  c.region_transition = 0.0; // the plain Voronoi weights; the transition is covered end to end in the scene tests
  return c;
}

TEST(ImageWeights, VoronoiWeightsReadBackReproduceTheModel) {
  for (Case c : {random_case(), bar_case()}) {
    const auto dir = testing::fresh_temp_dir();
    ShapeFunctionOptions options;
    options.region_transition = c.region_transition;
    const ShapeFunctions voronoi = build_shape_functions(c.material, c.frames, options);
    ASSERT_FALSE(voronoi.rigid_owner.empty() && c.region_transition == 0.0);
    options.kind = ShapeFunctionKind::IMAGE;
    options.image = write_weights(voronoi, dir);
    distance::DistanceField cells;
    const ShapeFunctions image = build_shape_functions(c.material, c.frames, options, &cells);
    expect_same(voronoi, image, 1e-12);
    EXPECT_EQ(image.frame_positions, voronoi.frame_positions);
    // The cells are the frames' Voronoi cells in the shape-function metric, as for the computed weights.
    for (std::size_t f = 0; f < c.frames.size(); ++f)
      for (std::int64_t v : c.frames[f].seed_voxels)
        EXPECT_EQ(cells.label[static_cast<std::size_t>(v)], static_cast<std::int32_t>(f));
  }
}

TEST(ImageWeights, OneNrrdWithAComponentPerFrameReadsAsTheList) {
  Case c = random_case();
  const auto dir = testing::fresh_temp_dir();
  ShapeFunctionOptions options;
  const ShapeFunctions voronoi = build_shape_functions(c.material, c.frames, options);
  options.kind = ShapeFunctionKind::IMAGE;
  options.image = write_weights(voronoi, dir);
  const ShapeFunctions from_list = build_shape_functions(c.material, c.frames, options);

  io::ComponentImage all;
  all.grid = voronoi.grid;
  all.components = static_cast<unsigned>(c.frames.size());
  for (std::int64_t v = 0; v < all.grid.voxel_count(); ++v)
    for (std::int32_t i = 0; i < voronoi.frame_count(); ++i)
      all.values.push_back(voronoi.weight_of(v, i));
  io::write_component_nrrd(all, "w0,w1,w2,w3,w4", dir / "all.nrrd");
  options.image.volumes = {{dir / "all.nrrd", "scene.json: /shape_functions/weights"}};
  options.image.channels = true;
  const ShapeFunctions from_one = build_shape_functions(c.material, c.frames, options);
  EXPECT_EQ(from_one.frames, from_list.frames);
  EXPECT_EQ(from_one.weights, from_list.weights);
  EXPECT_EQ(from_one.gradients, from_list.gradients);

  // A file with another number of components than frames.
  c.frames.pop_back();
  try {
    (void)build_shape_functions(c.material, c.frames, options);
    ADD_FAILURE() << "5 components accepted for 4 frames";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "scene.json: /shape_functions/weights");
    EXPECT_HAS(e.what(), "all.nrrd");
    EXPECT_HAS(e.what(), "the first of size 4");
    EXPECT_HAS(e.what(), "the first of size 5");
  }
}

// A 6 × 3 × 2 block of 1 cm voxels and three point frames f0, f1, f2, with weights written to NRRD files.
struct Block {
  material::MaterialImage material = testing::bar(
      6, 3, 2, 0.01, [](int) { return 1e5; }, [](int) { return 0; });
  std::vector<placement::Frame> frames = {testing::voxel_frame(material, 0),
                                          testing::voxel_frame(material, material.grid.index({5, 2, 1})),
                                          testing::voxel_frame(material, material.grid.index({3, 1, 0}))};
  std::filesystem::path dir = testing::fresh_temp_dir();

  Block() {
    for (std::size_t i = 0; i < frames.size(); ++i)
      frames[i].name = fmt::format("f{}", i);
  }
  /// t in [0, 1] along x at the voxel centres.
  [[nodiscard]] double t(std::int64_t v) const { return material.grid.coords(v).x() / 5.0; }
  /// Frame weights 0.7(1 − t), 0.7 t, 0.3, all times `scale`.
  [[nodiscard]] std::vector<std::vector<double>> weights(double scale = 1.0) const {
    std::vector<std::vector<double>> w(3, std::vector<double>(static_cast<std::size_t>(material.grid.voxel_count())));
    for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v) {
      const auto u = static_cast<std::size_t>(v);
      w[0][u] = scale * 0.7 * (1.0 - t(v));
      w[1][u] = scale * 0.7 * t(v);
      w[2][u] = scale * 0.3;
    }
    return w;
  }
  [[nodiscard]] ShapeFunctionOptions options(const std::vector<std::vector<double>>& w) const {
    ShapeFunctionOptions o;
    o.kind = ShapeFunctionKind::IMAGE;
    o.image.where = "scene.json: /shape_functions/weights";
    for (std::size_t i = 0; i < w.size(); ++i) {
      const auto path = dir / fmt::format("w{}.nrrd", i);
      io::write_scalar_nrrd(material.grid, w[i], path);
      o.image.volumes.push_back({path, fmt::format("scene.json: /shape_functions/weights/{}", i)});
    }
    return o;
  }
  [[nodiscard]] std::string error(const ShapeFunctionOptions& o) const {
    try {
      (void)build_shape_functions(material, frames, o);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "accepted";
    return {};
  }
};

TEST(ImageWeights, PartitionOfUnityIsCheckedBeforeNormalisingWithinTheTolerance) {
  const Block b;
  ShapeFunctionOptions o = b.options(b.weights(1.0 + 2e-6));
  o.image.partition_tolerance = 1e-6;
  const std::string message = b.error(o);
  EXPECT_HAS(message, "scene.json: /shape_functions/weights: the weights sum to ");
  EXPECT_NEAR(number_after(message, "sum to "), 1.0 + 2e-6, 1e-12);
  EXPECT_HAS(message, "voxel (0, 0, 0) at (0.005, 0.005, 0.005) m"); // the first inside voxel
  EXPECT_HAS(message, "partition_tolerance = 1e-06");
  EXPECT_HAS(message, "w0.nrrd");
  o.image.partition_tolerance = 1e-5;
  const ShapeFunctions sf = build_shape_functions(b.material, b.frames, o);
  for (std::int64_t v = 0; v < sf.grid.voxel_count(); ++v) {
    // Normalised: the given weights over their sum 1 + 2e-6.
    EXPECT_NEAR(sf.weight_of(v, 1), 0.7 * b.t(v), 1e-15);
    EXPECT_NEAR(sf.weight_of(v, 2), 0.3, 1e-15);
    double sum = 0.0;
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    for (int s = 0; s < sf.count(v); ++s) {
      sum += sf.weights[sf.slot(v, s)];
      gradient += sf.gradients[sf.slot(v, s)];
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
    EXPECT_LT(gradient.norm(), 1e-12);
    // The fit of a weight linear in x is exact: ∂w1/∂x = 0.7 / (5 voxels of 1 cm).
    // Away from the ends, where frame 0 or 1 drops out and Σ∇w = 0 is restored over the listed frames.
    const int x = b.material.grid.coords(v).x();
    if (x >= 1 && x <= 4) {
      EXPECT_NEAR(sf.gradients[sf.slot(v, sf.find(v, 1))].x(), 0.7 / 0.05, 1e-9);
      EXPECT_NEAR(sf.gradients[sf.slot(v, sf.find(v, 0))].x(), -0.7 / 0.05, 1e-9);
      EXPECT_LT(sf.gradients[sf.slot(v, sf.find(v, 2))].norm(), 1e-9);
    }
  }
}

TEST(ImageWeights, TopKKeepsTheLargestAndNormalisesThemUnlessAskedNot) {
  const Block b;
  ShapeFunctionOptions o = b.options(b.weights());
  o.influences = 2;
  const ShapeFunctions normalised = build_shape_functions(b.material, b.frames, o);
  o.image.normalize = false;
  const ShapeFunctions raw = build_shape_functions(b.material, b.frames, o);
  const auto w = b.weights();
  for (std::int64_t v = 0; v < b.material.grid.voxel_count(); ++v) {
    const auto u = static_cast<std::size_t>(v);
    // The smallest of the three given weights falls off (ties to the lower frame index).
    std::vector<std::pair<double, int>> given = {{w[0][u], 0}, {w[1][u], 1}, {w[2][u], 2}};
    std::sort(given.begin(), given.end(),
              [](auto a, auto c) { return a.first > c.first || (a.first == c.first && a.second < c.second); });
    std::vector<std::pair<double, int>> kept;
    for (const auto& g : given)
      if (g.first > 0.0 && kept.size() < 2)
        kept.push_back(g);
    ASSERT_EQ(raw.count(v), static_cast<int>(kept.size()));
    double kept_sum = 0.0;
    for (const auto& [weight, frame] : kept)
      kept_sum += weight;
    for (const auto& [weight, frame] : kept) {
      EXPECT_EQ(raw.weight_of(v, frame), weight);
      EXPECT_NEAR(normalised.weight_of(v, frame), weight / kept_sum, 1e-15);
    }
  }
}

TEST(ImageWeights, BadValuesNameTheKeyTheFileAndTheVoxel) {
  const Block b;
  const std::int64_t v = b.material.grid.index({2, 1, 0}); // centre (0.025, 0.015, 0.005) m
  for (const double bad : {-0.25, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    auto w = b.weights();
    w[1][static_cast<std::size_t>(v)] = bad;
    const std::string message = b.error(b.options(w));
    EXPECT_HAS(message, "scene.json: /shape_functions/weights/1: " + (b.dir / "w1.nrrd").string());
    EXPECT_HAS(message, "of frame 1 ('f1') at voxel (2, 1, 0) at (0.025, 0.015, 0.005) m");
    EXPECT_HAS(message, "must be finite and >= 0");
  }
  // A sum outside the tolerance at one voxel only: that voxel is named, with the frames' files.
  auto w = b.weights();
  w[2][static_cast<std::size_t>(v)] = 0.31;
  const std::string sum = b.error(b.options(w));
  EXPECT_HAS(sum, "scene.json: /shape_functions/weights: the weights sum to ");
  EXPECT_NEAR(number_after(sum, "sum to "), 1.01, 1e-12);
  EXPECT_HAS(sum, "at voxel (2, 1, 0) at (0.025, 0.015, 0.005) m");
  EXPECT_HAS(sum, "frame 0 (scene.json: /shape_functions/weights/0: " + (b.dir / "w0.nrrd").string());
  EXPECT_HAS(sum, "w2.nrrd) 0.31");
  // Outside voxels are not read: a NaN there is ignored.
  Block hollow;
  hollow.material.inside[static_cast<std::size_t>(v)] = 0;
  auto h = hollow.weights();
  h[0][static_cast<std::size_t>(v)] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW((void)build_shape_functions(hollow.material, hollow.frames, hollow.options(h)));
}

TEST(ImageWeights, AFrameWithoutWeightAndAWrongNumberOfVolumesAreErrors) {
  const Block b;
  auto w = b.weights();
  for (std::size_t u = 0; u < w[0].size(); ++u) {
    w[1][u] += w[0][u];
    w[0][u] = 0.0;
  }
  const std::string zero = b.error(b.options(w));
  EXPECT_HAS(zero, "scene.json: /shape_functions/weights/0: " + (b.dir / "w0.nrrd").string());
  EXPECT_HAS(zero, "frame 0 ('f0') has weight 0 on every inside voxel");

  ShapeFunctionOptions more = b.options(b.weights());
  more.image.volumes.push_back(more.image.volumes[0]);
  EXPECT_HAS(b.error(more),
             "scene.json: /shape_functions/weights: 4 weight volumes for 3 frames (0 user, 3 automatic)");
  ShapeFunctionOptions fewer = b.options(b.weights());
  fewer.image.volumes.pop_back();
  EXPECT_HAS(b.error(fewer), "scene.json: /shape_functions/weights: 2 weight volumes for 3 frames");
}

TEST(ImageWeights, VolumesOffTheObjectsGridAreErrors) {
  const Block b;
  const auto w = b.weights();
  ShapeFunctionOptions o = b.options(w);
  const std::string where = "scene.json: /shape_functions/weights/2: " + (b.dir / "w2.nrrd").string();
  const auto with_grid = [&](const geometry::VoxelGrid& grid, const std::vector<double>& values) {
    io::write_scalar_nrrd(grid, values, b.dir / "w2.nrrd");
    return b.error(o);
  };
  geometry::VoxelGrid grid = b.material.grid;
  grid.dims.x() = 3;
  const std::string dims = with_grid(grid, std::vector<double>(static_cast<std::size_t>(grid.voxel_count()), 0.3));
  EXPECT_HAS(dims, where + ": grid mismatch: the volume has 3 x 3 x 2 voxels, the object's grid 6 x 3 x 2");
  grid = b.material.grid;
  grid.spacing.y() *= 1.0 + 1e-6;
  EXPECT_HAS(with_grid(grid, w[2]), where + ": grid mismatch: the volume's spacing is [0.01, 0.01000001");
  grid = b.material.grid;
  grid.origin.z() = 1e-7;
  const std::string origin = with_grid(grid, w[2]);
  EXPECT_HAS(origin, where + ": grid mismatch: the volume's origin is [0, 0, ");
  EXPECT_NEAR(number_after(origin, "origin is [0, 0, "), 1e-7, 1e-20);
  EXPECT_HAS(origin, "the object's grid [0, 0, 0] m");
  // Within the relative 1e-9 (of the spacing, for an origin at 0): accepted.
  grid.origin.z() = 1e-12;
  grid.spacing.x() *= 1.0 + 1e-11;
  io::write_scalar_nrrd(grid, w[2], b.dir / "w2.nrrd");
  EXPECT_NO_THROW((void)build_shape_functions(b.material, b.frames, o));
  // An unknown extension.
  o.image.volumes[1].path = b.dir / "w1.png";
  const std::string extension = b.error(o);
  EXPECT_HAS(extension, "scene.json: /shape_functions/weights/1: " + (b.dir / "w1.png").string());
  EXPECT_HAS(extension, "unknown image format '.png'");
}

TEST(ImageWeights, ARigidRegionMustHaveWeightOneForItsFrame) {
  Block b;
  b.frames[0] = testing::column_frame(b.material, 0);
  b.frames[0].name = "clamp";
  auto w = b.weights(); // w0 = 0.7 on column 0: below 1
  const std::string message = b.error(b.options(w));
  EXPECT_HAS(message, "scene.json: /shape_functions/weights/0: " + (b.dir / "w0.nrrd").string());
  EXPECT_HAS(message, "weight 0.69999999999999996 of frame 0 ('clamp') at voxel (0, 0, 0) at (0.005, 0.005, 0.005) m");
  EXPECT_HAS(message, "rigid region");
  for (std::int64_t v : b.frames[0].seed_voxels) {
    w[0][static_cast<std::size_t>(v)] = 1.0;
    w[1][static_cast<std::size_t>(v)] = 0.0;
    w[2][static_cast<std::size_t>(v)] = 0.0;
  }
  const ShapeFunctions sf = build_shape_functions(b.material, b.frames, b.options(w));
  for (std::int64_t v : b.frames[0].seed_voxels) {
    EXPECT_EQ(sf.rigid_owner_of(v), 0);
    ASSERT_EQ(sf.count(v), 1);
    EXPECT_EQ(sf.weight_of(v, 0), 1.0);
    EXPECT_TRUE(sf.gradients[sf.slot(v, 0)].isZero(0.0));
  }
}

} // namespace
} // namespace framesim::shape_functions

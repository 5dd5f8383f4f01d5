// "shape_functions": {"type": "image"}: the keys, paths relative to the scene file, the frame-count rule and its
// errors; end to end, the weights of a computed Voronoi model written out and read back give the same shape
// functions and the same static solution, and `framesim weights` reports a bad weight with the key, file and voxel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "apps/cli_runner.hpp"
#include "framesim/io/nrrd.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/simulation/simulation.hpp"
#include "scenefile/scene_test_util.hpp"
#include "support/paths.hpp"

namespace framesim::scenefile {
namespace {

using shape_functions::ShapeFunctionKind;
using testing::minimal_scene;
using testing::scene_error;

nlohmann::json image_scene(const nlohmann::json& weights) {
  nlohmann::json doc = minimal_scene();
  doc["frames"] = nlohmann::json::parse(R"({"count": 2, "user": [{"name": "tip", "point": [0.95, 0.25, 0.25]}]})");
  doc["shape_functions"] = {{"type", "image"}, {"weights", weights}};
  return doc;
}

TEST(ImageWeightsScene, ReadsTheKeysWithPathsRelativeToTheSceneFile) {
  nlohmann::json doc = image_scene({"w/tip.nrrd", "auto0.mha", "/abs/auto1.nhdr"});
  const Scene scene = parse_scene(doc.dump(), "/data/scenes/s.json");
  const auto& image = scene.shape_functions.image;
  EXPECT_EQ(scene.shape_functions.kind, ShapeFunctionKind::IMAGE);
  ASSERT_EQ(image.volumes.size(), 3u);
  EXPECT_EQ(image.volumes[0].path.string(), "/data/scenes/w/tip.nrrd");
  EXPECT_EQ(image.volumes[1].path.string(), "/data/scenes/auto0.mha");
  EXPECT_EQ(image.volumes[2].path.string(), "/abs/auto1.nhdr");
  EXPECT_EQ(image.volumes[1].where, "/data/scenes/s.json: /shape_functions/weights/1");
  EXPECT_EQ(image.where, "/data/scenes/s.json: /shape_functions/weights");
  EXPECT_FALSE(image.channels);
  EXPECT_EQ(image.partition_tolerance, 1e-6);
  EXPECT_TRUE(image.normalize);
  EXPECT_EQ(scene.shape_functions.influences, 4);

  doc["shape_functions"]["partition_tolerance"] = 1e-3;
  doc["shape_functions"]["normalize"] = false;
  doc["shape_functions"]["influences"] = 2;
  const Scene tuned = parse_scene(doc.dump(), "/data/scenes/s.json");
  EXPECT_EQ(tuned.shape_functions.image.partition_tolerance, 1e-3);
  EXPECT_FALSE(tuned.shape_functions.image.normalize);
  EXPECT_EQ(tuned.shape_functions.influences, 2);

  // One NRRD for all frames (a component per frame): the count is checked when the file is read.
  const Scene one = parse_scene(image_scene("all.nrrd").dump(), "/data/scenes/s.json");
  EXPECT_TRUE(one.shape_functions.image.channels);
  ASSERT_EQ(one.shape_functions.image.volumes.size(), 1u);
  EXPECT_EQ(one.shape_functions.image.volumes[0].path.string(), "/data/scenes/all.nrrd");
}

TEST(ImageWeightsScene, TheNumberOfFilesMustBeTheNumberOfFrames) {
  // 1 user + 2 automatic frames.
  const std::string fewer = scene_error(image_scene({"a.nrrd", "b.nrrd"}));
  EXPECT_HAS(fewer, "scene.json: /shape_functions/weights");
  EXPECT_HAS(fewer, "2 weights files for 3 frames (1 user");
  EXPECT_HAS(fewer, "and 2 automatic from frames/count");
  EXPECT_HAS(scene_error(image_scene({"a.nrrd", "b.nrrd", "c.nrrd", "d.nrrd"})), "4 weights files for 3 frames");
  // A clamp held by a frame adds a user frame: then 4 files are right.
  nlohmann::json clamp = image_scene({"a.nrrd", "b.nrrd", "c.nrrd", "d.nrrd"});
  clamp["boundary_conditions"] = nlohmann::json::parse(
      R"([{"type": "clamp", "name": "root", "region": {"min": [0, 0, 0], "max": [0.1, 0.5, 0.5]}}])");
  const Scene scene = parse_scene(clamp.dump(), "scene.json");
  EXPECT_EQ(scene.user_frames.size() + static_cast<std::size_t>(scene.placement.count), 4u);
}

TEST(ImageWeightsScene, BadKeysAreErrors) {
  nlohmann::json doc = image_scene({"a.nrrd", "b.nrrd", "c.nrrd"});
  doc["frames"]["placement"] = "error_insertion";
  EXPECT_HAS(scene_error(doc), "scene.json: /shape_functions: \"type\": \"image\" needs a fixed set of frames");
  doc = image_scene({"a.nrrd", "b.nrrd", "c.nrrd"});
  doc["frames"]["density"] = "strain_energy";
  EXPECT_HAS(scene_error(doc), "\"density\": \"strain_energy\" re-places or adds frames");

  doc = minimal_scene();
  doc["shape_functions"] = {{"type", "image"}};
  EXPECT_HAS(scene_error(doc), "scene.json: /shape_functions: \"type\": \"image\" needs \"weights\"");
  doc["shape_functions"] = {{"type", "voronoi"}, {"weights", {"a.nrrd"}}};
  EXPECT_HAS(scene_error(doc), "scene.json: /shape_functions/weights: goes with \"type\": \"image\"");
  doc["shape_functions"] = {{"partition_tolerance", 1e-3}};
  EXPECT_HAS(scene_error(doc), "scene.json: /shape_functions/partition_tolerance: goes with \"type\": \"image\"");

  EXPECT_HAS(scene_error(image_scene("all.mhd")), "scene.json: /shape_functions/weights = \"all.mhd\": one weights "
                                                  "file for all frames must be a NRRD");
  EXPECT_HAS(scene_error(image_scene(nlohmann::json::array())), "give one weights file per frame");
  EXPECT_HAS(scene_error(image_scene({"a.nrrd", 3, "c.nrrd"})), "scene.json: /shape_functions/weights/1");
  EXPECT_HAS(scene_error(image_scene({"a.nrrd", "", "c.nrrd"})), "a weights file must not be empty");
  doc = image_scene({"a.nrrd", "b.nrrd", "c.nrrd"});
  doc["shape_functions"]["partition_tolerance"] = 0.0;
  const std::string tolerance = scene_error(doc);
  EXPECT_HAS(tolerance, "scene.json: /shape_functions/partition_tolerance = ");
  EXPECT_HAS(tolerance, "partition_tolerance must be in (0, 1)");
}

/// A 0.2 × 0.05 × 0.05 m block of 2.5 cm voxels, clamped at x = 0, sagging under gravity; 3 automatic frames.
nlohmann::json sagging_block() {
  return nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.025, "bounds": {"min": [0, 0, 0], "max": [0.2, 0.05, 0.05]}},
    "materials": [{"name": "soft", "E": 1e5, "nu": 0.3, "rho": 1000}, {"name": "stiff", "E": 1e6, "nu": 0.3}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.2, 0.05, 0.05], "material": "soft"},
               {"type": "box", "min": [0.1, 0, 0], "max": [0.2, 0.05, 0.05], "material": "stiff"}],
    "frames": {"count": 3},
    "elasticity": {"law": "linear"},
    "boundary_conditions": [{"type": "clamp", "name": "root", "region": {"min": [0, 0, 0], "max": [0.025, 0.05, 0.05]}}],
    "loads": [{"type": "gravity", "acceleration": [0, 0, -9.81]}],
    "analysis": {"type": "static", "steps": 1}
  })");
}

/// Writes frame i's weights of `pre` to `dir`/w<i>.nrrd and returns the file names.
nlohmann::json write_weights(const model::Precomputation& pre, const std::filesystem::path& dir) {
  const auto& sf = pre.shape_functions;
  nlohmann::json names = nlohmann::json::array();
  for (std::int32_t i = 0; i < sf.frame_count(); ++i) {
    std::vector<double> w(static_cast<std::size_t>(sf.grid.voxel_count()));
    for (std::int64_t v = 0; v < sf.grid.voxel_count(); ++v)
      w[static_cast<std::size_t>(v)] = sf.weight_of(v, i);
    const std::string name = fmt::format("w{}.nrrd", i);
    io::write_scalar_nrrd(sf.grid, w, dir / name);
    names.push_back(name);
  }
  return names;
}

TEST(ImageWeightsScene, WeightsOfAComputedModelGiveTheSameStaticSolution) {
  const auto dir = testing::fresh_temp_dir();
  const nlohmann::json doc = sagging_block();
  const Scene computed_scene = parse_scene(doc.dump(), dir / "computed.json");
  const model::Precomputation computed = pipeline::precompute(computed_scene);
  ASSERT_EQ(computed.placement.frames.size(), 4u); // the clamp's frame, then 3 automatic ones
  ASSERT_FALSE(computed.shape_functions.rigid_owner.empty());

  nlohmann::json image_doc = doc;
  image_doc["shape_functions"] = {{"type", "image"}, {"weights", write_weights(computed, dir)}};
  const Scene image_scene = parse_scene(image_doc.dump(), dir / "image.json");
  const model::Precomputation image = pipeline::precompute(image_scene);

  const auto& a = computed.shape_functions;
  const auto& b = image.shape_functions;
  EXPECT_EQ(b.kind, ShapeFunctionKind::IMAGE);
  EXPECT_EQ(a.rigid_owner, b.rigid_owner);
  double worst_w = 0.0, worst_g = 0.0;
  for (std::int64_t v = 0; v < a.grid.voxel_count(); ++v) {
    ASSERT_EQ(a.count(v), b.count(v));
    for (int s = 0; s < a.count(v); ++s) {
      const int t = b.find(v, a.frames[a.slot(v, s)]);
      ASSERT_GE(t, 0);
      worst_w = std::max(worst_w, std::abs(a.weights[a.slot(v, s)] - b.weights[b.slot(v, t)]));
      worst_g = std::max(worst_g, (a.gradients[a.slot(v, s)] - b.gradients[b.slot(v, t)]).norm());
    }
  }
  EXPECT_LE(worst_w, 1e-12);
  EXPECT_LE(worst_g, 1e-12);

  simulation::Simulation sa(computed_scene, computed);
  simulation::Simulation sb(image_scene, image);
  ASSERT_TRUE(sa.step().ok());
  ASSERT_TRUE(sb.step().ok());
  ASSERT_EQ(sa.q().size(), sb.q().size());
  EXPECT_GT(sa.q().cwiseAbs().maxCoeff(), 0.0);
  const double displacement = (sa.q() - sa.model().rest_dofs()).cwiseAbs().maxCoeff();
  const double difference = (sa.q() - sb.q()).cwiseAbs().maxCoeff();
  std::cout << "largest DOF change " << displacement << ", computed against image weights " << difference << "\n";
  // 1e-12 relative to the solution's own change: the weights agree to their last bits, and the solve turns
  // those into a few thousand ulps of DOFs whose change is O(1) here.
  EXPECT_LE(difference, 1e-12 * displacement);
  // The block sagged: the frames moved.
  EXPECT_GT(displacement, 1e-6);
}

TEST(ImageWeightsScene, CliWeightsRunsAndReportsABadWeightWithKeyFileAndVoxel) {
  const auto dir = testing::fresh_temp_dir();
  const nlohmann::json doc = sagging_block();
  const model::Precomputation computed = pipeline::precompute(parse_scene(doc.dump(), dir / "computed.json"));
  nlohmann::json image_doc = doc;
  image_doc["shape_functions"] = {{"type", "image"}, {"weights", write_weights(computed, dir)}};
  const auto scene_path = testing::write_file(dir / "image.json", image_doc.dump(2));
  const testing::CliRun ok = testing::run_cli("weights " + scene_path.string() + " -o " + (dir / "out").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const nlohmann::json stats = testing::read_json(dir / "out" / "stats.json");
  EXPECT_EQ(stats["shape_functions"]["type"].get<std::string>(), "image");
  EXPECT_LT(stats["shape_functions"]["max_partition_of_unity_error"].get<double>(), 1e-12);

  // A negative weight of frame 2 at voxel (5, 1, 0), centre (0.1375, 0.0375, 0.0125) m.
  const auto& sf = computed.shape_functions;
  std::vector<double> w(static_cast<std::size_t>(sf.grid.voxel_count()));
  for (std::int64_t v = 0; v < sf.grid.voxel_count(); ++v)
    w[static_cast<std::size_t>(v)] = sf.weight_of(v, 2);
  w[static_cast<std::size_t>(sf.grid.index({5, 1, 0}))] = -0.5;
  io::write_scalar_nrrd(sf.grid, w, dir / "w2.nrrd");
  const testing::CliRun bad = testing::run_cli("weights " + scene_path.string() + " -o " + (dir / "out2").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_HAS(bad.output, scene_path.string() + ": /shape_functions/weights/2: " + (dir / "w2.nrrd").string());
  EXPECT_HAS(bad.output, "weight -0.5 of frame 2 ('auto_1') at voxel (5, 1, 0) at (0.1375, 0.0375, 0.0125) m");
}

} // namespace
} // namespace framesim::scenefile

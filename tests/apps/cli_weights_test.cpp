// The command-line tool end to end: every example runs, writes its outputs, and bad input exits non-zero with a
// message naming the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "apps/cli_runner.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

using testing::CliRun;
using testing::read_json;
using testing::run_cli;

class CliExample : public ::testing::TestWithParam<std::string> {};

TEST_P(CliExample, RunsAndWritesEveryOutput) {
  const auto scene = testing::source_dir() / "examples" / (GetParam() + ".json");
  const auto out = testing::fresh_temp_dir();
  const CliRun r = run_cli("weights " + scene.string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json stats = read_json(out / "stats.json");
  for (const auto& file : stats["files"]) {
    const auto path = out / file.get<std::string>();
    EXPECT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_GT(std::filesystem::file_size(path), 100u) << path;
  }
  for (const char* f : {"material.vti", "material.nrrd", "weights.vti", "frames.vtu", "slice_E.png",
                        "slice_voronoi.png", "slice_weight_frame0.png"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  EXPECT_GT(stats["voxels"]["inside"].get<int>(), 0);
  EXPECT_GE(stats["frames"]["total"].get<int>(), 1);
  EXPECT_LT(stats["shape_functions"]["max_partition_of_unity_error"].get<double>(), 1e-12);
  EXPECT_LE(stats["shape_functions"]["max_influences_per_voxel"].get<int>(),
            stats["shape_functions"]["influences"].get<int>());
  for (const char* stage : {"material", "frame placement", "shape functions", "total"})
    EXPECT_TRUE(stats["time_s"].contains(stage)) << stage;
  // Progress went to stderr.
  EXPECT_NE(r.output.find("voronoi weights"), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(Examples, CliExample,
                         ::testing::Values("layered_bar", "two_stiffness_block", "stiff_inclusion", "graded_beam"));

TEST(CliErrors, BadInputExitsNonZeroNamingTheProblem) {
  const auto dir = testing::fresh_temp_dir();
  const auto out = (dir / "out").string();
  struct Case {
    std::string name, text, expected;
  };
  const std::string grid = R"("grid": {"voxel_size": 0.01, "bounds": {"min": [0,0,0], "max": [0.1,0.05,0.05]}})";
  const std::string shapes = R"("shapes": [{"type": "box", "min": [0,0,0], "max": [0.1,0.05,0.05], "material": "a"}])";
  const std::vector<Case> cases{
      {"malformed.json", "{\n  \"grid\": {,\n}", "malformed.json:2:"},
      {"unknown_key.json",
       "{" + grid + R"(, "materials": [{"name": "a", "E": 1e4, "nu": 0.3}], )" + shapes + R"(, "framez": {}})",
       "did you mean 'frames'"},
      {"negative_E.json", "{" + grid + R"(, "materials": [{"name": "a", "E": -3, "nu": 0.3}], )" + shapes + "}",
       "/materials/0/E"},
      {"bad_nu.json", "{" + grid + R"(, "materials": [{"name": "a", "E": 1e4, "nu": 0.5}], )" + shapes + "}",
       "/materials/0/nu"},
      {"empty.json",
       "{" + grid +
           R"(, "materials": [{"name": "a", "E": 1e4, "nu": 0.3}], "shapes": [{"type": "sphere", "centre": [5,5,5], "radius": 0.01, "material": "a"}]})",
       "empty"},
      {"region_outside.json",
       "{" + grid + R"(, "materials": [{"name": "a", "E": 1e4, "nu": 0.3}], )" + shapes +
           R"(, "frames": {"user": [{"name": "r", "region": {"min": [3,3,3], "max": [4,4,4]}}]}})",
       "/frames/user/0"},
  };
  for (const Case& c : cases) {
    const auto path = testing::write_file(dir / c.name, c.text);
    const CliRun r = run_cli("weights " + path.string() + " -o " + out);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.name << ": " << r.output;
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  }
  const CliRun missing = run_cli("weights " + (dir / "missing.json").string() + " -o " + out);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("missing.json"), std::string::npos) << missing.output;
  const CliRun no_args = run_cli("weights");
  EXPECT_NE(no_args.exit_code, 0);
}

TEST(CliErrors, OptionValuesAreChecked) {
  const auto scene = testing::source_dir() / "examples" / "layered_bar.json";
  const auto out = testing::fresh_temp_dir();
  const CliRun frame = run_cli("weights " + scene.string() + " -o " + out.string() + " --frame 99");
  EXPECT_EQ(frame.exit_code, 2) << frame.output;
  EXPECT_NE(frame.output.find("--frame 99"), std::string::npos) << frame.output;
  const CliRun axis = run_cli("weights " + scene.string() + " -o " + out.string() + " --slice-axis w");
  EXPECT_NE(axis.exit_code, 0) << axis.output;
}

TEST(CliWeights, SetOverridesTheSceneAndZlibCompressesTheVolumes) {
  const auto scene = testing::source_dir() / "examples" / "layered_bar.json";
  const auto dir = testing::fresh_temp_dir();
  const auto raw = dir / "raw";
  const auto zlib = dir / "zlib";
  ASSERT_EQ(run_cli("weights " + scene.string() + " -o " + raw.string()).exit_code, 0);
  const CliRun r = run_cli("weights " + scene.string() + " -o " + zlib.string() + " --set output.compression=zlib");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"material.vti", "weights.vti"}) {
    std::ifstream in(zlib / f, std::ios::binary);
    std::string head(400, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    EXPECT_NE(head.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos) << f;
    EXPECT_LT(std::filesystem::file_size(zlib / f), std::filesystem::file_size(raw / f)) << f;
  }
  const CliRun bad = run_cli("weights " + scene.string() + " -o " + zlib.string() + " --set output.compression=lz4");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("/output/compression"), std::string::npos) << bad.output;
}

} // namespace
} // namespace framesim

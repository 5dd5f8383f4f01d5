// Replays the reader fuzzers' seeds and every input that once failed (fuzz/corpus/<target>/,
// fuzz/regressions/<target>/) through the same harness bodies as the libFuzzer entry points (fuzz/harnesses.hpp):
// each must read or be rejected with an InputError naming the file. The fuzzers themselves need clang
// (scripts/fuzz); this replay runs in the normal build, and the sanitizer build (scripts/test --sanitize) also
// catches the undefined behaviour some of the former findings caused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "harnesses.hpp"
#include "support/paths.hpp"

namespace framesim::fuzz {
namespace {

const std::filesystem::path FUZZ_DIR = framesim::testing::source_dir() / "fuzz";

std::vector<std::uint8_t> bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The regular files of `dir`, sorted (none when it does not exist).
std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.is_regular_file())
        files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

struct Replay {
  int accepted = 0;
  int rejected = 0;
};

/// Runs the harness of `target` over every file of `dir`; a file that breaks the contract fails the test.
Replay replay(const std::string& target, const std::filesystem::path& dir) {
  const Harness run = harness(target);
  Replay r;
  if (run == nullptr) {
    ADD_FAILURE() << "no harness named " << target;
    return r;
  }
  for (const auto& file : files_in(dir)) {
    const std::vector<std::uint8_t> bytes = bytes_of(file);
    try {
      const Outcome outcome = run(bytes);
      ++(outcome.accepted ? r.accepted : r.rejected);
    } catch (const std::exception& e) {
      ADD_FAILURE() << file << ": " << e.what();
    }
  }
  return r;
}

class FuzzRegressions : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzRegressions, SeedsReadOrFailWithALocatedInputError) {
  const Replay r = replay(GetParam(), FUZZ_DIR / "corpus" / GetParam());
  std::cout << "[fuzz] " << GetParam() << ": " << r.accepted << " seeds read, " << r.rejected
            << " rejected with an InputError" << std::endl;
  // The seeds are valid files of the format: a harness that rejects them all no longer reaches the reader's body.
  EXPECT_GT(r.accepted, 0) << "no seed of fuzz/corpus/" << GetParam() << " reads (" << r.rejected << " rejected)";
}

TEST_P(FuzzRegressions, FormerFindingsReadOrFailWithALocatedInputError) {
  const Replay r = replay(GetParam(), FUZZ_DIR / "regressions" / GetParam());
  std::cout << "[fuzz] " << GetParam() << ": " << r.accepted << " former findings read, " << r.rejected
            << " rejected with an InputError" << std::endl;
}

INSTANTIATE_TEST_SUITE_P(Readers, FuzzRegressions,
                         ::testing::Values("json_scene", "nrrd", "metaimage", "obj", "stl", "ply"),
                         [](const auto& p) { return p.param; });

TEST(FuzzHarness, RejectsGarbageWithTheFileNamed) {
  const std::vector<std::uint8_t> garbage = {'n', 'o', 't', ' ', 'a', ' ', 'f', 'i', 'l', 'e', 0xff};
  for (const char* target : {"json_scene", "nrrd", "metaimage", "obj", "stl", "ply"}) {
    const Outcome outcome = harness(target)(garbage);
    EXPECT_FALSE(outcome.accepted) << target;
    EXPECT_NE(outcome.message.find("input"), std::string::npos) << target << ": " << outcome.message;
  }
}

TEST(FuzzHarness, ReadsAValidMesh) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const Outcome outcome = obj(std::vector<std::uint8_t>(text.begin(), text.end()));
  EXPECT_TRUE(outcome.accepted) << outcome.message;
}

} // namespace
} // namespace framesim::fuzz

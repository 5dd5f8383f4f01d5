// Random-mutation fuzzing of the file readers users feed their own data to: mesh files
// (OBJ, binary STL, PLY), NRRD and MetaImage volumes. Every mutant of a valid file (bytes flipped, replaced by
// delimiters or digits, truncated, a chunk duplicated) must either read or fail with an InputError; a crash, a
// hang, another exception or a non-finite vertex is a failure. Slow-labelled: ~3,000 reads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>
#include <string>

#include "framesim/core/error.hpp"
#include "framesim/io/mesh_reader.hpp"
#include "framesim/io/metaimage.hpp"
#include "framesim/io/nrrd.hpp"
#include "support/paths.hpp"

namespace framesim::io {
namespace {

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string mutate(std::string s, std::mt19937& rng) {
  static const std::string specials = " \n\r\t-+.eE0123456789/#:=,()nanif\xff";
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng() % s.size();
    switch (rng() % 5) {
    case 0:
      s[at] = static_cast<char>(rng() % 256);
      break;
    case 1:
      s[at] = specials[rng() % specials.size()];
      break;
    case 2:
      s.resize(at);
      break;
    case 3:
      s.insert(at, s.substr(at, rng() % 64));
      break;
    default:
      s.erase(at, rng() % 16);
      break;
    }
  }
  return s;
}

/// Mutates `original` `count` times into `dir / name` and reads each with `read`.
void fuzz(const std::filesystem::path& original, const std::string& name, int count,
          const std::function<void(const std::filesystem::path&)>& read) {
  const std::string bytes = read_bytes(original);
  ASSERT_FALSE(bytes.empty()) << original;
  const auto dir = framesim::testing::fresh_temp_dir();
  std::mt19937 rng(12345);
  int rejected = 0;
  for (int i = 0; i < count; ++i) {
    const auto path = dir / name;
    write_bytes(path, mutate(bytes, rng));
    if (std::getenv("FRAMESIM_FUZZ_TRACE") != nullptr)
      std::cerr << original.filename().string() << " mutant " << i << std::endl;
    try {
      read(path);
    } catch (const InputError& e) {
      ++rejected;
      ASSERT_NE(std::string(e.what()).find(name), std::string::npos) << "mutant " << i << ": " << e.what();
    } catch (const std::exception& e) {
      FAIL() << "mutant " << i << " of " << original << ": not an InputError: " << e.what();
    }
  }
  std::cout << "[fuzz] " << original.filename().string() << ": " << count << " mutants, " << rejected
            << " rejected with an InputError, the rest read" << std::endl;
}

void read_finite_mesh(const std::filesystem::path& path) {
  const geometry::TriangleMesh mesh = read_mesh(path);
  for (const Eigen::Vector3d& v : mesh.vertices)
    if (!v.allFinite())
      throw std::runtime_error("non-finite vertex accepted");
  for (const auto& t : mesh.triangles)
    for (const std::int32_t i : t)
      if (i < 0 || static_cast<std::size_t>(i) >= mesh.vertex_count())
        throw std::runtime_error("triangle index out of range accepted");
}

const std::filesystem::path ASSETS = framesim::testing::source_dir() / "examples" / "assets";

TEST(ReaderFuzz, MeshFilesFailCleanly) {
  fuzz(ASSETS / "finger_skin.obj", "mutant.obj", 600, read_finite_mesh);
  fuzz(ASSETS / "finger_bone_proximal.stl", "mutant.stl", 600, read_finite_mesh);
  fuzz(ASSETS / "finger_bone_distal.ply", "mutant.ply", 600, read_finite_mesh);
}

TEST(ReaderFuzz, VolumeFilesFailCleanly) {
  fuzz(ASSETS / "steak_labels.nrrd", "mutant.nrrd", 600, [](const auto& p) { (void)read_scalar_nrrd(p); });
  // The MetaImage header with its raw file beside it: mutate the header only.
  const auto dir = framesim::testing::fresh_temp_dir();
  std::filesystem::copy_file(ASSETS / "steak_labels.raw", dir / "steak_labels.raw");
  const std::string header = read_bytes(ASSETS / "steak_labels.mhd");
  std::mt19937 rng(777);
  for (int i = 0; i < 600; ++i) {
    const auto path = dir / "mutant.mhd";
    write_bytes(path, mutate(header, rng));
    try {
      (void)read_metaimage(path);
    } catch (const InputError& e) {
      ASSERT_NE(std::string(e.what()).find("mutant.mhd"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "mutant header " << i << ": not an InputError: " << e.what();
    }
  }
}

} // namespace
} // namespace framesim::io

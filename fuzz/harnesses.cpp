#include "harnesses.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <system_error>
#include <unistd.h>

#include <fmt/format.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/io/mesh_reader.hpp"
#include "framesim/io/metaimage.hpp"
#include "framesim/io/nrrd.hpp"
#include "framesim/scenefile/scene.hpp"

namespace framesim::fuzz {
namespace {

/// The per-process directory of the input files, removed when the process exits normally.
class InputDirectory {
public:
  InputDirectory()
      : m_path(std::filesystem::temp_directory_path() / fmt::format("framesim-fuzz-{}", static_cast<long>(getpid()))) {
    std::filesystem::create_directories(m_path);
  }
  ~InputDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(m_path, ec);
  }
  InputDirectory(const InputDirectory&) = delete;
  InputDirectory& operator=(const InputDirectory&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return m_path; }

private:
  std::filesystem::path m_path;
};

/// Writes `bytes` to the input file of `extension` and returns its path.
std::filesystem::path write_input(std::span<const std::uint8_t> bytes, std::string_view extension) {
  const std::filesystem::path path = input_file(extension);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr)
    throw std::runtime_error(fmt::format("cannot write the fuzz input file '{}'", path.string()));
  const std::size_t written = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), f);
  const bool closed = std::fclose(f) == 0;
  if (written != bytes.size() || !closed)
    throw std::runtime_error(fmt::format("cannot write the fuzz input file '{}'", path.string()));
  return path;
}

/// Runs `read` and turns an InputError into a rejected outcome, after checking that it names `path`.
template <class Read>
Outcome guarded(const std::filesystem::path& path, Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.find(path.string()) == std::string::npos)
      throw ContractViolation("InputError does not name the file '" + path.string() + "': " + message);
    return {false, message};
  }
  return {true, {}};
}

void require(bool ok, const std::string& what) {
  if (!ok)
    throw ContractViolation("accepted input violates a postcondition: " + what);
}

void check_image(const io::ScalarImage& image) {
  const geometry::VoxelGrid& g = image.grid;
  require((g.dims.array() > 0).all(), fmt::format("grid dims {} {} {}", g.dims.x(), g.dims.y(), g.dims.z()));
  require(g.spacing.allFinite() && (g.spacing.array() > 0.0).all(), "spacing finite and positive");
  require(g.origin.allFinite(), "origin finite");
  require(static_cast<std::int64_t>(image.values.size()) == g.voxel_count(),
          fmt::format("{} values for {} voxels", image.values.size(), g.voxel_count()));
}

Outcome mesh(std::span<const std::uint8_t> bytes, std::string_view extension) {
  const std::filesystem::path path = write_input(bytes, extension);
  return guarded(path, [&] {
    const geometry::TriangleMesh m = io::read_mesh(path);
    require(!m.triangles.empty(), "at least one triangle");
    for (const Eigen::Vector3d& v : m.vertices)
      require(v.allFinite(), "finite vertices");
    const auto n = static_cast<std::int64_t>(m.vertices.size());
    for (const auto& t : m.triangles)
      for (const std::int32_t i : t)
        require(i >= 0 && i < n, fmt::format("vertex index {} of {}", i, n));
  });
}

} // namespace

std::filesystem::path input_file(std::string_view extension) {
  static const InputDirectory directory;
  return directory.path() / fmt::format("input{}", extension);
}

Outcome json_scene(std::span<const std::uint8_t> bytes) {
  const std::filesystem::path path = input_file(".json");
  const std::string text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return guarded(path, [&] { (void)scenefile::parse_scene(text, path); });
}

Outcome nrrd(std::span<const std::uint8_t> bytes) {
  const std::filesystem::path path = write_input(bytes, ".nrrd");
  return guarded(path, [&] { check_image(io::read_scalar_nrrd(path)); });
}

Outcome metaimage(std::span<const std::uint8_t> bytes) {
  const std::filesystem::path path = write_input(bytes, ".mha");
  return guarded(path, [&] { check_image(io::read_metaimage(path)); });
}

Outcome obj(std::span<const std::uint8_t> bytes) {
  return mesh(bytes, ".obj");
}
Outcome stl(std::span<const std::uint8_t> bytes) {
  return mesh(bytes, ".stl");
}
Outcome ply(std::span<const std::uint8_t> bytes) {
  return mesh(bytes, ".ply");
}

Harness harness(std::string_view target) {
  static const std::map<std::string_view, Harness> harnesses = {{"json_scene", &json_scene},
                                                                {"nrrd", &nrrd},
                                                                {"metaimage", &metaimage},
                                                                {"obj", &obj},
                                                                {"stl", &stl},
                                                                {"ply", &ply}};
  const auto it = harnesses.find(target);
  return it == harnesses.end() ? nullptr : it->second;
}

int run_or_abort(Harness run, const std::uint8_t* data, std::size_t size) {
  // The readers' warnings would cost more than the reads; the fuzzers judge outcomes, not log lines.
  static const bool quiet = [] {
    set_logger(std::make_shared<spdlog::logger>("framesim", std::make_shared<spdlog::sinks::null_sink_mt>()));
    return true;
  }();
  (void)quiet;
  try {
    (void)run(std::span<const std::uint8_t>(data, size));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "framesim fuzz finding: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "framesim fuzz finding: a non-std exception escaped the reader\n");
    std::abort();
  }
  return 0;
}

} // namespace framesim::fuzz

#include "framesim/io/mesh_reader.hpp"

#include "framesim/io/atomic_file.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/ply_reader.hpp"

namespace framesim::io {
namespace {

static_assert(std::endian::native == std::endian::little, "binary STL I/O assumes a little-endian host");

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(fmt::format("mesh file '{}': {}", path.string(), what));
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// Rejects a binary STL whose size does not match its triangle count (assimp would only say it cannot tell the
/// storage format). A file starting with "solid" is left to assimp's ASCII parser unless its size matches the
/// binary layout exactly (some exporters start binary headers with "solid").
void check_stl_size(const std::filesystem::path& path, const std::vector<char>& head, std::uintmax_t size) {
  std::size_t first = 0;
  while (first < head.size() && std::isspace(static_cast<unsigned char>(head[first])) != 0)
    ++first;
  const bool says_solid = head.size() - first >= 5 && std::memcmp(head.data() + first, "solid", 5) == 0;
  if (size < 84) {
    if (!says_solid)
      fail(path, fmt::format("truncated binary STL: {} bytes, but the header and triangle count alone take 84", size));
    return;
  }
  std::uint32_t count = 0;
  std::memcpy(&count, head.data() + 80, sizeof(count));
  const std::uintmax_t expected = 84 + 50 * std::uintmax_t{count};
  if (expected == size || says_solid)
    return;
  fail(path, fmt::format("truncated or malformed binary STL: the header announces {} triangles ({} bytes) but the "
                         "file has {} bytes",
                         count, expected, size));
}

/// assimp's number parser reads "nan" and "inf" as finite numbers, so vertex lines of text formats are checked
/// here: OBJ "v x y z" and ASCII STL "vertex x y z" (PLY, whose ASCII and binary forms assimp parses itself, is
/// checked after loading only).
void check_text_coordinates(const std::filesystem::path& path, const std::string& ext) {
  std::ifstream in(path);
  const std::string keyword = ext == ".obj" ? "v" : "vertex";
  std::string line;
  std::int64_t line_number = 0;
  std::int64_t vertex_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string word;
    if (!(words >> word) || word != keyword)
      continue;
    ++vertex_number;
    for (int k = 0; k < 3; ++k) {
      std::string token;
      if (!(words >> token))
        break; // malformed lines are assimp's to report
      const double x = std::strtod(token.c_str(), nullptr);
      if (!std::isfinite(x))
        fail(path,
             fmt::format("line {}: vertex {} has a non-finite coordinate '{}'", line_number, vertex_number, token));
    }
  }
}

void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, geometry::TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const auto base = static_cast<std::int64_t>(out.vertices.size());
    bool any = false;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3 || face.mIndices == nullptr)
        continue; // points and lines
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh.mNumVertices)
          throw InputError(fmt::format("face {} of mesh {} refers to vertex {} of {}", f, node.mMeshes[m],
                                       face.mIndices[k], mesh.mNumVertices));
      any = true;
      // Polygons become fans around their first vertex (exact for convex faces). assimp's own triangulation is
      // not used: on malformed PLY faces Debian's build aborts in an assertion (found by the reader fuzz test).
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k)
        out.triangles.push_back({static_cast<std::int32_t>(base + face.mIndices[0]),
                                 static_cast<std::int32_t>(base + face.mIndices[k]),
                                 static_cast<std::int32_t>(base + face.mIndices[k + 1])});
    }
    if (!any)
      continue;
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D p = transform * mesh.mVertices[i];
      out.vertices.emplace_back(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    append_node(scene, *node.mChildren[c], transform, out);
}

void check_indices(const geometry::TriangleMesh& mesh) {
  const auto n = static_cast<std::int64_t>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::int32_t v : mesh.triangles[t])
      FRAMESIM_CHECK(v >= 0 && v < n, "triangle {} has vertex index {} (mesh has {} vertices)", t, v, n);
}

} // namespace

geometry::TriangleMesh read_mesh(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".stl" && ext != ".ply")
    fail(path, fmt::format("unknown mesh extension '{}' (expected .obj, .stl or .ply)", ext));
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status))
    fail(path, "file does not exist");
  if (!std::filesystem::is_regular_file(status))
    fail(path, "not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec)
    fail(path, fmt::format("cannot read: {}", ec.message()));
  if (size == 0)
    fail(path, "empty file");
  if (ext == ".ply")
    return read_ply(path); // not assimp: see ply_reader.hpp
  std::ifstream in(path, std::ios::binary);
  if (!in)
    fail(path, fmt::format("cannot open for reading: {}", std::generic_category().message(errno)));
  std::vector<char> head(static_cast<std::size_t>(std::min<std::uintmax_t>(size, 84)));
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (!in)
    fail(path, "cannot read the file");
  if (ext == ".stl")
    check_stl_size(path, head, size);
  if (ext == ".obj" || (ext == ".stl" && size >= 5 && std::string(head.data(), 5) == "solid"))
    check_text_coordinates(path, ext);

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) {
    std::string message = importer.GetErrorString();
    while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back())) != 0)
      message.pop_back();
    fail(path, fmt::format("assimp cannot read it: {}", message.empty() ? "(no message)" : message));
  }
  geometry::TriangleMesh mesh;
  if (scene->mRootNode != nullptr) {
    try {
      append_node(*scene, *scene->mRootNode, aiMatrix4x4(), mesh);
    } catch (const InputError& e) {
      fail(path, e.what());
    }
  }
  if (mesh.triangles.empty())
    fail(path, "no triangles (the file holds no faces, or only points or lines)");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      fail(path, fmt::format("vertex {} has a non-finite coordinate ({}, {}, {})", i, mesh.vertices[i].x(),
                             mesh.vertices[i].y(), mesh.vertices[i].z()));
  return mesh;
}

void write_obj(const geometry::TriangleMesh& mesh, const std::filesystem::path& path,
               std::span<const Eigen::Vector3d> normals) {
  FRAMESIM_CHECK(normals.empty() || normals.size() == mesh.vertices.size(), "write_obj: {} normals for {} vertices",
                 normals.size(), mesh.vertices.size());
  check_indices(mesh);
  AtomicFile out(path);
  std::string text =
      fmt::format("# framesim triangle mesh: {} vertices, {} triangles\n", mesh.vertices.size(), mesh.triangles.size());
  for (const Eigen::Vector3d& v : mesh.vertices)
    text += fmt::format("v {:.17g} {:.17g} {:.17g}\n", v.x(), v.y(), v.z());
  for (const Eigen::Vector3d& n : normals)
    text += fmt::format("vn {:.17g} {:.17g} {:.17g}\n", n.x(), n.y(), n.z());
  for (const auto& t : mesh.triangles) {
    if (normals.empty())
      text += fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    else
      text += fmt::format("f {0}//{0} {1}//{1} {2}//{2}\n", t[0] + 1, t[1] + 1, t[2] + 1);
  }
  out.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  out.commit();
}

void write_stl(const geometry::TriangleMesh& mesh, const std::filesystem::path& path) {
  check_indices(mesh);
  FRAMESIM_CHECK(mesh.triangles.size() <= UINT32_MAX, "write_stl: {} triangles do not fit a binary STL",
                 mesh.triangles.size());
  AtomicFile out(path);
  std::vector<char> bytes(84 + 50 * mesh.triangles.size(), '\0');
  const char header[] = "framesim binary STL";
  std::memcpy(bytes.data(), header, sizeof(header) - 1);
  const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
  std::memcpy(bytes.data() + 80, &count, sizeof(count));
  char* cursor = bytes.data() + 84;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    Eigen::Vector3d n = (b - a).cross(c - a);
    n = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
    std::array<float, 12> values = {};
    for (int k = 0; k < 3; ++k) {
      const auto i = static_cast<std::size_t>(k);
      values[i] = static_cast<float>(n[k]);
      values[3 + i] = static_cast<float>(a[k]);
      values[6 + i] = static_cast<float>(b[k]);
      values[9 + i] = static_cast<float>(c[k]);
    }
    std::memcpy(cursor, values.data(), sizeof(values));
    cursor += 50; // 48 bytes of floats and a zero attribute byte count
  }
  out.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.commit();
}

} // namespace framesim::io

#pragma once
/// A PLY reader (ASCII and binary, either byte order) for triangle meshes.
///
/// Written by hand because the one Debian library that reads PLY, assimp, hangs on a header without "end_header"
/// and crashes (segfault, or an assertion abort in its triangulation) on malformed faces: the reader fuzz test
/// (tests/io/reader_fuzz_slow_test.cpp) found all three. PLY is small enough to read fully checked: the header is
/// parsed first, every count is bounded by the file size, every index checked.
#include <filesystem>

#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::io {

/// Reads the "vertex" element's x, y, z (any scalar type) and the "face" element's list property
/// "vertex_indices" (or "vertex_index"); polygons become fans around their first vertex, faces of fewer than 3
/// vertices are skipped; other elements and properties are read past. Formats ascii 1.0, binary_little_endian 1.0,
/// binary_big_endian 1.0.
/// @throws InputError ("mesh file '<path>': ...") for an unreadable file, a malformed header (no "ply", no or an
///         unknown format, unknown types, no "end_header", no vertex x/y/z, no face index list), data shorter
///         than the header announces, a non-number in ASCII data, a non-finite coordinate (naming the vertex), an
///         index out of range (naming the face), or no triangles.
[[nodiscard]] geometry::TriangleMesh read_ply(const std::filesystem::path& path);

} // namespace framesim::io

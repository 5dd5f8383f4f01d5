#pragma once
/// Surface mesh files (OBJ, STL, PLY) as geometry::TriangleMesh, for meshes used as material geometry.
/// Coordinates are taken as metres; a scene scales or places a mesh with geometry::transformed()
/// (geometry/triangle_mesh.hpp).
#include <filesystem>
#include <span>

#include <Eigen/Core>

#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::io {

/// Reads a triangle mesh from a Wavefront OBJ or STL (ASCII or binary) file with assimp
/// (aiProcess_JoinIdenticalVertices), or a PLY file with io::read_ply (ply_reader.hpp: assimp's PLY reader hangs
/// or crashes on malformed files). Polygons are split into fans around their first vertex (exact for convex
/// faces; assimp's triangulation aborts on some malformed faces in Debian's build); points and lines are
/// ignored; all meshes of the file's scene are merged into one, each instance placed by its node's accumulated
/// transform. Vertices are float-precise for STL and as written for OBJ / PLY.
/// @throws InputError naming `path` and the problem: missing or unreadable file, extension other than .obj, .stl,
///         .ply (any case), empty file, truncated binary STL, assimp's parse error (its message is quoted), no
///         triangles (only points or lines), a non-finite vertex coordinate (naming the vertex), a triangle
///         index out of range.
[[nodiscard]] geometry::TriangleMesh read_mesh(const std::filesystem::path& path);

/// Writes `mesh` as a plain-text Wavefront OBJ ("v x y z" with 17 significant digits, so the round trip is exact,
/// and 1-based "f" lines), with "vn" vertex normals and "f a//a ..." faces when `normals` is not empty.
/// Precondition (FRAMESIM_CHECK): normals is empty or has one entry per vertex; valid triangle indices.
/// @throws InputError naming `path` when the file cannot be written.
void write_obj(const geometry::TriangleMesh& mesh, const std::filesystem::path& path,
               std::span<const Eigen::Vector3d> normals = {});

/// Writes `mesh` as a binary STL (80-byte header, little-endian uint32 triangle count, per triangle the unit
/// normal and three corners as float32 and a zero uint16). Coordinates are rounded to float.
/// Precondition (FRAMESIM_CHECK): valid triangle indices.
/// @throws InputError naming `path` when the file cannot be written.
void write_stl(const geometry::TriangleMesh& mesh, const std::filesystem::path& path);

} // namespace framesim::io

#pragma once
/// What the commands write as JSON: finite numbers or null (JSON has no NaN), 3-vectors, and files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Core>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/io/atomic_file.hpp"

namespace framesim::cli {

/// `v`, or null when it is not finite.
inline nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// [x, y, z], each through number().
inline nlohmann::json vector_json(const Eigen::Vector3d& v) {
  return {number(v.x()), number(v.y()), number(v.z())};
}

/// Writes `j` indented to `path`; InputError naming it when it cannot be written.
/// `text` into `path`, under a temporary name and renamed (io::AtomicFile).
inline void write_text(const std::filesystem::path& path, const std::string& text) {
  io::AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

/// Written under a temporary name and renamed (io::AtomicFile): a killed run never leaves half a JSON file.
inline void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  io::AtomicFile file(path);
  file.stream() << j.dump(2) << '\n';
  file.commit();
}

} // namespace framesim::cli

#pragma once
/// What the commands write as JSON: finite numbers or null (JSON has no NaN), 3-vectors, and files.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <Eigen/Core>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"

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
inline void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out)
    throw InputError(fmt::format("cannot write '{}'", path.string()));
}

} // namespace framesim::cli

#include "framesim/kinematics/frame_type.hpp"

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::kinematics {

std::string_view frame_type_name(FrameType type) {
  switch (type) {
  case FrameType::AFFINE:
    return "affine";
  case FrameType::QUADRATIC:
    return "quadratic";
  case FrameType::NODE:
    return "node";
  }
  return "unknown";
}

FrameType frame_type_from_name(std::string_view name, const std::string& where) {
  for (const FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    if (name == frame_type_name(type))
      return type;
  throw InputError(fmt::format("{}: unknown frame type \"{}\" (allowed: \"affine\", \"quadratic\")", where, name));
}

} // namespace framesim::kinematics

#include "framesim/quadrature/sample_mode.hpp"

namespace framesim::quadrature {

std::string_view to_string(SampleMode mode) {
  switch (mode) {
  case SampleMode::VOXEL:
    return "voxel";
  case SampleMode::REGION:
    return "region";
  case SampleMode::ELASTON:
    return "elaston";
  }
  return "unknown";
}

bool parse_sample_mode(std::string_view name, SampleMode& out) {
  for (SampleMode m : {SampleMode::VOXEL, SampleMode::REGION, SampleMode::ELASTON})
    if (name == to_string(m)) {
      out = m;
      return true;
    }
  return false;
}

} // namespace framesim::quadrature

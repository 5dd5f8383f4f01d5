#include "framesim/quadrature/sample_mode.hpp"

#include "framesim/core/parse_name.hpp"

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
  static constexpr SampleMode ALL_SAMPLE_MODE[] = {SampleMode::VOXEL, SampleMode::REGION, SampleMode::ELASTON};
  return parse_name<SampleMode>(name, ALL_SAMPLE_MODE, out);
}

} // namespace framesim::quadrature

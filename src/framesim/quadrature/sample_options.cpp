#include "framesim/quadrature/sample_options.hpp"

#include <cmath>

#include "framesim/core/error.hpp"

namespace framesim::quadrature {

void validate(const SampleOptions& options) {
  if (options.target_count < 0)
    throw InputError(fmt::format("{}: target_count = {}: must be >= 0 (0 = one sample per region)", options.where,
                                 options.target_count));
  if (options.lloyd_iterations < 0)
    throw InputError(fmt::format("{}: lloyd_iterations = {}: must be >= 0", options.where, options.lloyd_iterations));
  if (options.fit_order != 1 && options.fit_order != 2)
    throw InputError(
        fmt::format("{}: fit_order = {}: must be 1 (w, ∇w) or 2 (w, ∇w, ∇²w)", options.where, options.fit_order));
  if (!(options.linear_tolerance >= 0.0) || !std::isfinite(options.linear_tolerance))
    throw InputError(fmt::format("{}: linear_tolerance = {}: must be a finite number >= 0", options.where,
                                 options.linear_tolerance));
}

} // namespace framesim::quadrature

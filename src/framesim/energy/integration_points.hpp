#pragma once
/// The integration points of one elastic sample: the sample itself, or its moment-matching cubature points.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/quadrature/cubature.hpp"
#include "framesim/quadrature/sample.hpp"

namespace framesim::energy {

/// Calls add(position, influences, E, ν, V) for each integration point of sample `s`: its
/// quadrature::moment_cubature points when options.sample_cubature[s] (or, without per-sample flags,
/// options.moment_integration) asks for them and the sample has a volume, else the sample's centre with its volume.
/// With the cubature the sample's own E and ν are checked first, as the one-point rule checks them (InputError).
template <class Add>
void for_each_integration_point(const quadrature::Sample& sample, std::size_t s, const ElasticEnergyOptions& options,
                                Add&& add) {
  const bool cubature = options.sample_cubature.empty() ? options.moment_integration : options.sample_cubature[s] != 0;
  if (cubature && sample.volume > 0.0) {
    (void)constitutive::ConstitutiveLaw::from_youngs_modulus(options.law, sample.youngs_modulus, sample.poisson_ratio);
    for (const quadrature::CubaturePoint& c : quadrature::moment_cubature(sample))
      add(c.position, c.influences, c.youngs_modulus, c.poisson_ratio, c.volume);
  } else {
    add(sample.position, sample.influences, sample.youngs_modulus, sample.poisson_ratio, sample.volume);
  }
}

} // namespace framesim::energy

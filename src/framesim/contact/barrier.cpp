#include "framesim/contact/barrier.hpp"

#include <cmath>
#include <limits>

namespace framesim::contact {

double barrier(double d, double dhat) {
  if (d >= dhat)
    return 0.0;
  if (!(d > 0.0))
    return std::numeric_limits<double>::infinity();
  const double e = d - dhat;
  return -e * e * std::log(d / dhat);
}

double barrier_first_derivative(double d, double dhat) {
  if (d >= dhat)
    return 0.0;
  if (!(d > 0.0))
    return -std::numeric_limits<double>::infinity();
  const double e = d - dhat;
  return -2.0 * e * std::log(d / dhat) - e * e / d;
}

double barrier_second_derivative(double d, double dhat) {
  if (d >= dhat)
    return 0.0;
  if (!(d > 0.0))
    return std::numeric_limits<double>::infinity();
  const double e = d - dhat;
  const double r = e / d;
  return -2.0 * std::log(d / dhat) - 4.0 * r + r * r;
}

} // namespace framesim::contact

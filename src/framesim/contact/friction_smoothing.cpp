#include "framesim/contact/friction_smoothing.hpp"

namespace framesim::contact {

double friction_f0(double y, double epsilon) {
  if (y >= epsilon)
    return y;
  return -y * y * y / (3.0 * epsilon * epsilon) + y * y / epsilon + epsilon / 3.0;
}

double friction_f1(double y, double epsilon) {
  if (y >= epsilon)
    return 1.0;
  return 2.0 * y / epsilon - y * y / (epsilon * epsilon);
}

double friction_f1_over_y(double y, double epsilon) {
  if (y >= epsilon)
    return 1.0 / y;
  return 2.0 / epsilon - y / (epsilon * epsilon);
}

double friction_f2_over_y3(double y, double epsilon) {
  if (y >= epsilon)
    return -1.0 / (y * y * y);
  return -1.0 / (epsilon * epsilon * y);
}

} // namespace framesim::contact

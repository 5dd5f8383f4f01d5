#include "framesim/material/field.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/core/error.hpp"

namespace framesim::material {

ScalarField ScalarField::constant(double value) {
  ScalarField f;
  f.m_start_value = value;
  f.m_end_value = value;
  return f;
}

ScalarField ScalarField::ramp(int axis, double start, double end, double start_value, double end_value,
                              Interpolation interpolation) {
  FRAMESIM_CHECK(axis >= 0 && axis <= 2, "axis {} not in 0..2", axis);
  FRAMESIM_CHECK(start != end, "ramp start and end coincide at {}", start);
  FRAMESIM_CHECK(interpolation != Interpolation::LOG || (start_value > 0.0 && end_value > 0.0),
                 "log ramp needs positive values, got {} and {}", start_value, end_value);
  ScalarField f;
  f.m_constant = false;
  f.m_axis = axis;
  f.m_start = start;
  f.m_end = end;
  f.m_start_value = start_value;
  f.m_end_value = end_value;
  f.m_interpolation = interpolation;
  return f;
}

double ScalarField::at(const Eigen::Vector3d& p) const {
  if (m_constant)
    return m_start_value;
  const double t = std::clamp((p[m_axis] - m_start) / (m_end - m_start), 0.0, 1.0);
  // Return the end values exactly at and beyond the ends (no round-off from the blend).
  if (t <= 0.0)
    return m_start_value;
  if (t >= 1.0)
    return m_end_value;
  if (m_interpolation == Interpolation::LOG)
    return m_start_value * std::pow(m_end_value / m_start_value, t);
  return m_start_value + t * (m_end_value - m_start_value);
}

std::string_view to_string(Interpolation interpolation) {
  switch (interpolation) {
  case Interpolation::LINEAR:
    return "linear";
  case Interpolation::LOG:
    return "log";
  }
  return "unknown";
}

bool parse_interpolation(std::string_view name, Interpolation& out) {
  if (name == "linear")
    out = Interpolation::LINEAR;
  else if (name == "log")
    out = Interpolation::LOG;
  else
    return false;
  return true;
}

} // namespace framesim::material

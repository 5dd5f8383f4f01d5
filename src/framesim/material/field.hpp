#pragma once
/// A scalar material property over space: constant, or graded along one axis.
#include <string_view>

#include <Eigen/Core>

namespace framesim::material {

/// How a graded field blends its two end values.
enum class Interpolation {
  LINEAR, ///< v = v0 + t·(v1 − v0)
  LOG,    ///< v = v0·(v1/v0)^t, geometric: even steps in log(v) (for E spanning decades); needs v0, v1 > 0
};

/// A scalar field v(p): either a constant, or a ramp along axis `axis` (0 = x, 1 = y, 2 = z) that goes from
/// `start_value` at coordinate `start` to `end_value` at coordinate `end` (metres) and is clamped beyond.
/// Used to override a shape's E (Pa), ν or ρ (kg/m³) per voxel. The value's unit is that of the property.
class ScalarField {
public:
  /// The field that is `value` everywhere.
  static ScalarField constant(double value);
  /// A ramp along `axis` (0..2) from (start, start_value) to (end, end_value); positions in metres.
  /// Preconditions (FRAMESIM_CHECK): start != end, axis in 0..2, both values > 0 for LOG.
  static ScalarField ramp(int axis, double start, double end, double start_value, double end_value,
                          Interpolation interpolation = Interpolation::LINEAR);

  /// The value at point `p` (metres).
  [[nodiscard]] double at(const Eigen::Vector3d& p) const;

  [[nodiscard]] bool is_constant() const { return m_constant; }
  [[nodiscard]] int axis() const { return m_axis; }
  [[nodiscard]] double start() const { return m_start; }
  [[nodiscard]] double end() const { return m_end; }
  [[nodiscard]] double start_value() const { return m_start_value; }
  [[nodiscard]] double end_value() const { return m_end_value; }
  [[nodiscard]] Interpolation interpolation() const { return m_interpolation; }

private:
  bool m_constant = true;
  int m_axis = 0;
  double m_start = 0.0;
  double m_end = 1.0;
  double m_start_value = 0.0; ///< also the constant's value
  double m_end_value = 0.0;
  Interpolation m_interpolation = Interpolation::LINEAR;
};

/// "linear" / "log"; and the reverse, returning false for an unknown name.
std::string_view to_string(Interpolation interpolation);
bool parse_interpolation(std::string_view name, Interpolation& out);

} // namespace framesim::material

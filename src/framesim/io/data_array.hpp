#pragma once
/// A named array of values to attach to a VTK dataset (cell data of a .vti, point data of a .vtu).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <variant>

#include <Eigen/Core>

namespace framesim::io {

/// A view on caller-owned values: `components` numbers per tuple (1 for scalars, 3 for vectors, 9 for
/// tensors), tuples stored contiguously (interleaved: tuple 0's components, then tuple 1's...).
/// The viewed memory must outlive the writer call that uses the array.
struct DataArray {
  using Values = std::variant<std::span<const double>, std::span<const float>, std::span<const std::int32_t>,
                              std::span<const std::uint8_t>>;

  std::string name; ///< shown in ParaView, e.g. "youngs_modulus [Pa]"
  Values values;    ///< tuple_count() * components entries
  int components = 1;

  /// A scalar array viewing `values` (a std::vector, std::span or array of a supported type).
  template <class T>
  static DataArray scalars(std::string name, std::span<const T> values) {
    return DataArray{std::move(name), values, 1};
  }
  /// A 3-vector array viewing `vectors` (Eigen::Vector3d is three contiguous doubles).
  static DataArray vectors(std::string name, std::span<const Eigen::Vector3d> vectors) {
    return DataArray{std::move(name),
                     std::span<const double>(vectors.empty() ? nullptr : vectors.front().data(), 3 * vectors.size()),
                     3};
  }

  /// Number of numbers in the array.
  [[nodiscard]] std::size_t value_count() const {
    return std::visit([](const auto& span) { return span.size(); }, values);
  }
  /// Number of tuples (points or cells) the array describes.
  [[nodiscard]] std::size_t tuple_count() const {
    return components > 0 ? value_count() / static_cast<std::size_t>(components) : 0;
  }
};

} // namespace framesim::io

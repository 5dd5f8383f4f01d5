#pragma once
/// The one reverse lookup from a scene-file name to an enum value, shared by every enum with a to_string().
#include <span>
#include <string_view>

namespace framesim {

/// Sets `out` to the value among `values` whose to_string() (found by argument-dependent lookup) equals `name`.
/// Returns false, leaving `out` unchanged, when no value has that name.
template <class Enum>
bool parse_name(std::string_view name, std::span<const Enum> values, Enum& out) {
  for (const Enum value : values)
    if (name == to_string(value)) {
      out = value;
      return true;
    }
  return false;
}

} // namespace framesim

#pragma once
/// Internal to the Propagator implementation: per-voxel state flags.
#include <cstdint>

namespace framesim::distance::detail {

inline constexpr std::uint8_t REACHED = 1; ///< the voxel is listed in Propagator::reached()
inline constexpr std::uint8_t FROZEN = 2;  ///< fast marching: final for the current pass
inline constexpr std::uint8_t SETTLED = 4; ///< Dijkstra: popped at its current distance (cleared when lowered)

} // namespace framesim::distance::detail

#pragma once
/// The scripted drag of the command-line option `--drag "x,y,z:dx,dy,dz"`: grab the surface point nearest to
/// (x, y, z) and pull it by (dx, dy, dz), for reproducible runs without a mouse.
#include <string_view>

#include <Eigen/Core>

namespace framesim::viewer {

struct DragScript {
  Eigen::Vector3d point;  ///< where to grab, world coordinates in metres
  Eigen::Vector3d offset; ///< how far to pull the grabbed point, metres
};

/// Parses the text of `--drag`: six finite numbers in metres, "x,y,z:dx,dy,dz", whitespace around each number
/// allowed (a leading '+' too). Throws InputError naming the option, quoting `text` and saying what is expected and
/// what was found (no ':', the count of numbers on either side, a field that is not a number or not finite).
DragScript parse_drag_script(std::string_view text);

} // namespace framesim::viewer

#include "core/drag_script.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "framesim/core/error.hpp"

namespace framesim::viewer {
namespace {

[[noreturn]] void fail(std::string_view text, const std::string& found) {
  throw InputError(
      fmt::format("--drag \"{}\": expected \"x,y,z:dx,dy,dz\" (six numbers in metres), got {}", text, found));
}

std::string_view trim(std::string_view s) {
  const std::size_t first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos)
    return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

std::vector<std::string_view> split(std::string_view s, char separator) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t end = s.find(separator, start);
    fields.push_back(s.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos)
      return fields;
    start = end + 1;
  }
}

/// The three numbers of one side of the ':' (`side` is "before" or "after", for the message).
Eigen::Vector3d parse_vector(std::string_view text, std::string_view part, std::string_view side) {
  if (trim(part).empty())
    fail(text, fmt::format("nothing {} ':'", side));
  const std::vector<std::string_view> fields = split(part, ',');
  if (fields.size() != 3)
    fail(text, fmt::format("{} number{} {} ':'", fields.size(), fields.size() == 1 ? "" : "s", side));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const std::string_view field = trim(fields[static_cast<std::size_t>(i)]);
    if (field.empty())
      fail(text, fmt::format("an empty field {} ':'", side));
    // from_chars takes no leading '+'; allow one (but not "+-1").
    const bool plus = field.starts_with('+');
    const std::string_view digits = plus ? field.substr(1) : field;
    double value = 0.0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error == std::errc::result_out_of_range)
      fail(text, fmt::format("\"{}\", which is out of range", field));
    if ((plus && digits.starts_with('-')) || error != std::errc() || end != digits.data() + digits.size())
      fail(text, fmt::format("\"{}\", which is not a number", field));
    if (!std::isfinite(value))
      fail(text, fmt::format("\"{}\", which is not finite", field));
    v[i] = value;
  }
  return v;
}

} // namespace

DragScript parse_drag_script(std::string_view text) {
  const std::vector<std::string_view> parts = split(text, ':');
  if (parts.size() == 1)
    fail(text, "no ':' between the point and the offset");
  if (parts.size() > 2)
    fail(text, fmt::format("{} ':' instead of one", parts.size() - 1));
  return {parse_vector(text, parts[0], "before"), parse_vector(text, parts[1], "after")};
}

} // namespace framesim::viewer

// parse_rebuild_script(): the --rebuild option.
#include <algorithm>
#include <charconv>
#include <vector>

#include <fmt/format.h>

#include "core/rebuild_script.hpp"
#include "framesim/core/error.hpp"

namespace framesim::viewer {

RebuildScript parse_rebuild_script(const std::string& text) {
  const auto fail = [&](const std::string& why) {
    return InputError(
        fmt::format("--rebuild \"{}\": expected \"K:N[:voronoi|shepard|hat|harmonic]\" (rebuild at rendered frame "
                    "K >= 0 with N >= 1 frames): {}",
                    text, why));
  };
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t colon = text.find(':', begin);
    parts.push_back(text.substr(begin, colon == std::string::npos ? std::string::npos : colon - begin));
    if (colon == std::string::npos)
      break;
    begin = colon + 1;
  }
  if (parts.size() < 2 || parts.size() > 3)
    throw fail(fmt::format("{} fields", parts.size()));
  const auto integer = [&](const std::string& field, int lo) {
    int value = 0;
    const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (error != std::errc() || end != field.data() + field.size() || value < lo)
      throw fail(fmt::format("\"{}\" is not an integer >= {}", field, lo));
    return value;
  };
  RebuildScript script;
  script.at_frame = integer(parts[0], 0);
  script.frames = integer(parts[1], 1);
  if (parts.size() == 3) {
    const std::string& type = parts[2];
    const auto it = std::find(SHAPE_FUNCTION_TYPES.begin(), SHAPE_FUNCTION_TYPES.end(), type);
    if (it == SHAPE_FUNCTION_TYPES.end())
      throw fail(fmt::format("unknown shape-function type \"{}\"", type));
    script.shape_type = static_cast<int>(it - SHAPE_FUNCTION_TYPES.begin());
  }
  return script;
}

} // namespace framesim::viewer

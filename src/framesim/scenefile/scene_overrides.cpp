#include "framesim/scenefile/scene_overrides.hpp"

#include <charconv>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::scenefile {

namespace {

std::string type_name(const nlohmann::json& j) {
  switch (j.type()) {
  case nlohmann::json::value_t::string:
    return "a string";
  case nlohmann::json::value_t::boolean:
    return "a boolean";
  default:
    return "a number";
  }
}

/// The JSON pointer of the first `count` components, for messages ("/" for none).
std::string pointer_of(const std::vector<std::string_view>& components, std::size_t count) {
  nlohmann::json::json_pointer pointer; // escapes '~' and '/' as RFC 6901 asks
  for (std::size_t i = 0; i < count; ++i)
    pointer /= std::string(components[i]);
  return count == 0 ? "/" : pointer.to_string();
}

} // namespace

void apply_override(nlohmann::json& document, std::string_view assignment) {
  const auto fail = [assignment](std::string_view message) {
    throw InputError(fmt::format("override '{}': {}", assignment, message));
  };
  const auto equals = assignment.find('=');
  if (equals == std::string_view::npos)
    fail("expected key=value (e.g. analysis.steps=20)");
  const std::string_view path = assignment.substr(0, equals);
  const std::string_view text = assignment.substr(equals + 1);
  if (path.empty())
    fail("the key before '=' is empty");

  std::vector<std::string_view> components;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    components.push_back(path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (components.back().empty())
      fail(fmt::format("empty component in the key '{}'", path));
    if (dot == std::string_view::npos)
      break;
    start = dot + 1;
  }

  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded())
    value = std::string(text);

  nlohmann::json* current = &document;
  for (std::size_t i = 0; i < components.size(); ++i) {
    const std::string_view component = components[i];
    nlohmann::json* next = nullptr;
    if (current->is_null())
      *current = nlohmann::json::object();
    if (current->is_object()) {
      next = &(*current)[std::string(component)];
    } else if (current->is_array()) {
      std::size_t index = 0;
      const auto [end, error] = std::from_chars(component.data(), component.data() + component.size(), index);
      const std::size_t size = current->size();
      const std::string elements = fmt::format("{} element{}", size, size == 1 ? "" : "s");
      if (error != std::errc() || end != component.data() + component.size())
        fail(fmt::format("'{}' is not an index, and {} is an array of {}", component, pointer_of(components, i),
                         elements));
      if (index >= size)
        fail(fmt::format("index {} is out of range: {} is an array of {}", component, pointer_of(components, i),
                         elements));
      next = &(*current)[index];
    } else {
      fail(fmt::format("{} is {} ({}), so it has no member '{}'", pointer_of(components, i), type_name(*current),
                       current->dump(), component));
    }
    current = next;
  }
  *current = std::move(value);
}

} // namespace framesim::scenefile

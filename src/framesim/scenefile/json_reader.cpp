#include "framesim/scenefile/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/edit_distance.hpp"

namespace framesim::scenefile {

namespace {

/// "/" followed by `key` as one RFC 6901 reference token ('~' and '/' escaped by nlohmann's json_pointer).
std::string member_pointer(std::string_view key) {
  return (nlohmann::json::json_pointer() / std::string(key)).to_string();
}

std::string article_type(const nlohmann::json& j) {
  switch (j.type()) {
  case nlohmann::json::value_t::object:
    return "an object";
  case nlohmann::json::value_t::array:
    return "an array";
  case nlohmann::json::value_t::string:
    return "a string";
  case nlohmann::json::value_t::boolean:
    return "a boolean";
  case nlohmann::json::value_t::null:
    return "null";
  default:
    return "a number";
  }
}

/// Parser callback that rejects duplicate object keys (nlohmann silently keeps the last one, which would hide
/// a copy-paste mistake such as two "E" in one material). It tracks the JSON pointer of the value being read.
class DuplicateKeyCheck {
public:
  explicit DuplicateKeyCheck(const std::string& file) : m_file(&file) {}

  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
    case Event::object_start:
      m_levels.push_back(Level{false, 0, {}, {}});
      break;
    case Event::array_start:
      m_levels.push_back(Level{true, 0, {}, {}});
      break;
    case Event::key: {
      Level& top = m_levels.back();
      top.key = parsed.get<std::string>();
      if (std::find(top.keys.begin(), top.keys.end(), top.key) != top.keys.end())
        throw InputError(fmt::format("{}: duplicate key {}: each key may appear once per object", *m_file, pointer()));
      top.keys.push_back(top.key);
      break;
    }
    case Event::object_end:
    case Event::array_end:
      m_levels.pop_back();
      next_element();
      break;
    case Event::value:
      next_element();
      break;
    }
    return true;
  }

private:
  struct Level {
    bool array = false;
    std::size_t index = 0;         // arrays: index of the element being read
    std::string key;               // objects: key of the member being read
    std::vector<std::string> keys; // objects: keys seen so far
  };

  void next_element() {
    if (!m_levels.empty() && m_levels.back().array)
      ++m_levels.back().index;
  }
  std::string pointer() const {
    nlohmann::json::json_pointer out;
    for (const auto& level : m_levels)
      out = level.array ? out / level.index : out / level.key;
    return out.to_string();
  }

  const std::string* m_file;
  std::vector<Level> m_levels;
};

} // namespace

JsonNode::JsonNode(const nlohmann::json& document, std::string file)
    : m_value(&document), m_file(std::make_shared<const std::string>(std::move(file))) {}

JsonNode::JsonNode(const nlohmann::json* value, std::string pointer, std::shared_ptr<const std::string> file)
    : m_value(value), m_pointer(std::move(pointer)), m_file(std::move(file)) {}

std::string JsonNode::where() const {
  return *m_file + ": " + (m_pointer.empty() ? std::string("/") : m_pointer);
}

std::string JsonNode::value_text() const {
  std::string text = m_value->dump();
  constexpr std::size_t MAX_LENGTH = 60;
  if (text.size() > MAX_LENGTH)
    text = text.substr(0, MAX_LENGTH - 3) + "...";
  return text;
}

void JsonNode::fail(std::string_view message) const {
  throw InputError(fmt::format("{}: {}", where(), message));
}

void JsonNode::fail_value(std::string_view message) const {
  throw InputError(fmt::format("{} = {}: {}", where(), value_text(), message));
}

void JsonNode::fail_type(std::string_view expected) const {
  fail_value(fmt::format("expected {}, got {}", expected, article_type(*m_value)));
}

void JsonNode::allow_keys(std::initializer_list<std::string_view> allowed) const {
  if (!m_value->is_object())
    fail_type("an object");
  std::vector<std::string> names(allowed.begin(), allowed.end());
  for (const auto& item : m_value->items()) {
    if (std::find(names.begin(), names.end(), item.key()) != names.end())
      continue;
    std::string list;
    for (const auto& n : names)
      list += (list.empty() ? "" : ", ") + n;
    throw InputError(fmt::format("{}: unknown key {}{}{} (allowed keys: {})", *m_file, m_pointer,
                                 member_pointer(item.key()), did_you_mean(item.key(), names), list));
  }
}

bool JsonNode::has(std::string_view key) const {
  return find(key).has_value();
}

JsonNode JsonNode::at(std::string_view key) const {
  auto member = find(key);
  if (!member)
    fail(fmt::format("missing required key '{}'", key));
  return *member;
}

std::optional<JsonNode> JsonNode::find(std::string_view key) const {
  if (!m_value->is_object())
    fail_type("an object");
  const auto it = m_value->find(std::string(key));
  if (it == m_value->end())
    return std::nullopt;
  return JsonNode(&*it, m_pointer + member_pointer(key), m_file);
}

std::vector<JsonNode> JsonNode::elements() const {
  if (!m_value->is_array())
    fail_type("an array");
  std::vector<JsonNode> out;
  out.reserve(m_value->size());
  for (std::size_t i = 0; i < m_value->size(); ++i)
    out.push_back(JsonNode(&(*m_value)[i], m_pointer + "/" + std::to_string(i), m_file));
  return out;
}

double JsonNode::number() const {
  if (!m_value->is_number())
    fail_type("a number");
  const double v = m_value->get<double>();
  require(std::isfinite(v), "expected a finite number");
  return v;
}

double JsonNode::angle_degrees() const {
  const double degrees = number();
  require(std::abs(degrees) <= MAX_ANGLE_DEGREES, "an angle in degrees must be within ±1e6 (2,777 turns)");
  return degrees * std::numbers::pi / 180.0;
}

std::int64_t JsonNode::integer() const {
  if (m_value->is_number_unsigned()) {
    const auto u = m_value->get<std::uint64_t>();
    require(u <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()), "integer too large");
    return static_cast<std::int64_t>(u);
  }
  if (m_value->is_number_integer())
    return m_value->get<std::int64_t>();
  if (m_value->is_number_float()) {
    const double v = m_value->get<double>();
    // Below 4.6e18 (< 2^62) the conversion stays well inside int64.
    if (std::isfinite(v) && std::floor(v) == v && std::abs(v) < 4.6e18)
      return static_cast<std::int64_t>(v);
  }
  fail_type("an integer");
}

std::int64_t JsonNode::integer_in(std::int64_t lo, std::int64_t hi) const {
  const std::int64_t v = integer();
  require(v >= lo && v <= hi, fmt::format("must be an integer in [{}, {}]", lo, hi));
  return v;
}

std::uint64_t JsonNode::unsigned_integer() const {
  if (m_value->is_number_unsigned())
    return m_value->get<std::uint64_t>();
  const std::int64_t v = integer();
  require(v >= 0, "must be a non-negative integer");
  return static_cast<std::uint64_t>(v);
}

bool JsonNode::boolean() const {
  if (!m_value->is_boolean())
    fail_type("a boolean (true or false)");
  return m_value->get<bool>();
}

std::string JsonNode::string() const {
  if (!m_value->is_string())
    fail_type("a string");
  return m_value->get<std::string>();
}

std::string JsonNode::choice(std::initializer_list<std::string_view> allowed) const {
  std::string value = string();
  std::vector<std::string> names(allowed.begin(), allowed.end());
  if (std::find(names.begin(), names.end(), value) != names.end())
    return value;
  std::string list;
  for (const auto& n : names)
    list += (list.empty() ? "\"" : ", \"") + n + "\"";
  fail_value(fmt::format("unknown value; allowed: {}{}", list, did_you_mean(value, names)));
}

Eigen::Vector3d JsonNode::vector3() const {
  if (!m_value->is_array() || m_value->size() != 3)
    fail_type("an array of 3 numbers [x, y, z]");
  Eigen::Vector3d v;
  const auto items = elements();
  for (int k = 0; k < 3; ++k)
    v[k] = items[static_cast<std::size_t>(k)].number();
  return v;
}

Eigen::Vector3d JsonNode::scalar_or_vector3() const {
  if (m_value->is_number())
    return Eigen::Vector3d::Constant(number());
  if (!m_value->is_array())
    fail_type("a number or an array of 3 numbers");
  return vector3();
}

double JsonNode::number_or(std::string_view key, double fallback) const {
  const auto member = find(key);
  return member ? member->number() : fallback;
}

bool JsonNode::boolean_or(std::string_view key, bool fallback) const {
  const auto member = find(key);
  return member ? member->boolean() : fallback;
}

std::string JsonNode::string_or(std::string_view key, std::string fallback) const {
  const auto member = find(key);
  return member ? member->string() : std::move(fallback);
}

nlohmann::json parse_json(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text, DuplicateKeyCheck(file));
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based offset of the last character read; turn it into a line and column ourselves.
    const std::size_t offset = std::min<std::size_t>(e.byte, text.size());
    std::size_t line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i + 1 < offset; ++i)
      if (text[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    const std::size_t column = offset > line_start ? offset - line_start : 1;
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 3, column 5: <reason>".
    std::string reason = e.what();
    const auto at = reason.find("parse error");
    if (at != std::string::npos) {
      const auto colon = reason.find(": ", at);
      if (colon != std::string::npos)
        reason = reason.substr(colon + 2);
    }
    throw InputError(fmt::format("{}:{}:{}: malformed JSON: {}", file, line, column, reason));
  }
}

} // namespace framesim::scenefile

#pragma once
/// Typed access to a parsed JSON document that reports bad input by file and JSON pointer.
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace framesim::scenefile {

/// One value of a JSON document together with where it is: the file name (for messages) and its JSON
/// pointer (RFC 6901, "/materials/1/E"). Every accessor checks the type and throws framesim::InputError with
/// "<file>: <pointer>: <what is wrong>" (plus " = <value>" where a value is at fault), so callers read the
/// scene in the natural order and never format an error by hand. The node refers to the document, which must
/// outlive it.
class JsonNode {
public:
  /// The root of `document`, read from `file` (used only in messages).
  JsonNode(const nlohmann::json& document, std::string file);

  [[nodiscard]] const nlohmann::json& json() const { return *m_value; }
  /// JSON pointer of this value; "" for the root.
  [[nodiscard]] const std::string& pointer() const { return m_pointer; }
  /// "<file>: <pointer>" ("<file>: /" for the root), the prefix of every message about this value.
  [[nodiscard]] std::string where() const;
  /// The value as compact JSON, shortened to about 60 characters.
  [[nodiscard]] std::string value_text() const;

  /// Throws InputError "<file>: <pointer>: <message>".
  [[noreturn]] void fail(std::string_view message) const;
  /// Throws InputError "<file>: <pointer> = <value>: <message>".
  [[noreturn]] void fail_value(std::string_view message) const;
  /// fail_value(rule) unless `ok`.
  void require(bool ok, std::string_view rule) const {
    if (!ok)
      fail_value(rule);
  }

  // Objects.
  /// Checks this is an object whose keys are all in `allowed`; an unknown key is reported with its pointer and
  /// the closest allowed key ("unknown key /frames/cout; did you mean 'count'?").
  void allow_keys(std::initializer_list<std::string_view> allowed) const;
  [[nodiscard]] bool is_object() const { return m_value->is_object(); }
  [[nodiscard]] bool is_boolean() const { return m_value->is_boolean(); }
  [[nodiscard]] bool has(std::string_view key) const;
  /// The member `key`; throws if this is not an object or `key` is missing.
  [[nodiscard]] JsonNode at(std::string_view key) const;
  /// The member `key`, or nothing when absent (throws if this is not an object).
  [[nodiscard]] std::optional<JsonNode> find(std::string_view key) const;

  // Arrays.
  /// The elements of this array, in order.
  [[nodiscard]] std::vector<JsonNode> elements() const;

  // Scalars; each checks the type.
  [[nodiscard]] double number() const;
  /// A whole number (an integral floating-point literal such as 8.0 is accepted).
  [[nodiscard]] std::int64_t integer() const;
  /// A whole number in [lo, hi], reported with the allowed range otherwise.
  [[nodiscard]] std::int64_t integer_in(std::int64_t lo, std::int64_t hi) const;
  [[nodiscard]] std::uint64_t unsigned_integer() const;
  [[nodiscard]] bool boolean() const;
  [[nodiscard]] std::string string() const;
  /// A string among `allowed`; otherwise lists them and suggests the closest.
  [[nodiscard]] std::string choice(std::initializer_list<std::string_view> allowed) const;
  /// An angle given in degrees, |angle| <= MAX_ANGLE_DEGREES, returned in radians. Larger values are typos: beyond
  /// about 10³⁰⁶ degrees the conversion overflows to ±inf, and a rotation of it has no finite matrix.
  [[nodiscard]] double angle_degrees() const;
  static constexpr double MAX_ANGLE_DEGREES = 1e6; ///< 2,777 turns
  /// An array of three numbers.
  [[nodiscard]] Eigen::Vector3d vector3() const;
  /// A number v (meaning [v, v, v]) or an array of three numbers.
  [[nodiscard]] Eigen::Vector3d scalar_or_vector3() const;

  // Optional members with defaults (throw on a wrong type when present).
  [[nodiscard]] double number_or(std::string_view key, double fallback) const;
  [[nodiscard]] bool boolean_or(std::string_view key, bool fallback) const;
  [[nodiscard]] std::string string_or(std::string_view key, std::string fallback) const;

private:
  JsonNode(const nlohmann::json* value, std::string pointer, std::shared_ptr<const std::string> file);
  [[noreturn]] void fail_type(std::string_view expected) const;

  const nlohmann::json* m_value;
  std::string m_pointer;
  std::shared_ptr<const std::string> m_file;
};

/// Parses `text` as JSON; malformed input throws InputError "<file>:<line>:<column>: malformed JSON: <reason>".
nlohmann::json parse_json(const std::string& text, const std::string& file);

} // namespace framesim::scenefile

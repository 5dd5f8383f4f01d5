#pragma once
/// The header of a MetaImage (.mha / .mhd) file: its "Key = Value" lines parsed into entries by meaning, and the
/// typed readers of an entry's value. Used by metaimage.cpp only; every failure is an InputError naming the file
/// and, for a bad value, its line.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace framesim::io::detail {

/// What a header key means; synonyms (Offset, Position, Origin) share one.
enum class Role {
  OBJECT_TYPE,
  NDIMS,
  DIM_SIZE,
  ELEMENT_SPACING,
  ELEMENT_SIZE,
  OFFSET,
  TRANSFORM,
  ELEMENT_TYPE,
  BYTE_ORDER_MSB,
  CHANNELS,
  BINARY_DATA,
  COMPRESSED,
  COMPRESSED_SIZE,
  HEADER_SIZE,
  EXACT_ORIGIN,
  EXACT_SPACING,
  DATA_FILE,
  IGNORED,
};

struct Entry {
  std::string key; ///< as spelled in the file
  std::string value;
  int line = 0;
};

struct Header {
  std::map<Role, Entry> entries;
  std::string bytes;          ///< the whole header file (for LOCAL data, the data too)
  std::size_t data_start = 0; ///< offset in `bytes` just after the ElementDataFile line
};

/// Throws the InputError "MetaImage file '<path>': <what>".
[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what);

/// Lower-case copy of `s` (MetaImage keys and enumerated values are case-insensitive).
std::string lower(std::string_view s);

/// The bytes of `file` (`what` names it in messages about `header`, the file that refers to it).
std::string read_whole_file(const std::filesystem::path& file, const std::filesystem::path& header, const char* what);

/// Parses the header up to and including ElementDataFile (the last key by MetaIO's rules); unknown keys are
/// logged at debug level and skipped, repeated keys are errors.
Header parse_header(const std::filesystem::path& path);

/// The entry of `role`, or an error naming `key` as missing.
const Entry& required(const Header& h, Role role, const char* key, const std::filesystem::path& path);

/// The entry of `role`, or nullptr.
const Entry* find_entry(const Header& h, Role role);

/// Throws an error naming the entry's line, key and value, and what is `allowed`.
[[noreturn]] void bad_value(const std::filesystem::path& path, const Entry& e, const std::string& allowed);

/// Exactly `count` finite numbers.
std::vector<double> numbers(const Entry& e, std::size_t count, const std::filesystem::path& path);

/// Exactly `count` integers.
std::vector<std::int64_t> integers(const Entry& e, std::size_t count, const std::filesystem::path& path);

/// True/False (or 1/0), any case.
bool boolean(const Entry& e, const std::filesystem::path& path);

} // namespace framesim::io::detail

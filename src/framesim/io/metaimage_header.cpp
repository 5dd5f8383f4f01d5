#include "framesim/io/metaimage_header.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"

namespace framesim::io::detail {
namespace {

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  };
  while (!s.empty() && is_space(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && is_space(s.back()))
    s.remove_suffix(1);
  return s;
}

/// A header line shown in a message: at most 60 characters, non-printable bytes replaced by '?'.
std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 60))
    out.push_back(std::isprint(static_cast<unsigned char>(c)) != 0 ? c : '?');
  if (s.size() > 60)
    out += "...";
  return out;
}

std::vector<std::string_view> tokens(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t'))
      ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t')
      ++j;
    if (j > i)
      out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::optional<Role> role_of(const std::string& lower_key) {
  static const std::map<std::string, Role> roles = {
      {"objecttype", Role::OBJECT_TYPE},
      {"ndims", Role::NDIMS},
      {"dimsize", Role::DIM_SIZE},
      {"elementspacing", Role::ELEMENT_SPACING},
      {"elementsize", Role::ELEMENT_SIZE},
      {"offset", Role::OFFSET},
      {"position", Role::OFFSET},
      {"origin", Role::OFFSET},
      {"transformmatrix", Role::TRANSFORM},
      {"orientation", Role::TRANSFORM},
      {"rotation", Role::TRANSFORM},
      {"elementtype", Role::ELEMENT_TYPE},
      {"elementbyteordermsb", Role::BYTE_ORDER_MSB},
      {"binarydatabyteordermsb", Role::BYTE_ORDER_MSB},
      {"elementnumberofchannels", Role::CHANNELS},
      {"binarydata", Role::BINARY_DATA},
      {"compresseddata", Role::COMPRESSED},
      {"compresseddatasize", Role::COMPRESSED_SIZE},
      {"headersize", Role::HEADER_SIZE},
      {"framesimorigin", Role::EXACT_ORIGIN},
      {"framesimspacing", Role::EXACT_SPACING},
      {"elementdatafile", Role::DATA_FILE},
      // Known keys that do not change the voxels or the grid.
      {"anatomicalorientation", Role::IGNORED},
      {"centerofrotation", Role::IGNORED},
      {"comment", Role::IGNORED},
      {"objectsubtype", Role::IGNORED},
      {"name", Role::IGNORED},
      {"id", Role::IGNORED},
      {"parentid", Role::IGNORED},
      {"modality", Role::IGNORED},
      {"elementmin", Role::IGNORED},
      {"elementmax", Role::IGNORED},
      {"color", Role::IGNORED},
      {"acquisitiondate", Role::IGNORED},
  };
  const auto it = roles.find(lower_key);
  return it != roles.end() ? std::optional<Role>(it->second) : std::nullopt;
}

} // namespace

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(fmt::format("MetaImage file '{}': {}", path.string(), what));
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// ---------------------------------------------------------------------------------------------- header

std::string read_whole_file(const std::filesystem::path& file, const std::filesystem::path& header, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    fail(header, fmt::format("{} '{}' does not exist", what, file.string()));
  if (!std::filesystem::is_regular_file(file, ec))
    fail(header, fmt::format("{} '{}' is not a regular file", what, file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in)
    fail(header, fmt::format("cannot open {} '{}'", what, file.string()));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    fail(header, fmt::format("cannot read {} '{}'", what, file.string()));
  return bytes;
}

Header parse_header(const std::filesystem::path& path) {
  Header h;
  h.bytes = read_whole_file(path, path, "header");
  std::size_t pos = 0;
  int line_number = 0;
  while (pos < h.bytes.size()) {
    const std::size_t newline = h.bytes.find('\n', pos);
    const std::size_t end = newline == std::string::npos ? h.bytes.size() : newline;
    const std::string_view line = trim(std::string_view(h.bytes).substr(pos, end - pos));
    pos = newline == std::string::npos ? h.bytes.size() : newline + 1;
    ++line_number;
    if (line.empty())
      continue;
    const std::size_t eq = line.find('=');
    const std::string_view key = eq == std::string_view::npos ? line : trim(line.substr(0, eq));
    const bool key_ok = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
    });
    if (eq == std::string_view::npos || !key_ok)
      fail(path, fmt::format("line {} is not a 'Key = Value' header line: \"{}\"", line_number, printable(line)));
    Entry entry{std::string(key), std::string(trim(line.substr(eq + 1))), line_number};
    const auto role = role_of(lower(entry.key));
    if (!role) {
      logger().debug("MetaImage file '{}': line {}: ignoring unknown key {}", path.string(), line_number, entry.key);
      continue;
    }
    if (*role == Role::IGNORED)
      continue;
    if (const auto it = h.entries.find(*role); it != h.entries.end())
      fail(path,
           fmt::format("line {}: {} repeats {} of line {}", line_number, entry.key, it->second.key, it->second.line));
    h.entries.emplace(*role, entry);
    if (*role == Role::DATA_FILE) {
      h.data_start = pos;
      return h; // MetaIO: ElementDataFile is the last key; what follows is data (LOCAL) or ignored
    }
  }
  fail(path, "missing required key ElementDataFile (it must be the last header key)");
}

const Entry& required(const Header& h, Role role, const char* key, const std::filesystem::path& path) {
  const auto it = h.entries.find(role);
  if (it == h.entries.end())
    fail(path, fmt::format("missing required key {}", key));
  return it->second;
}

const Entry* find_entry(const Header& h, Role role) {
  const auto it = h.entries.find(role);
  return it != h.entries.end() ? &it->second : nullptr;
}

[[noreturn]] void bad_value(const std::filesystem::path& path, const Entry& e, const std::string& allowed) {
  fail(path, fmt::format("line {}: {} = \"{}\": {}", e.line, e.key, printable(e.value), allowed));
}

std::vector<double> numbers(const Entry& e, std::size_t count, const std::filesystem::path& path) {
  const auto words = tokens(e.value);
  if (words.size() != count)
    bad_value(path, e, fmt::format("expected {} numbers, got {}", count, words.size()));
  std::vector<double> out;
  for (std::string_view w : words) {
    if (w.size() > 1 && w.front() == '+')
      w.remove_prefix(1);
    double x = 0.0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(x))
      bad_value(path, e, fmt::format("\"{}\" is not a finite number", printable(w)));
    out.push_back(x);
  }
  return out;
}

std::vector<std::int64_t> integers(const Entry& e, std::size_t count, const std::filesystem::path& path) {
  const auto words = tokens(e.value);
  if (words.size() != count)
    bad_value(path, e, fmt::format("expected {} integers, got {}", count, words.size()));
  std::vector<std::int64_t> out;
  for (std::string_view w : words) {
    if (w.size() > 1 && w.front() == '+')
      w.remove_prefix(1);
    std::int64_t x = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec != std::errc() || end != w.data() + w.size())
      bad_value(path, e, fmt::format("\"{}\" is not an integer", printable(w)));
    out.push_back(x);
  }
  return out;
}

bool boolean(const Entry& e, const std::filesystem::path& path) {
  const std::string v = lower(e.value);
  if (v == "true" || v == "1")
    return true;
  if (v == "false" || v == "0")
    return false;
  bad_value(path, e, "expected True or False");
}

} // namespace framesim::io::detail

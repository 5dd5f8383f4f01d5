#include "framesim/core/memory.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <unistd.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"

namespace framesim {

namespace {

std::atomic<std::size_t> g_limit{0};

/// The first number in `path` (a cgroup file), or nullopt ("max", missing).
std::optional<double> read_number(const char* path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max")
    return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (ec != std::errc() || end != word.data() + word.size())
    return std::nullopt;
  return value;
}

} // namespace

std::optional<std::size_t> available_memory() {
  std::optional<double> available;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kib = 0.0;
  std::string unit;
  while (meminfo >> key >> kib >> unit)
    if (key == "MemAvailable:") {
      available = kib * 1024.0;
      break;
    }
  const std::optional<double> max = read_number("/sys/fs/cgroup/memory.max");
  const std::optional<double> current = read_number("/sys/fs/cgroup/memory.current");
  if (max && current) {
    const double room = std::max(*max - *current, 0.0);
    available = available ? std::min(*available, room) : room;
  }
  if (!available)
    return std::nullopt;
  return static_cast<std::size_t>(*available);
}

std::size_t resident_memory() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages_total = 0;
  std::size_t pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident))
    return 0;
  return pages_resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

void set_memory_limit(std::size_t bytes) {
  g_limit = bytes;
}

std::size_t memory_limit() {
  return g_limit;
}

std::size_t parse_memory_size(std::string_view text, std::string_view where) {
  const auto bad = [&] {
    return InputError(fmt::format("{}: '{}' is not a memory size (a number of bytes, or with K, M, G or T: "
                                  "\"8G\", \"512M\")",
                                  where, text));
  };
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || !std::isfinite(value) || value <= 0.0)
    throw bad();
  std::string suffix(end, text.data() + text.size());
  for (char& c : suffix)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (suffix.ends_with("IB"))
    suffix.erase(suffix.size() - 2);
  else if (suffix.ends_with("B"))
    suffix.erase(suffix.size() - 1);
  const std::string_view units = "KMGT";
  double scale = 1.0;
  if (suffix.size() == 1 && units.find(suffix[0]) != std::string_view::npos)
    scale = std::pow(1024.0, static_cast<double>(units.find(suffix[0]) + 1));
  else if (!suffix.empty())
    throw bad();
  const double bytes = value * scale;
  if (bytes < 1.0 || bytes > 1e18)
    throw bad();
  return static_cast<std::size_t>(bytes);
}

std::string format_bytes(double bytes) {
  if (bytes >= 1e12)
    return fmt::format("{:.3g} TB", bytes / 1e12);
  if (bytes >= 1e9)
    return fmt::format("{:.3g} GB", bytes / 1e9);
  if (bytes >= 1e6)
    return fmt::format("{:.3g} MB", bytes / 1e6);
  return fmt::format("{:.3g} kB", bytes / 1e3);
}

void require_memory(std::string_view what, double bytes, std::string_view advice) {
  const std::size_t resident = resident_memory();
  logger().debug("memory: {} needs about {} ({:.0f} bytes); resident now {} ({} bytes)", what, format_bytes(bytes),
                 bytes, format_bytes(static_cast<double>(resident)), resident);
  const std::size_t limit = memory_limit();
  if (limit > 0 && static_cast<double>(resident) + bytes > static_cast<double>(limit))
    throw InputError(fmt::format("{} needs about {} on top of the {} in use, more than --max-memory {} allows; {}",
                                 what, format_bytes(bytes), format_bytes(static_cast<double>(resident)),
                                 format_bytes(static_cast<double>(limit)), advice));
  const std::optional<std::size_t> available = available_memory();
  if (available && bytes > static_cast<double>(*available))
    throw InputError(fmt::format("{} needs about {}, more than the {} this machine has available; {}", what,
                                 format_bytes(bytes), format_bytes(static_cast<double>(*available)), advice));
}

} // namespace framesim

#include "framesim/output/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <string_view>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/atomic_file.hpp"

namespace framesim::output {

namespace {

constexpr std::string_view MAGIC = "framesim checkpoint 2\n";

/// FNV-1a, 64 bits, continued from `hash`.
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash = 14695981039346656037ULL) {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;
  }
  return hash;
}

void put_u64(std::string& out, std::uint64_t value) {
  char bytes[sizeof value];
  std::memcpy(bytes, &value, sizeof value);
  out.append(bytes, sizeof value);
}

void put_vector(std::string& out, const Eigen::VectorXd& v) {
  put_u64(out, static_cast<std::uint64_t>(v.size()));
  if (v.size() > 0)
    out.append(reinterpret_cast<const char*>(v.data()), static_cast<std::size_t>(v.size()) * sizeof(double));
}

/// Reads the fields of a checkpoint's bytes in order; every read past the end is a truncated file.
class Reader {
public:
  Reader(std::string_view bytes, const std::filesystem::path& file) : m_bytes(bytes), m_file(file) {}
  std::uint64_t u64() {
    std::uint64_t value = 0;
    std::memcpy(&value, take(sizeof value).data(), sizeof value);
    return value;
  }
  std::string_view take(std::size_t n) {
    if (n > m_bytes.size() - m_at)
      throw InputError(fmt::format("'{}': the checkpoint is truncated", m_file.string()));
    const std::string_view part = m_bytes.substr(m_at, n);
    m_at += n;
    return part;
  }
  Eigen::VectorXd vector() {
    const std::uint64_t n = u64();
    if (n > (m_bytes.size() - m_at) / sizeof(double))
      throw InputError(fmt::format("'{}': the checkpoint is truncated", m_file.string()));
    Eigen::VectorXd v(static_cast<Eigen::Index>(n));
    const std::string_view bytes = take(n * sizeof(double));
    if (n > 0) // an empty vector has no data pointer: memcpy must not see it
      std::memcpy(v.data(), bytes.data(), bytes.size());
    return v;
  }
  [[nodiscard]] std::size_t at() const { return m_at; }

private:
  std::string_view m_bytes;
  const std::filesystem::path& m_file;
  std::size_t m_at = 0;
};

} // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& directory) {
  return directory / "checkpoint.bin";
}

std::uint64_t scene_fingerprint(const std::filesystem::path& scene, const std::vector<std::string>& overrides) {
  std::ifstream in(scene, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("cannot read scene '{}'", scene.string()));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint64_t hash = fnv1a(text);
  for (const std::string& o : overrides) {
    hash = fnv1a(std::string_view("\n--set ", 7), hash);
    hash = fnv1a(o, hash);
  }
  return hash;
}

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  nlohmann::json meta;
  meta["scene"] = c.scene.string();
  meta["overrides"] = c.overrides;
  meta["scene_hash"] = fmt::format("{:016x}", c.scene_hash);
  meta["steps"] = c.steps;
  meta["every"] = c.every;
  meta["step"] = c.state.step;
  meta["step_base"] = c.state.step_base;
  meta["stats"] = c.stats;
  const std::string json = meta.dump();

  std::string bytes(MAGIC);
  put_u64(bytes, json.size());
  bytes += json;
  // Times as raw doubles: JSON would round-trip them too, but the state must be exact by construction.
  Eigen::VectorXd times(2);
  times << c.state.time, c.state.time_base;
  put_vector(bytes, times);
  put_vector(bytes, c.state.q);
  put_vector(bytes, c.state.q_previous);
  put_vector(bytes, c.state.v);
  put_u64(bytes, fnv1a(bytes));

  io::AtomicFile out(file);
  out.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.commit();
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("'{}': no checkpoint to resume from (a run writes one every --checkpoint-every "
                                 "steps)",
                                 file.string()));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.compare(0, MAGIC.size(), MAGIC) != 0)
    throw InputError(fmt::format("'{}' is not a framesim checkpoint of this version", file.string()));
  if (bytes.size() < MAGIC.size() + 2 * sizeof(std::uint64_t))
    throw InputError(fmt::format("'{}': the checkpoint is truncated", file.string()));
  const std::string_view body(bytes.data(), bytes.size() - sizeof(std::uint64_t));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + body.size(), sizeof stored);
  if (stored != fnv1a(body))
    throw InputError(fmt::format("'{}': the checkpoint is corrupt (checksum mismatch)", file.string()));

  Reader r(body, file);
  r.take(MAGIC.size());
  const std::uint64_t json_size = r.u64();
  Checkpoint c;
  try {
    const nlohmann::json meta = nlohmann::json::parse(r.take(json_size));
    c.scene = meta.at("scene").get<std::string>();
    c.overrides = meta.at("overrides").get<std::vector<std::string>>();
    c.scene_hash = std::stoull(meta.at("scene_hash").get<std::string>(), nullptr, 16);
    c.steps = meta.at("steps").get<int>();
    c.every = meta.at("every").get<int>();
    c.state.step = meta.at("step").get<int>();
    c.state.step_base = meta.at("step_base").get<int>();
    c.stats = meta.at("stats");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("'{}': the checkpoint's metadata is unreadable: {}", file.string(), e.what()));
  }
  const Eigen::VectorXd times = r.vector();
  if (times.size() != 2)
    throw InputError(fmt::format("'{}': the checkpoint's times are malformed", file.string()));
  c.state.time = times[0];
  c.state.time_base = times[1];
  c.state.q = r.vector();
  c.state.q_previous = r.vector();
  c.state.v = r.vector();
  if (r.at() != body.size())
    throw InputError(fmt::format("'{}': the checkpoint has trailing bytes", file.string()));
  return c;
}

} // namespace framesim::output

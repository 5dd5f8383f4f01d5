#pragma once
/// Result files that a crash or a kill never leaves half written.
#include <filesystem>

#include "framesim/io/output_stream.hpp"

namespace framesim::io {

/// A file written under a temporary name beside its final path and renamed onto it by commit(): a process killed at
/// any moment (SIGKILL included) leaves the previous version of the file, or none, or the complete new one, never a
/// truncated one (rename(2) replaces the name atomically on one file system). Without commit() the temporary file is
/// removed by the destructor, so an exception while writing leaves no stray file either; only a kill between open
/// and commit can leave `NAME.partial-PID`, which no reader of results looks at.
class AtomicFile {
public:
  /// Creates the temporary file for binary writing (a new file: a link or file already at that name is removed,
  /// never followed); throws InputError naming `path` when it cannot. commit()'s rename replaces a symbolic link
  /// at `path` itself, so a result never goes through a link.
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  [[nodiscard]] std::ostream& stream() { return m_out; }
  [[nodiscard]] const std::filesystem::path& path() const { return m_path; }
  /// Flushes, closes and renames onto path(); throws InputError naming it on a write error (disk full).
  void commit();

  /// The temporary name of `path` for this process: `NAME.partial-PID` in the same directory.
  [[nodiscard]] static std::filesystem::path temporary_path(const std::filesystem::path& path);

private:
  std::filesystem::path m_path;
  std::filesystem::path m_temporary;
  OutputStream m_out;
  bool m_committed = false;
};

} // namespace framesim::io

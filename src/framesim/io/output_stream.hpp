#pragma once
/// Result files opened without following symbolic links: a link planted at a result's name (or its temporary
/// name) never redirects a write out of the output folder.
#include <ext/stdio_filebuf.h>

#include <filesystem>
#include <memory>
#include <ostream>

namespace framesim::io {

/// An output file stream on open(2) with O_NOFOLLOW: the file is created with the user's permissions (0666 less
/// the umask), and a symbolic link at its name is refused with an InputError naming it instead of followed.
class OutputStream : public std::ostream {
public:
  enum class Mode {
    CREATE_NEW, ///< the name must not exist (O_EXCL): a temporary file
    TRUNCATE,   ///< created or emptied
    APPEND,     ///< created or continued at its end
  };
  OutputStream();
  OutputStream(const std::filesystem::path& path, Mode mode);
  OutputStream(const OutputStream&) = delete;
  OutputStream& operator=(const OutputStream&) = delete;
  ~OutputStream() override;

  /// Opens `path`; throws InputError naming it when it cannot (a symbolic link, a missing folder, permissions).
  void open(const std::filesystem::path& path, Mode mode);
  /// Flushes and closes; false when a write or the close failed (disk full). Nothing to close: true.
  bool close();
  [[nodiscard]] bool is_open() const { return m_buffer != nullptr; }

private:
  std::unique_ptr<__gnu_cxx::stdio_filebuf<char>> m_buffer;
};

/// Throws InputError when `path` does not lie below `root` as written, or exists and is a symbolic link whose
/// target lies outside `root` (both resolved): the folders a run creates inside its output folder never lead out
/// of it.
void require_inside(const std::filesystem::path& root, const std::filesystem::path& path);

} // namespace framesim::io

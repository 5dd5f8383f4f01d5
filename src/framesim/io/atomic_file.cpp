#include "framesim/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

#include <unistd.h>

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::io {

std::filesystem::path AtomicFile::temporary_path(const std::filesystem::path& path) {
  std::filesystem::path temporary = path;
  temporary += fmt::format(".partial-{}", static_cast<long>(::getpid()));
  return temporary;
}

AtomicFile::AtomicFile(std::filesystem::path path) : m_path(std::move(path)), m_temporary(temporary_path(m_path)) {
  std::error_code ignored;
  std::filesystem::remove(m_temporary, ignored); // a stale one (a killed process of the same PID), or a planted link
  m_out.open(m_temporary, OutputStream::Mode::CREATE_NEW);
}

AtomicFile::~AtomicFile() {
  if (m_committed)
    return;
  (void)m_out.close();
  std::error_code ignored;
  std::filesystem::remove(m_temporary, ignored);
}

void AtomicFile::commit() {
  FRAMESIM_CHECK(!m_committed, "'{}' committed twice", m_path.string());
  if (!m_out.close())
    throw InputError(fmt::format("error while writing '{}' (disk full?)", m_path.string()));
  std::error_code ec;
  std::filesystem::rename(m_temporary, m_path, ec);
  if (ec)
    throw InputError(fmt::format("cannot write '{}': {}", m_path.string(), ec.message()));
  m_committed = true;
}

} // namespace framesim::io

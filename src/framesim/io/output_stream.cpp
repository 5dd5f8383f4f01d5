#include "framesim/io/output_stream.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::io {

OutputStream::OutputStream() : std::ostream(nullptr) {}

OutputStream::OutputStream(const std::filesystem::path& path, Mode mode) : std::ostream(nullptr) {
  open(path, mode);
}

OutputStream::~OutputStream() {
  (void)close();
}

void OutputStream::open(const std::filesystem::path& path, Mode mode) {
  (void)close();
  int flags = O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC;
  switch (mode) {
  case Mode::CREATE_NEW:
    flags |= O_EXCL;
    break;
  case Mode::TRUNCATE:
    flags |= O_TRUNC;
    break;
  case Mode::APPEND:
    flags |= O_APPEND;
    break;
  }
  const int fd = ::open(path.c_str(), flags, 0666);
  if (fd < 0) {
    const int error = errno;
    if (error == ELOOP)
      throw InputError(fmt::format("'{}' is a symbolic link: results are written to regular files only, never "
                                   "through a link",
                                   path.string()));
    throw InputError(fmt::format("cannot open '{}' for writing: {}", path.string(), std::strerror(error)));
  }
  m_buffer = std::make_unique<__gnu_cxx::stdio_filebuf<char>>(fd, std::ios::out | std::ios::binary);
  rdbuf(m_buffer.get());
  clear();
}

bool OutputStream::close() {
  if (!m_buffer)
    return true;
  flush();
  bool ok = !fail();
  if (m_buffer->close() == nullptr)
    ok = false;
  rdbuf(nullptr); // leaves the stream bad: nothing more can be written to it
  m_buffer.reset();
  return ok;
}

void require_inside(const std::filesystem::path& root, const std::filesystem::path& path) {
  const std::filesystem::path relative = path.lexically_normal().lexically_relative(root.lexically_normal());
  if (relative.empty() || relative == "." || *relative.begin() == "..")
    throw InputError(fmt::format("'{}' is not inside the output folder '{}'", path.string(), root.string()));
  std::error_code ec;
  if (!std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec)))
    return;
  const std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
  const std::filesystem::path base = std::filesystem::weakly_canonical(root, ec);
  const auto mismatch = std::mismatch(base.begin(), base.end(), target.begin(), target.end());
  if (ec || mismatch.first != base.end())
    throw InputError(fmt::format("'{}' is a symbolic link to '{}', outside the output folder '{}': results are "
                                 "never written through it",
                                 path.string(), target.string(), root.string()));
}

} // namespace framesim::io

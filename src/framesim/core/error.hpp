#pragma once
/// Error types and always-on checks shared by every stage.
///
/// Three kinds of failure (docs/conventions.md, "Errors"): programmer errors trip FRAMESIM_CHECK, bad user input
/// throws InputError with a message naming the file, JSON pointer or value, and numerical trouble is
/// returned in a report by the solver that met it.
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace framesim {

/// Bad user input: a malformed or unreadable file, an unknown key, a value out of range.
/// The message is meant for the user and must say where (file, JSON pointer, line) and what is allowed.
class InputError : public std::runtime_error {
public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// A broken internal invariant (a bug in framesim or a violated precondition of a library call).
class InternalError : public std::logic_error {
public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

namespace detail {
[[noreturn]] void check_failed(const char* expression, const char* file, int line, const std::string& message);
} // namespace detail

} // namespace framesim

/// Always-on check: throws framesim::InternalError naming the expression, the place and the message
/// (a fmt format string with arguments, so the failing values can be printed).
#define FRAMESIM_CHECK(condition, ...)                                                                                 \
  do {                                                                                                                 \
    if (!(condition)) [[unlikely]]                                                                                     \
      ::framesim::detail::check_failed(#condition, __FILE__, __LINE__, ::fmt::format(__VA_ARGS__));                    \
  } while (false)

/// Debug-only variant for hot loops; compiled out when NDEBUG is defined.
#ifdef NDEBUG
#define FRAMESIM_DCHECK(condition, ...)                                                                                \
  do {                                                                                                                 \
  } while (false)
#else
#define FRAMESIM_DCHECK(condition, ...) FRAMESIM_CHECK(condition, __VA_ARGS__)
#endif

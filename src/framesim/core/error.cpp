#include "framesim/core/error.hpp"

namespace framesim::detail {

void check_failed(const char* expression, const char* file, int line, const std::string& message) {
  throw InternalError(
      fmt::format("{}:{}: check failed: {}{}{}", file, line, expression, message.empty() ? "" : ": ", message));
}

} // namespace framesim::detail

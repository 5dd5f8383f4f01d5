#include "framesim/io/tick_labels.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace framesim::io {

double Step::tick(double i) const {
  const double p = std::pow(10.0, std::abs(exponent));
  return exponent >= 0 ? i * mantissa * p : i * mantissa / p;
}

Step step_at_least(double raw) {
  Step s{1, static_cast<int>(std::floor(std::log10(raw))) - 1};
  while (s.value() < raw * (1.0 - 1e-9))
    s = s.next();
  return s;
}

int exponent10(double v) {
  return static_cast<int>(std::floor(std::log10(std::abs(v)) + 1e-9));
}

std::string tick_text(double v, int step_exponent, bool scientific) {
  if (v == 0.0)
    return "0";
  if (!scientific)
    return fmt::format("{:.{}f}", v, std::max(0, -step_exponent));
  const std::string s = fmt::format("{:.{}e}", v, std::clamp(exponent10(v) - step_exponent, 0, 15));
  const auto e = s.find('e');
  std::string exponent = s.substr(e + 2);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return s.substr(0, e) + "e" + (s[e + 1] == '-' ? "-" : "") + exponent;
}

} // namespace framesim::io

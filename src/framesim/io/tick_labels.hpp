#pragma once
/// Tick steps and tick label text of plot axes: 1-2-5 steps kept as integers, labels with just enough digits.
#include <string>

namespace framesim::io {

/// A tick step mantissa × 10^exponent with mantissa 1, 2 or 5, kept as integers so tick values round once.
struct Step {
  int mantissa = 1;
  int exponent = 0;

  /// The i-th multiple of the step.
  [[nodiscard]] double tick(double i) const;
  [[nodiscard]] double value() const { return tick(1.0); }
  /// The next larger 1-2-5 step.
  [[nodiscard]] Step next() const {
    return mantissa == 1 ? Step{2, exponent} : mantissa == 2 ? Step{5, exponent} : Step{1, exponent + 1};
  }
};

/// The smallest 1-2-5 step >= `raw` (> 0).
Step step_at_least(double raw);

/// floor(log10 |v|), robust to round-off just below a power of ten.
int exponent10(double v);

/// `v` written with as many digits as a step of 10^step_exponent needs: fixed ("0.25", "1000") or, when
/// `scientific`, "2.5e-4" / "1e6" (no "+", no leading zeros in the exponent).
std::string tick_text(double v, int step_exponent, bool scientific);

} // namespace framesim::io

// The expanded uncertainty a certificate states, U = k u with k = 2 (about 95 % for a normal
// distribution; GUM 6.2, 6.3), rounded to two significant digits, and the value rounded to the
// same decimal place (GUM 7.2.6: "at most two significant digits", the value to the last digit
// of its uncertainty). Rounding is to nearest, half away from zero, on the decimal text.
#pragma once

#include <optional>
#include <string>

namespace dtg::report {

constexpr double kCoverageFactor = 2.0;

struct RoundedResult {
  std::string value_text;             // the value, rounded to U's last digit
  std::optional<std::string> U_text;  // U with two significant digits; nullopt without u
  std::optional<std::string> u_text;  // u rounded to U's last digit (trailing zeros kept)
  double value = 0.0;                 // the numbers the texts show (what the decision reads)
  std::optional<double> U;
  int decimals = 0;  // decimal places of the last digit kept (negative: tens, hundreds...)
};

// Without u (nullopt) or with u = 0, the value is given as stored (shortest round-trip text).
RoundedResult RoundWithUncertainty(double value, std::optional<double> u);

// `x` rounded to `decimals` places (negative: tens, hundreds...), half away from zero, trailing
// zeros kept, never "-0" (a value that rounds to zero has no sign).
std::string RoundedText(double x, int decimals);

// `x` with `digits` significant digits, trailing zeros kept (0.06 -> "0.060"); 0 as "0".
std::string SignificantText(double x, int digits = 2);

}  // namespace dtg::report

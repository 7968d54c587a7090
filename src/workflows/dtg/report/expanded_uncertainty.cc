#include "dtg/report/expanded_uncertainty.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "dtg/text_number.h"

namespace dtg::report {

// printf rounds the binary value, so a value like 0.125 (exact in binary) rounds to even; a
// tie is nudged away from zero by half an ulp of the decimal step first.
std::string RoundedText(double x, int decimals) {
  char buf[64];
  if (decimals >= 0) {
    const double step = std::pow(10.0, -decimals);
    const double nudged = x + std::copysign(step * 1e-9, x);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, nudged);
  } else {
    const double step = std::pow(10.0, -decimals);
    std::snprintf(buf, sizeof buf, "%.0f", std::round(x / step) * step);
  }
  std::string s = buf;
  if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos) s = s.substr(s[0] == '-');
  return s;
}

std::string SignificantText(double x, int digits) {
  if (x == 0.0 || !std::isfinite(x)) return x == 0.0 ? "0" : FormatDouble(x);
  // %e rounds to the digits and carries (9.96e-3 -> 1.0e-02); its exponent gives the place.
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, x);
  const int exponent = std::atoi(std::strchr(buf, 'e') + 1);
  return RoundedText(std::strtod(buf, nullptr), digits - 1 - exponent);
}

RoundedResult RoundWithUncertainty(double value, std::optional<double> u) {
  RoundedResult r;
  if (!u || !(*u > 0.0) || !std::isfinite(*u)) {
    r.value_text = FormatDouble(value);
    r.value = value;
    if (u && *u == 0.0) {
      r.U_text = "0";
      r.u_text = "0";
      r.U = 0.0;
    }
    return r;
  }
  // Two significant digits through %e, which also carries 9.96e-3 -> 1.0e-02.
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1e", kCoverageFactor * *u);
  const int exponent = std::atoi(std::string(buf).substr(std::string(buf).find('e') + 1).c_str());
  r.decimals = 1 - exponent;
  r.U_text = RoundedText(std::strtod(buf, nullptr), r.decimals);
  r.value_text = RoundedText(value, r.decimals);
  r.u_text = RoundedText(*u, r.decimals);
  r.U = std::strtod(r.U_text->c_str(), nullptr);
  r.value = std::strtod(r.value_text.c_str(), nullptr);
  return r;
}

}  // namespace dtg::report

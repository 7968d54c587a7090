#include "dtg/report/decision_rule.h"

#include <fmt/format.h>

#include <cmath>

namespace dtg::report {

namespace {

int Severity(Decision d) {
  switch (d) {
    case Decision::kPass:
      return 0;
    case Decision::kConditionalPass:
      return 1;
    case Decision::kIndeterminate:
      return 2;
    case Decision::kConditionalFail:
      return 3;
    case Decision::kFail:
      return 4;
  }
  return 4;
}

// A probability as the certificate prints it: two significant digits, in percent.
std::string Percent(double p) {
  return p >= 0.01 ? fmt::format("{:.2g} %", 100.0 * p) : fmt::format("{:.1e} %", 100.0 * p);
}

}  // namespace

const char* DecisionName(Decision d) {
  switch (d) {
    case Decision::kPass:
      return "PASS";
    case Decision::kConditionalPass:
      return "CONDITIONAL PASS";
    case Decision::kConditionalFail:
      return "CONDITIONAL FAIL";
    case Decision::kFail:
      return "FAIL";
    case Decision::kIndeterminate:
      return "INDETERMINATE";
  }
  return "INDETERMINATE";
}

Decision WorseDecision(Decision a, Decision b) { return Severity(a) >= Severity(b) ? a : b; }

double NormalUpperTail(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }

std::string DecisionRule::Name() const {
  if (kind == DecisionRuleKind::kSimpleAcceptance)
    return "simple acceptance (ILAC-G8:09/2019 4.2.1, binary, guard band w = 0)";
  return fmt::format("guarded acceptance (ILAC-G8:09/2019 {}, {}, guard band w = {:g} U)",
                     non_binary ? "4.2.3" : "4.2.2", non_binary ? "non-binary" : "binary",
                     guard_band_U);
}

double DecisionRule::FalseAcceptanceProbability(double k) const {
  if (kind == DecisionRuleKind::kSimpleAcceptance) return 0.5;
  return NormalUpperTail(guard_band_U * k);  // w / u = r U / u = r k
}

std::string DecisionRule::Statement(double k) const {
  const std::string pfa = Percent(FalseAcceptanceProbability(k));
  if (kind == DecisionRuleKind::kSimpleAcceptance)
    return "Decision rule: " + Name() +
           ". PASS when the value lies within the tolerance limits (nominal ± tolerance), FAIL "
           "otherwise. The measurement uncertainty is not taken into account: the probability of "
           "false acceptance reaches " +
           pfa + " for a value at a tolerance limit.";
  const std::string w = fmt::format("{:g} U", guard_band_U);
  std::string s = "Decision rule: " + Name() +
                  ". The acceptance limits are the tolerance limits (nominal ± tolerance) moved "
                  "inwards by w = " +
                  w + ". PASS when the value lies within the acceptance limits";
  s += non_binary ? "; CONDITIONAL PASS when it lies within the tolerance limits but not within "
                    "the acceptance limits; CONDITIONAL FAIL when it lies outside the tolerance "
                    "limits by at most w; FAIL when it lies outside them by more than w."
                  : "; FAIL otherwise.";
  s += fmt::format(
      " The probability of false acceptance of a PASS is at most {} (a normal distribution of "
      "the measurand about the value, w / u = {:g})",
      pfa, guard_band_U * k);
  s += non_binary ? "; a CONDITIONAL PASS carries up to 50 %." : ".";
  return s + " A value without U is INDETERMINATE: no guard band can be formed.";
}

Decision Decide(const DecisionRule& rule, double value, std::optional<double> U, double low,
                double high) {
  const bool inside = value >= low && value <= high;
  if (rule.kind == DecisionRuleKind::kSimpleAcceptance)
    return inside ? Decision::kPass : Decision::kFail;
  if (!U) return Decision::kIndeterminate;
  const double w = rule.guard_band_U * *U;
  if (value >= low + w && value <= high - w) return Decision::kPass;
  if (!rule.non_binary) return Decision::kFail;
  if (inside) return Decision::kConditionalPass;
  if (value >= low - w && value <= high + w) return Decision::kConditionalFail;
  return Decision::kFail;
}

}  // namespace dtg::report

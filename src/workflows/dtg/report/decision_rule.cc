#include "dtg/report/decision_rule.h"

namespace dtg::report {

const char* DecisionName(Decision d) {
  switch (d) {
    case Decision::kPass:
      return "PASS";
    case Decision::kFail:
      return "FAIL";
    case Decision::kIndeterminate:
      return "INDETERMINATE";
  }
  return "INDETERMINATE";
}

Decision Decide(double value, std::optional<double> U, double low, double high) {
  if (!U) return Decision::kIndeterminate;
  const double lo = value - *U, hi = value + *U;
  if (lo >= low && hi <= high) return Decision::kPass;
  if (hi < low || lo > high) return Decision::kFail;
  return Decision::kIndeterminate;
}

}  // namespace dtg::report

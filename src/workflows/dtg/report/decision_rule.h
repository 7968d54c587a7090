// The conformity decision of one parameter against its specification limits, with the
// uncertainty taken into account as ILAC-G8 (Guidelines on decision rules and statements of
// conformity) describes the simple acceptance rule with the expanded uncertainty shown:
//   PASS           the whole interval [value - U, value + U] lies within [low, high]
//                  (touching a limit counts as within);
//   FAIL           the whole interval lies outside: value + U < low or value - U > high;
//   INDETERMINATE  the interval straddles (or touches from outside) a limit, or the value has
//                  no uncertainty (no interval: no statement of conformity can be made).
// The rule reads the rounded numbers the certificate prints, so a reader can redo it by hand.
#pragma once

#include <optional>
#include <string>

namespace dtg::report {

enum class Decision { kPass, kFail, kIndeterminate };

const char* DecisionName(Decision d);  // "PASS", "FAIL", "INDETERMINATE"

Decision Decide(double value, std::optional<double> U, double low, double high);

}  // namespace dtg::report

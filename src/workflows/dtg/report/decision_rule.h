// The conformity decision of one parameter against its specification limits [low, high] (the
// tolerance limits), under a decision rule as ILAC-G8:09/2019 (Guidelines on decision rules and
// statements of conformity) names them. The rule is the lab's (its lab file's `decision_rule`,
// lab_file.h); without one it is the guarded non-binary rule with w = U, the rule this project
// always applied.
//
//   simple acceptance (G8 4.2.1, binary, w = 0):
//     PASS  low <= value <= high;  FAIL otherwise.
//     The probability of false acceptance (PFA) reaches 50 % for a value at a limit.
//   guarded acceptance, binary (G8 4.2.2), guard band w = r U:
//     PASS  low + w <= value <= high - w (the acceptance zone);  FAIL otherwise.
//   guarded acceptance, non-binary (G8 4.2.3), guard band w = r U:
//     PASS              inside the acceptance zone [low + w, high - w] (touching it counts);
//     CONDITIONAL PASS  inside the tolerance [low, high] but not the acceptance zone;
//     CONDITIONAL FAIL  outside the tolerance by at most w;
//     FAIL              outside the tolerance by more than w (value < low - w or > high + w).
//   For a guarded rule the PFA of a PASS is at most Phi(-w / u) = Phi(-r k) (a normal
//   distribution of the measurand about the value, U = k u): 2.3 % for r = 1 and k = 2 (G8's
//   "< 2.5 %"). A value without U under a guarded rule is INDETERMINATE (no guard band can be
//   formed, no statement of conformity is made).
// The rule reads the rounded numbers the certificate prints, so a reader can redo it by hand.
#pragma once

#include <optional>
#include <string>

#include "dtg/request_checks.h"

namespace dtg::report {

enum class Decision { kPass, kConditionalPass, kConditionalFail, kFail, kIndeterminate };

// "PASS", "CONDITIONAL PASS", "CONDITIONAL FAIL", "FAIL", "INDETERMINATE".
const char* DecisionName(Decision d);

// The overall decision's order: the worse of two (FAIL > CONDITIONAL FAIL > INDETERMINATE >
// CONDITIONAL PASS > PASS).
Decision WorseDecision(Decision a, Decision b);

enum class DecisionRuleKind { kSimpleAcceptance, kGuardedAcceptance };

// The guard band as a multiple r of U: (0, 3] (r = 3 with k = 2 leaves a PFA of 1e-9; more says
// nothing a lab could state).
inline constexpr Range kGuardBandRange_U{0.0, 3.0, true, false};

struct DecisionRule {
  DecisionRuleKind kind = DecisionRuleKind::kGuardedAcceptance;
  double guard_band_U = 1.0;  // r: w = r U (guarded only)
  bool non_binary = true;     // conditional outcomes inside the guard band (guarded only)

  // "simple acceptance (ILAC-G8 4.2.1, binary, w = 0)", "guarded acceptance (ILAC-G8 4.2.3,
  // non-binary, w = 1 U)", ...
  std::string Name() const;
  // The probability of false acceptance of a PASS at the acceptance limit: 0.5 for simple
  // acceptance, Phi(-r k) for a guarded rule.
  double FalseAcceptanceProbability(double coverage_factor) const;
  // The rule and its risk in one paragraph, as the certificate prints it.
  std::string Statement(double coverage_factor) const;
};

// The decision of `value` (with its expanded uncertainty U, nullopt when it has none) against
// the tolerance limits [low, high].
Decision Decide(const DecisionRule& rule, double value, std::optional<double> U, double low,
                double high);

// The standard normal's lower tail Phi(-x) = erfc(x / sqrt 2) / 2.
double NormalUpperTail(double x);

}  // namespace dtg::report

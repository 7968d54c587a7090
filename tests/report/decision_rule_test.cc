// The ILAC-G8 decision rules against the tolerance limits [low, high] = [9, 11], at the edges of
// guard bands worked out by hand. Every number is exact in binary, so "touching" is exact.
#include "dtg/report/decision_rule.h"

#include <gtest/gtest.h>

namespace dtg::report {
namespace {

const DecisionRule kSimple{DecisionRuleKind::kSimpleAcceptance, 1.0, true};
const DecisionRule kGuardedU{DecisionRuleKind::kGuardedAcceptance, 1.0, true};  // the default
const DecisionRule kGuardedHalfU{DecisionRuleKind::kGuardedAcceptance, 0.5, true};
const DecisionRule kGuardedBinary{DecisionRuleKind::kGuardedAcceptance, 1.0, false};

TEST(DecisionRule, TheDefaultIsGuardedNonBinaryWithTheGuardBandU) {
  const DecisionRule d;
  EXPECT_EQ(d.kind, DecisionRuleKind::kGuardedAcceptance);
  EXPECT_EQ(d.guard_band_U, 1.0);
  EXPECT_TRUE(d.non_binary);
}

// Simple acceptance ignores U: inside [9, 11] (limits included) passes, outside fails.
TEST(DecisionRule, SimpleAcceptanceComparesTheValueWithTheToleranceLimits) {
  EXPECT_EQ(Decide(kSimple, 11.0, 5.0, 9.0, 11.0), Decision::kPass);
  EXPECT_EQ(Decide(kSimple, 9.0, std::nullopt, 9.0, 11.0), Decision::kPass);
  EXPECT_EQ(Decide(kSimple, 11.25, 0.0625, 9.0, 11.0), Decision::kFail);
  EXPECT_EQ(Decide(kSimple, 8.75, std::nullopt, 9.0, 11.0), Decision::kFail);
}

// w = U = 0.5: acceptance zone [9.5, 10.5]; conditional pass in [9, 9.5) and (10.5, 11];
// conditional fail in [8.5, 9) and (11, 11.5]; fail beyond.
TEST(DecisionRule, GuardBandOfUSplitsIntoFourOutcomes) {
  EXPECT_EQ(Decide(kGuardedU, 10.0, 0.5, 9.0, 11.0), Decision::kPass);
  EXPECT_EQ(Decide(kGuardedU, 10.5, 0.5, 9.0, 11.0), Decision::kPass);  // at the acceptance limit
  EXPECT_EQ(Decide(kGuardedU, 9.5, 0.5, 9.0, 11.0), Decision::kPass);
  EXPECT_EQ(Decide(kGuardedU, 10.75, 0.5, 9.0, 11.0), Decision::kConditionalPass);
  EXPECT_EQ(Decide(kGuardedU, 11.0, 0.5, 9.0, 11.0), Decision::kConditionalPass);  // at a limit
  EXPECT_EQ(Decide(kGuardedU, 9.25, 0.5, 9.0, 11.0), Decision::kConditionalPass);
  EXPECT_EQ(Decide(kGuardedU, 11.25, 0.5, 9.0, 11.0), Decision::kConditionalFail);
  EXPECT_EQ(Decide(kGuardedU, 11.5, 0.5, 9.0, 11.0), Decision::kConditionalFail);  // limit + w
  EXPECT_EQ(Decide(kGuardedU, 8.5, 0.5, 9.0, 11.0), Decision::kConditionalFail);
  EXPECT_EQ(Decide(kGuardedU, 11.75, 0.5, 9.0, 11.0), Decision::kFail);
  EXPECT_EQ(Decide(kGuardedU, 8.25, 0.5, 9.0, 11.0), Decision::kFail);
}

// w = U / 2 = 0.25 with U = 0.5: acceptance zone [9.25, 10.75].
TEST(DecisionRule, AStatedMultipleOfUMovesTheAcceptanceLimits) {
  EXPECT_EQ(Decide(kGuardedHalfU, 10.75, 0.5, 9.0, 11.0), Decision::kPass);
  EXPECT_EQ(Decide(kGuardedHalfU, 10.875, 0.5, 9.0, 11.0), Decision::kConditionalPass);
  EXPECT_EQ(Decide(kGuardedHalfU, 11.25, 0.5, 9.0, 11.0), Decision::kConditionalFail);
  EXPECT_EQ(Decide(kGuardedHalfU, 11.375, 0.5, 9.0, 11.0), Decision::kFail);
}

// A binary guarded rule has no conditional outcomes: PASS in [9.5, 10.5], FAIL elsewhere.
TEST(DecisionRule, BinaryGuardBandFailsEverythingOutsideTheAcceptanceZone) {
  EXPECT_EQ(Decide(kGuardedBinary, 10.5, 0.5, 9.0, 11.0), Decision::kPass);
  EXPECT_EQ(Decide(kGuardedBinary, 10.75, 0.5, 9.0, 11.0), Decision::kFail);
  EXPECT_EQ(Decide(kGuardedBinary, 11.25, 0.5, 9.0, 11.0), Decision::kFail);
}

// A guard band twice as wide as the tolerance leaves no acceptance zone: nothing passes.
TEST(DecisionRule, AGuardBandWiderThanHalfTheToleranceLeavesNoPass) {
  EXPECT_EQ(Decide(kGuardedU, 10.0, 1.5, 9.0, 11.0), Decision::kConditionalPass);
}

TEST(DecisionRule, NoUncertaintyIsIndeterminateUnderAGuardedRule) {
  EXPECT_EQ(Decide(kGuardedU, 10.0, std::nullopt, 9.0, 11.0), Decision::kIndeterminate);
  EXPECT_EQ(Decide(kGuardedBinary, 10.0, std::nullopt, 9.0, 11.0), Decision::kIndeterminate);
}

TEST(DecisionRule, NamesAndTheOverallOrder) {
  EXPECT_STREQ(DecisionName(Decision::kPass), "PASS");
  EXPECT_STREQ(DecisionName(Decision::kConditionalPass), "CONDITIONAL PASS");
  EXPECT_STREQ(DecisionName(Decision::kConditionalFail), "CONDITIONAL FAIL");
  EXPECT_STREQ(DecisionName(Decision::kFail), "FAIL");
  EXPECT_STREQ(DecisionName(Decision::kIndeterminate), "INDETERMINATE");
  EXPECT_EQ(WorseDecision(Decision::kPass, Decision::kConditionalPass), Decision::kConditionalPass);
  EXPECT_EQ(WorseDecision(Decision::kConditionalFail, Decision::kIndeterminate),
            Decision::kConditionalFail);
  EXPECT_EQ(WorseDecision(Decision::kFail, Decision::kConditionalFail), Decision::kFail);
  EXPECT_EQ(WorseDecision(Decision::kIndeterminate, Decision::kConditionalPass),
            Decision::kIndeterminate);
}

// The risk each rule states: 50 % for simple acceptance; Phi(-r k) for a guarded rule, from the
// table of the standard normal: Phi(-2) = 0.0227501, Phi(-1) = 0.1586553.
TEST(DecisionRule, FalseAcceptanceProbabilityOfEachRule) {
  EXPECT_EQ(kSimple.FalseAcceptanceProbability(2.0), 0.5);
  EXPECT_NEAR(kGuardedU.FalseAcceptanceProbability(2.0), 0.0227501, 1e-7);
  EXPECT_NEAR(kGuardedHalfU.FalseAcceptanceProbability(2.0), 0.1586553, 1e-7);
  EXPECT_NE(kGuardedU.Statement(2.0).find("at most 2.3 %"), std::string::npos)
      << kGuardedU.Statement(2.0);
  EXPECT_NE(kGuardedU.Name().find("ILAC-G8:09/2019 4.2.3, non-binary, guard band w = 1 U"),
            std::string::npos);
  EXPECT_NE(kGuardedBinary.Name().find("4.2.2, binary"), std::string::npos);
  EXPECT_NE(kSimple.Statement(2.0).find("reaches 50 %"), std::string::npos);
  EXPECT_NE(kGuardedHalfU.Statement(2.0).find("at most 16 %"), std::string::npos);
}

}  // namespace
}  // namespace dtg::report

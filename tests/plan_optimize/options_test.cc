// Plan search's options refuse a value out of range with the request field's id and facts, in
// words that name the field and no command-line option (docs/developing.md rule 10), and the
// defaults are valid.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "dtg/error.h"
#include "dtg/plan_optimize/criterion.h"
#include "dtg/plan_optimize/optimize.h"

namespace dtg::plan_opt {
namespace {

// Runs `check`, expects a bad-input dtg::Error with `id` about `field`, and returns it.
Error Refusal(const std::function<void()>& check, const std::string& id, const std::string& field) {
  try {
    check();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << e.what();
    EXPECT_EQ(e.id(), id) << e.what();
    EXPECT_EQ(e.facts().field, field) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
    return e;
  }
  ADD_FAILURE() << "no error, expected " << id;
  return Error(ErrorKind::kBadInput, "", "");
}

TEST(PlanSearchOptions, DefaultsAreValid) {
  OptimizeRequest rq;
  rq.space = FullStandSpace();
  EXPECT_NO_THROW(rq.Validate());
}

TEST(PlanSearchOptions, VisitRulesKeepAPlansLimits) {
  VisitRules r;
  r.dwell_unit_s = 0.001;  // below the plan reader's 0.01 s
  Refusal([&] { r.Validate(); }, "request.dwell_step_s", "dwell_step_s");
  r = VisitRules{};
  r.settle_s = -1;
  Refusal([&] { r.Validate(); }, "request.settle_s", "settle_s");
  r = VisitRules{};
  r.sample_rate_hz = 2e5;
  EXPECT_EQ(
      Refusal([&] { r.Validate(); }, "request.sample_rate_hz", "sample_rate_hz").facts().allowed,
      "[0.01, 100000]");
  // 0.01 s at 50 Hz: half a sample in the shortest dwell.
  r = VisitRules{};
  r.dwell_unit_s = 0.01;
  r.min_dwell_units = 1;
  r.sample_rate_hz = 50;
  Refusal([&] { r.Validate(); }, "request.min_dwell_s", "min_dwell_s");
}

TEST(PlanSearchOptions, SpaceSearchAndInformation) {
  StandSpace space = FullStandSpace();
  space.xi = {4};  // theta 180 deg: beyond the frame's travel
  const Error e = Refusal([&] { space.Validate(); }, "request.theta_deg", "theta_deg");
  EXPECT_EQ(e.facts().value, "180");
  space = FullStandSpace({});
  Refusal([&] { space.Validate(); }, "request.azimuths_deg", "azimuths_deg");

  SearchOptions s;
  s.restarts = 0;
  Refusal([&] { s.Validate(); }, "request.restarts", "restarts");
  s = SearchOptions{};
  s.max_visits_per_start = 9;
  Refusal([&] { s.Validate(); }, "request.max_positions_per_start", "max_positions_per_start");

  InformationOptions i;
  i.stand_model = StandModel::kKinematic;
  const Error k = Refusal([&] { i.Validate(); }, "request.stand_model", "stand_model");
  ASSERT_EQ(k.facts().remedies.size(), 1u);
  EXPECT_EQ(k.facts().remedies[0].field, "estimate_passport");
  i = InformationOptions{};
  i.sigma_current_mA = 0.0;
  EXPECT_EQ(
      Refusal([&] { i.Validate(); }, "request.sigma_current_mA", "sigma_current_mA").facts().unit,
      "mA");
}

TEST(PlanSearchOptions, TargetsWeightsBudgetAndCriterion) {
  OptimizeRequest rq;
  rq.space = FullStandSpace();
  rq.target_sigma = {{"wh", 0.01}};  // wh is a parameter of the search only with fit_wh
  const Error wh = Refusal([&] { rq.Validate(); }, "request.target_sigma", "target_sigma");
  EXPECT_NE(std::string(wh.what()).find("wh needs fit_wh=true"), std::string::npos) << wh.what();
  rq.information.fit_wh = true;
  EXPECT_NO_THROW(rq.Validate());
  rq.target_sigma = {{"Kx", -1.0}};
  EXPECT_EQ(Refusal([&] { rq.Validate(); }, "request.target_sigma", "target_sigma").facts().unit,
            "deg/h/mA");
  rq.target_sigma.clear();
  rq.weight = {{"Ky", -0.5}};
  Refusal([&] { rq.Validate(); }, "request.weight", "weight");
  rq.weight.clear();
  rq.budget_s = 2e6;
  Refusal([&] { rq.Validate(); }, "request.budget_s", "budget_s");
  rq.budget_s.reset();
  rq.name.clear();
  Refusal([&] { rq.Validate(); }, "request.name", "name");
  Refusal([] { ParseCriterion("E"); }, "request.criterion", "criterion");
  EXPECT_EQ(ParseCriterion("D"), Criterion::kD);
}

}  // namespace
}  // namespace dtg::plan_opt

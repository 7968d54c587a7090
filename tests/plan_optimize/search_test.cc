// The exchange search against exact enumeration on a space small enough to enumerate, the stand
// time of a design by hand, and the plan writer's round trip.
#include "dtg/plan_optimize/search.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>

#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/plan_writer.h"
#include "support/test_support.h"

namespace dtg::plan_opt {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";

struct Fixture {
  StandSpace space;
  InformationModel model;
  Problem problem;
  explicit Fixture(StandSpace s)
      : space(s),
        model(hw::LoadSimGyro(kData + "gyros/table2.yaml"), StandPassport{}, MakeSite(55.75, 0.0),
              s, VisitRules{}, InformationOptions{}) {
    problem.model = &model;
    problem.space = space;
    problem.factor = Eigen::VectorXd::Ones(model.GyroCount());
    // Scale the g-drifts up to the scale factors' level (their sigmas are ~6x smaller).
    for (int k = 4; k < 8; ++k) problem.factor(k) = 6.0;
    problem.budget_s = 989.0;
  }
};

StandSpace SmallSpace() {
  StandSpace s;
  s.xi = {0, 2};
  s.z = {0, 2, 4, 6};
  s.azimuths_deg = {0.0};
  return s;
}

TEST(PlanSearch, EnumerationSizeIsTheNumberOfMultisetsOfStartTypes) {
  Fixture f(SmallSpace());
  SearchOptions o;
  o.max_starts = 2;
  // 2 frame stops x 15 non-empty subsets of 4 platform stops = 30 start types;
  // 30 designs of one start + C(31, 2) = 465 of two.
  EXPECT_EQ(EnumerationSize(f.problem, o, 100000), 30 + 465);
  const SearchResult all = Enumerate(f.problem, o);
  EXPECT_EQ(all.evaluations, 495);
}

// The exchange search, restricted to the enumeration's space (equal dwell, canonical order),
// reaches the enumeration's optimum for each criterion.
TEST(PlanSearch, ExchangeReachesTheEnumeratedOptimum) {
  Fixture f(SmallSpace());
  for (Criterion c : {Criterion::kMinimax, Criterion::kA, Criterion::kD}) {
    f.problem.criterion = c;
    SearchOptions o;
    o.max_starts = 3;
    o.canonical = true;
    o.restarts = 20;
    const SearchResult exact = Enumerate(f.problem, o);
    ASSERT_TRUE(std::isfinite(exact.value));
    EXPECT_EQ(exact.evaluations, 30 + 465 + 4960);  // + C(32, 3)
    const SearchResult found = ExchangeSearch(f.problem, o);
    EXPECT_NEAR(found.value / exact.value, 1.0, 1e-12) << CriterionName(c);
    EXPECT_LT(found.evaluations, exact.evaluations * 20);
  }
}

TEST(PlanSearch, FreeDwellAndOrderDoNoWorseThanTheEnumeratedOptimum) {
  Fixture f(SmallSpace());
  SearchOptions o;
  o.max_starts = 3;
  o.canonical = true;
  const double exact = Enumerate(f.problem, o).value;
  o.canonical = false;
  o.restarts = 10;
  const SearchResult free = ExchangeSearch(f.problem, o);
  EXPECT_LE(free.value, exact * (1 + 1e-12));
  EXPECT_LE(StandTime(free.design, f.space, VisitRules{}, StandTiming{}).Total_s(), 989.0);
}

// docs/physics.md section 13: one 45 deg Geneva step is one crank turn at 22 deg/s; the
// simulated drive spins up in 20 s. The seed plan as the sequencer orders it: 1A 1B 1C 1D (6
// platform steps), 2 frame steps, 2D 2A 2B 2C (6 platform steps).
// The restarts descend in parallel from starting designs drawn first, in order: any number of
// threads finds the design a sequential search does, with the same count of evaluations, and the
// progress reports arrive one at a time, each restart once.
TEST(PlanSearch, ExchangeSearchIsTheSameOnAnyNumberOfThreads) {
  StandSpace space = SmallSpace();
  space.xi = {0, 1, 2};
  space.azimuths_deg = {0.0, 90.0};
  Fixture f(space);
  SearchOptions o;
  o.restarts = 12;
  o.threads = 1;
  const SearchResult one = ExchangeSearch(f.problem, o);
  for (int threads : {2, 3}) {
    o.threads = threads;
    std::vector<int> seen;
    o.progress = [&](int done, int of, double) {
      seen.push_back(done);
      EXPECT_EQ(of, 12);
    };
    const SearchResult many = ExchangeSearch(f.problem, o);
    EXPECT_EQ(many.value, one.value) << threads;
    EXPECT_EQ(many.evaluations, one.evaluations) << threads;
    ASSERT_EQ(many.design.starts.size(), one.design.starts.size()) << threads;
    for (std::size_t s = 0; s < one.design.starts.size(); ++s) {
      EXPECT_EQ(many.design.starts[s].xi, one.design.starts[s].xi);
      EXPECT_EQ(many.design.starts[s].azimuth, one.design.starts[s].azimuth);
      EXPECT_TRUE(many.design.starts[s].visits == one.design.starts[s].visits);
    }
    std::sort(seen.begin(), seen.end());
    std::vector<int> expected(12);
    for (int i = 0; i < 12; ++i) expected[i] = i + 1;
    EXPECT_EQ(seen, expected);
  }
}

TEST(StandTime, SeedPlanByHand) {
  const TestPlan plan = ReadTestPlanYaml(kData + "plans/eight-position.yaml");
  const StandTimeSplit t = PlanStandTime(plan);
  EXPECT_EQ(t.index_steps, 14);
  EXPECT_EQ(t.starts, 2);
  EXPECT_NEAR(t.Total_s(), 8 * (60.0 + 30.0) + 2 * 20.0 + 14 * 360.0 / 22.0, 1e-9);
  EXPECT_NEAR(t.Total_s(), 989.09, 0.01);
}

TEST(StandTime, DesignTimeIsThePlanTimeAndThePlanRoundTrips) {
  Design d;
  d.starts.push_back({2, 1, {{0, 6}, {6, 9}, {3, 3}}});
  d.starts.push_back({-1, 0, {{4, 5}, {1, 12}}});
  StandSpace space = FullStandSpace({0, 90});
  VisitRules rules;
  StandTiming timing;
  timing.base_turn_s = 100;
  const TestPlan plan = ToTestPlan(d, space, rules, "round trip");
  const StandTimeSplit a = StandTime(d, space, rules, timing);
  const StandTimeSplit b = PlanStandTime(plan, timing);
  EXPECT_DOUBLE_EQ(a.Total_s(), b.Total_s());
  // By hand: from home (xi 0, z 0) at azimuth 90: xi 0 -> 2 (2 steps), z 0 -> 6 (2), z 6 -> 3
  // (3); base turn to 0; xi 2 -> -1 (3), z 3 -> 4 (1), z 4 -> 1 (3): 14 steps; dwell
  // (6 + 9 + 3 + 5 + 12) x 10 s.
  EXPECT_EQ(b.index_steps, 14);
  EXPECT_EQ(b.base_turns, 1);
  EXPECT_NEAR(b.Total_s(), 14 * 360.0 / 22.0 + 2 * 20.0 + 5 * 30.0 + 350.0 + 100.0, 1e-9);
  const TestPlan back =
      ParseTestPlanYaml(FormatTestPlanYaml(plan, "a test", "line 1\nline 2"), "round-trip.yaml");
  EXPECT_TRUE(back.keep_order);
  ASSERT_EQ(back.starts.size(), plan.starts.size());
  for (std::size_t s = 0; s < plan.starts.size(); ++s) {
    EXPECT_EQ(back.starts[s].base_azimuth_deg, plan.starts[s].base_azimuth_deg);
    ASSERT_EQ(back.starts[s].positions.size(), plan.starts[s].positions.size());
    for (std::size_t i = 0; i < plan.starts[s].positions.size(); ++i) {
      EXPECT_EQ(back.starts[s].positions[i].label, plan.starts[s].positions[i].label);
      EXPECT_EQ(back.starts[s].positions[i].dwell_s, plan.starts[s].positions[i].dwell_s);
      EXPECT_EQ(back.starts[s].positions[i].phi_deg, plan.starts[s].positions[i].phi_deg);
    }
  }
  EXPECT_DOUBLE_EQ(PlanStandTime(back, timing).Total_s(), b.Total_s());
}

}  // namespace
}  // namespace dtg::plan_opt

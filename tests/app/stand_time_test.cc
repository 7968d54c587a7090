// The one stand-time model (dtg/stand_time.h) against what the sequencer spends on the
// simulated stand's device clock, for the seed plan and the shipped optimised plan (its own
// order, a base turn between its starts): `dtgcal plan`, `plan optimize`, the session's planned
// duration and certify's figure are all that one number.
#include <gtest/gtest.h>

#include "dtg/app/plan_report.h"
#include "dtg/app/session_run.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/stand_time.h"
#include "support/test_support.h"

namespace dtg::app {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";

// The model counts whole Geneva steps, spin-up and settle_s one after the other; the simulated
// stand overlaps a little of them (measured: the device spends 0.3 to 1.2 % less than the model,
// docs/plans.md section 6). Tolerance, stated in docs/plans.md: 2 % either way.
constexpr double kTolerance = 0.02;

void ExpectSequencerSpendsThePlannedTime(const std::string& plan_file, const std::string& model) {
  test::ScratchDir dir;
  RunOptions o;
  o.plan_file = kData + "plans/" + plan_file;
  o.sim_model = model;
  o.archive = dir.File("a.db");
  o.session = "t";
  const RunStatus s = RunSession(o);
  ASSERT_EQ(s.outcome, RunOutcome::kComplete);
  const double model_s = PlanStandTime(ReadTestPlanYaml(o.plan_file)).Total_s();
  EXPECT_NEAR(s.report.planned_s, model_s, 1e-9) << plan_file;
  hw::Archive archive(o.archive, false);
  EXPECT_NEAR(archive.FindSession("t")->planned_duration_s, model_s, 1e-9);
  EXPECT_GE(s.report.actual_s, model_s * (1 - kTolerance)) << plan_file << " " << model;
  EXPECT_LE(s.report.actual_s, model_s * (1 + kTolerance)) << plan_file << " " << model;
  std::printf("%s on %s: model %.2f s, device %.2f s\n", plan_file.c_str(), model.c_str(), model_s,
              s.report.actual_s);
}

TEST(StandTimeModel, SequencerOnTheFirstOrderWorld) {
  ExpectSequencerSpendsThePlannedTime("eight-position.yaml", "first-order");
  ExpectSequencerSpendsThePlannedTime("optimized-seed-time.yaml", "first-order");
}

TEST(StandTimeModel, SequencerOnThePhysicsWorld) {
  ExpectSequencerSpendsThePlannedTime("eight-position.yaml", "physics");
}

TEST(StandTimeModel, PlanReportSaysWhatTheSessionPlans) {
  const TestPlan plan = ReadTestPlanYaml(kData + "plans/eight-position.yaml");
  const PlanReport r = MakePlanReport("", plan, hw::LoadSimGyro(""), StandPassport{},
                                      MakeSite(55.75, 0), study::PlanDesignOptions{});
  // 8 x (60 + 30) + 2 x 20 + 14 x 360 / 22 s: the simulated stand's spin-up and crank rate.
  EXPECT_NEAR(r.duration_s, 8 * 90.0 + 2 * 20.0 + 14 * 360.0 / 22.0, 1e-9);
}

}  // namespace
}  // namespace dtg::app

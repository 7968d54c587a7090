// A plan at a slow sample rate runs to the end on the sim backend. Before, at 5 Hz and below the
// simulated rig's waits for the motors and the rotor stepped the device by 0.1 s, less than
// half a sample period, which moves it by no sample at all: `run` spun forever at full CPU
// (found while making a tiny archive for the archive fuzz target, issue 29).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "dtg/hw/archive/archive.h"
#include "support/test_support.h"

namespace dtg {
namespace {

class SlowRate : public ::testing::TestWithParam<double> {};

TEST_P(SlowRate, RunEndsWithEverySampleOfThePlan) {
  const double rate_hz = GetParam();
  const double dwell_s = 8.0 / rate_hz;  // eight samples per position
  test::ScratchDir d;
  const std::string plan = d.File("plan.yaml");
  std::ofstream(plan) << "format: dtg-test-plan/1\nname: slow\nsample_rate_hz: " << rate_hz
                      << "\ndwell_s: " << dwell_s << "\nsettle_s: " << 2.0 / rate_hz
                      << "\nstarts:\n  - id: s1\n    positions:\n"
                         "      - {label: 1A, theta_deg: 0, phi_deg: 0}\n"
                         "      - {label: 1C, theta_deg: 0, phi_deg: 180}\n";
  const std::string db = d.File("a.db");
  const test::CommandResult r = test::RunDtgcal({"run", "--seed", "1", "--backend", "sim", "--plan",
                                                 plan, "--archive", db, "--session", "s"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  hw::Archive archive(db, hw::OpenMode::kReadOnly);
  const std::int64_t session = archive.FindSession("s")->id;
  for (const hw::PositionRecord& p : archive.Positions(session)) {
    const auto m = archive.CompleteMeasurementOf(p.id);
    ASSERT_TRUE(m.has_value()) << p.label;
    EXPECT_EQ(m->samples, 8) << p.label;
  }
}

INSTANTIATE_TEST_SUITE_P(Rates, SlowRate, ::testing::Values(5.0, 2.0, 0.5));

}  // namespace
}  // namespace dtg

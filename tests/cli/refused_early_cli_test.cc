// Refused before anything is made (issue 29): a plan angle the stand cannot reach is named at its
// line by every command that reads plans and leaves no archive; a passport that does not parse is
// refused by certify before the session, not after the stand time is spent.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "shipped_paths.h"
#include "support/test_support.h"

namespace dtg {
namespace {

using test::FileExists;
using test::ReadFile;
using test::RunDtgcal;

TEST(RefusedEarly, AnOffGridAngleIsNamedAtItsLineByEveryPlanReader) {
  test::ScratchDir d;
  std::string plan = ReadFile(test::kShippedPlan);
  const std::size_t at = plan.find("phi_deg: 90");
  ASSERT_NE(at, std::string::npos);
  plan.replace(at, 11, "phi_deg: 30");
  const int line = 1 + static_cast<int>(std::count(plan.begin(), plan.begin() + at, '\n'));
  d.Write("p.yaml", plan);
  const std::string p = d.File("p.yaml");
  const std::vector<std::vector<std::string>> commands = {
      {"run", "--backend", "sim", "--plan", p, "--archive", d.File("r.db")},
      {"simulate", "--plan", p, "--gyro", test::kShippedGyro, "--lat", "55.75", "--csv",
       d.File("x.csv")},
      {"plan", p, "--lat", "55.75"},
      {"certify", "--backend", "sim", "--plan", p, "--archive", d.File("c.db")}};
  for (const std::vector<std::string>& args : commands) {
    const test::CommandResult r = RunDtgcal(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(p + ":" + std::to_string(line) + ":"), std::string::npos)
        << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("[plan.angle-off-grid]"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(d.Files() == std::vector<std::string>{"p.yaml"}) << "a refused command made a file";
}

TEST(RefusedEarly, CertifyRefusesABadPassportBeforeTheSession) {
  test::ScratchDir d;
  d.Write("pp.json", R"({"format": "dtg-stand-passport/1", "stand": "a", "stand": "b"})");
  const test::CommandResult r = RunDtgcal({"certify", "--backend", "sim", "--archive",
                                           d.File("c.db"), "--passport", d.File("pp.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("[passport.duplicate]"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("sampling"), std::string::npos) << "the session ran first:\n" << r.err;
  EXPECT_FALSE(FileExists(d.File("c.db")));
}

}  // namespace
}  // namespace dtg

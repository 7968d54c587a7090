// Input friction (issue 11, item 7): a CSV with ';' or tabs or decimal commas, a mistyped
// subcommand and a wrong session name each get a message that says what is wrong and where.
#include <gtest/gtest.h>

#include <string>

#include "support/test_support.h"

namespace dtg {
namespace {

using test::RunDtgcal;
using test::ScratchDir;

const std::string kHeader = "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA\n";

test::CommandResult Solve(const ScratchDir& d, const std::string& text) {
  d.Write("m.csv", text);
  return RunDtgcal({"solve", d.File("m.csv"), "--lat", "55.75"});
}

TEST(InputFriction, ASemicolonOrTabCsvNamesTheDelimiter) {
  ScratchDir d;
  const test::CommandResult semi =
      Solve(d, "# comment\nstart;position;theta_deg;phi_deg;Jx_mA;Jy_mA\ns1;1A;0;0;0,1;0,2\n");
  EXPECT_EQ(semi.exit_code, 2);
  EXPECT_NE(semi.err.find(d.File("m.csv") + ":2:6:"), std::string::npos) << semi.err;
  EXPECT_NE(semi.err.find("';'"), std::string::npos) << semi.err;
  EXPECT_NE(semi.err.find("csv.delimiter"), std::string::npos) << semi.err;
  const test::CommandResult tab =
      Solve(d, "start\tposition\ttheta_deg\tphi_deg\tJx_mA\tJy_mA\ns1\t1A\t0\t0\t0.1\t0.2\n");
  EXPECT_EQ(tab.exit_code, 2);
  EXPECT_NE(tab.err.find("tabs"), std::string::npos) << tab.err;
  EXPECT_NE(tab.err.find(d.File("m.csv") + ":1:"), std::string::npos) << tab.err;
}

TEST(InputFriction, ADecimalCommaIsNamedWithItsLine) {
  ScratchDir d;
  // Line 3: "1,5" split Jy_mA into two fields.
  const test::CommandResult r = Solve(d, kHeader + "s1,1A,0,0,0.1,0.2\ns1,1B,0,90,0.1,1,5\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d.File("m.csv") + ":3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("decimal comma"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'1,5'"), std::string::npos) << r.err;
  // Quoted, the comma stays in one field.
  const test::CommandResult q = Solve(d, kHeader + "s1,1A,0,0,0.1,\"0,2\"\n");
  EXPECT_EQ(q.exit_code, 2);
  EXPECT_NE(q.err.find("decimal comma"), std::string::npos) << q.err;
  EXPECT_NE(q.err.find(d.File("m.csv") + ":2:"), std::string::npos) << q.err;
}

TEST(InputFriction, AMistypedSubcommandGetsASuggestion) {
  const test::CommandResult r = RunDtgcal({"certfy", "--archive", "x.db"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'certfy' (did you mean certify?)"), std::string::npos)
      << r.err;
  const test::CommandResult far = RunDtgcal({"frobnicate"});
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("solve"), std::string::npos) << far.err;  // the list instead
}

TEST(InputFriction, AWrongSessionNameListsTheSessions) {
  ScratchDir d;
  d.Write("tiny.yaml",
          "format: dtg-test-plan/1\nname: tiny\nsample_rate_hz: 100\ndwell_s: 1\nsettle_s: 0\n"
          "starts:\n  - id: s1\n    positions:\n      - {label: 1A, theta_deg: 0, phi_deg: 0}\n"
          "      - {label: 1C, theta_deg: 0, phi_deg: 180}\n");
  for (const char* name : {"alpha", "beta"}) {
    const test::CommandResult run =
        RunDtgcal({"run", "--seed", "1", "--plan", d.File("tiny.yaml"), "--archive", d.File("a.db"),
                   "--session", name, "--sim-model", "first-order"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  const test::CommandResult r =
      RunDtgcal({"export", d.File("a.db"), "--session", "gamma", "--csv", d.File("o.csv")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no session 'gamma'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("alpha"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("beta"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dtg

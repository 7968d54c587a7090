// An output path that names an input, the archive or another output is refused with exit 2
// (request.output-clash) before anything is written, and the input is left byte for byte (issue 14:
// `export a.db --session S --csv a.db` used to turn the archive into a CSV, exit 0).
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "shipped_paths.h"
#include "support/test_support.h"

namespace dtg {
namespace {

using test::FileExists;
using test::ReadFile;
using test::RunDtgcal;
using test::ScratchDir;

const std::string& kCsv = test::kExampleCsv;
const std::string& kPassport = test::kExamplePassport;
const std::string& kPlan = test::kShippedPlan;
const std::string& kGyro = test::kShippedGyro;

// Runs `args`, expects the clash naming both options, and `victim` unchanged.
void ExpectClash(const std::vector<std::string>& args, const std::string& victim,
                 const std::string& option_a, const std::string& option_b) {
  const std::string before = FileExists(victim) ? ReadFile(victim) : "";
  const test::CommandResult r = RunDtgcal(args);
  std::string line;
  for (const std::string& a : args) line += a + " ";
  EXPECT_EQ(r.exit_code, 2) << line << "\n" << r.err;
  EXPECT_NE(r.err.find("[request.output-clash]"), std::string::npos) << line << "\n" << r.err;
  EXPECT_NE(r.err.find(option_a), std::string::npos) << line << "\n" << r.err;
  EXPECT_NE(r.err.find(option_b), std::string::npos) << line << "\n" << r.err;
  if (!before.empty()) {
    EXPECT_EQ(ReadFile(victim), before) << line;
  } else {
    EXPECT_FALSE(FileExists(victim)) << line;
  }
}

TEST(OutputClash, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  ScratchDir d;
  d.Write("m.csv", ReadFile(kCsv));
  d.Write("pp.json", ReadFile(kPassport));
  d.Write("p.yaml", ReadFile(kPlan));
  d.Write("g.yaml", ReadFile(kGyro));
  d.Write("a.db", "not an archive, but the clash is found before it is opened\n");
  d.Write("site.yaml", "latitude_deg: 55.75\n");
  const std::string m = d.File("m.csv"), pp = d.File("pp.json"), p = d.File("p.yaml");
  const std::string g = d.File("g.yaml"), a = d.File("a.db"), site = d.File("site.yaml");
  ExpectClash({"solve", m, "--lat", "55.75", "--json", m}, m, "--json", "measurements");
  ExpectClash({"solve", m, "--lat", "55.75", "--passport", pp, "--json", pp}, pp, "--json",
              "--passport");
  ExpectClash({"solve", m, "--site", site, "--json", site}, site, "--json", "--site");
  ExpectClash({"export", a, "--session", "S", "--csv", a}, a, "--csv", "ARCHIVE");
  ExpectClash({"export", a, "--session", "S", "--samples", a}, a, "--samples", "ARCHIVE");
  ExpectClash({"allan", m, "--json", m}, m, "--json", "SAMPLES");
  ExpectClash({"history", a, "--gyro", "G", "--plot", a}, a, "--plot", "ARCHIVE");
  ExpectClash({"report", a, "--session", "S", "--out", d.path(), "--no-pdf", "--spec",
               d.File("certificate.html")},
              d.File("certificate.html"), "--out", "--spec");
  ExpectClash({"simulate", "--plan", p, "--gyro", g, "--lat", "55.75", "--csv", p}, p, "--csv",
              "--plan");
  ExpectClash({"simulate", "--plan", p, "--gyro", g, "--lat", "55.75", "--csv", d.File("o.csv"),
               "--samples-out", g},
              g, "--samples-out", "--gyro");
  ExpectClash({"certify", "--archive", a, "--csv", a}, a, "--csv", "--archive");
  ExpectClash({"certify", "--archive", d.File("c.db"), "--json", pp, "--passport", pp}, pp,
              "--json", "--passport");
  ExpectClash({"run", "--plan", p, "--archive", p}, p, "--archive", "--plan");
  ExpectClash({"plan", p, "--lat", "55.75", "--json", p}, p, "--json", "PLAN.yaml");
  // The study file where the study writes its trials.
  d.Write("trials.csv", "format: dtg-study/1\n");
  ExpectClash({"study", "run", d.File("trials.csv"), "--out", d.path()}, d.File("trials.csv"),
              "--out", "STUDY.yaml");
}

TEST(OutputClash, TwoOutputsInOneFileAreRefusedAndNothingWritten) {
  ScratchDir d;
  const std::string o = d.File("o.csv");
  ExpectClash({"simulate", "--plan", kPlan, "--gyro", kGyro, "--lat", "55.75", "--csv", o,
               "--truth-json", o},
              o, "--truth-json", "--csv");
  ExpectClash({"certify", "--archive", d.File("c.db"), "--csv", o, "--json", o}, o, "--json",
              "--csv");
  // Certify's result JSON where its certificate's JSON goes (it would be refused as an existing
  // certificate after the run).
  ExpectClash({"certify", "--archive", d.File("c.db"), "--json", d.File("cert/certificate.json"),
               "--report", d.File("cert"), "--no-pdf"},
              d.File("cert/certificate.json"), "--json", "--report");
  EXPECT_FALSE(FileExists(d.File("c.db")));  // refused before the archive was created
}

TEST(OutputClash, TheSameFileUnderAnotherNameIsFoundByItsIdentity) {
  ScratchDir d;
  d.Write("m.csv", ReadFile(kCsv));
  const std::string m = d.File("m.csv");
  ASSERT_EQ(::link(m.c_str(), d.File("hard.csv").c_str()), 0);
  ASSERT_EQ(::symlink(m.c_str(), d.File("soft.csv").c_str()), 0);
  ExpectClash({"solve", m, "--lat", "55.75", "--json", d.File("hard.csv")}, m, "--json",
              "measurements");
  ExpectClash({"solve", m, "--lat", "55.75", "--json", d.File("soft.csv")}, m, "--json",
              "measurements");
  ExpectClash({"solve", d.path() + "/./m.csv", "--lat", "55.75", "--json", m}, m, "--json",
              "measurements");
  // Different files are not a clash.
  EXPECT_EQ(RunDtgcal({"solve", m, "--lat", "55.75", "--json", d.File("r.json")}).exit_code, 0);
}

}  // namespace
}  // namespace dtg

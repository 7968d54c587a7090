// An output path that names an input, the archive or another output is refused with exit 2
// (request.output-clash) before anything is written, and the input is left byte for byte (issue 14:
// `export a.db --session S --csv a.db` used to turn the archive into a CSV, exit 0).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <thread>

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

// Two outputs that do not exist yet, spelled differently (issue 29: `--csv x.csv --samples-out
// ./x.csv` wrote the samples over the measurements): the same directory and name is one file.
TEST(OutputClash, NewOutputsSpelledDifferentlyAreOneFile) {
  ScratchDir d;
  ASSERT_EQ(::mkdir(d.File("sub").c_str(), 0755), 0);
  ASSERT_EQ(::symlink(d.path().c_str(), d.File("link").c_str()), 0);
  const std::string x = d.File("x.csv");
  for (const std::string& other :
       {d.path() + "/./x.csv", d.path() + "/sub/../x.csv", d.File("link") + "/x.csv"})
    ExpectClash({"simulate", "--plan", kPlan, "--gyro", kGyro, "--lat", "55.75", "--csv", x,
                 "--samples-out", other},
                x, "--samples-out", "--csv");
  // Relative spellings, from the directory itself (the child inherits the working directory).
  char* here = ::getcwd(nullptr, 0);
  ASSERT_EQ(::chdir(d.path().c_str()), 0);
  const test::CommandResult r = RunDtgcal({"simulate", "--plan", kPlan, "--gyro", kGyro, "--lat",
                                           "55.75", "--csv", "x.csv", "--samples-out", "./x.csv"});
  ASSERT_EQ(::chdir(here), 0);
  std::free(here);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("[request.output-clash]"), std::string::npos) << r.err;
  EXPECT_TRUE(d.Files() == std::vector<std::string>({"link", "sub"}));
}

// A device or a FIFO is written in place and stays what it is; a symlink's target is written and
// the link kept; a directory is refused before anything runs, as is a missing directory.
TEST(OutputKind, StreamsStayStreamsLinksStayLinksDirectoriesAreRefused) {
  ScratchDir d;
  const std::vector<std::string> sim = {"simulate", "--plan", kPlan,  "--gyro",
                                        kGyro,      "--lat",  "55.75"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = sim;
    args.insert(args.end(), extra.begin(), extra.end());
    return RunDtgcal(args);
  };
  ASSERT_EQ(::symlink("/dev/null", d.File("null-link").c_str()), 0);
  EXPECT_EQ(with({"--csv", "/dev/null", "--truth-json", "/dev/null"}).exit_code, 0);
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(with({"--csv", d.File("null-link")}).exit_code, 0);
  ASSERT_EQ(::lstat(d.File("null-link").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));

  ASSERT_EQ(::symlink("target.csv", d.File("link.csv").c_str()), 0);
  EXPECT_EQ(with({"--csv", d.File("link.csv")}).exit_code, 0);
  ASSERT_EQ(::lstat(d.File("link.csv").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_NE(ReadFile(d.File("target.csv")).find("GVK6-T2"), std::string::npos);

  ASSERT_EQ(::mkfifo(d.File("fifo").c_str(), 0644), 0);
  std::string from_fifo;
  std::thread reader([&] { from_fifo = ReadFile(d.File("fifo")); });
  EXPECT_EQ(with({"--csv", d.File("fifo")}).exit_code, 0);
  reader.join();
  EXPECT_NE(from_fifo.find("GVK6-T2"), std::string::npos);
  ASSERT_EQ(::lstat(d.File("fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));

  ASSERT_EQ(::mkdir(d.File("dir").c_str(), 0755), 0);
  test::CommandResult r = with({"--csv", d.File("dir")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("[request.output-kind]"), std::string::npos) << r.err;
  r = RunDtgcal({"certify", "--backend", "sim", "--archive", d.File("a.db"), "--json",
                 d.File("nodir/r.json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("[output.open]"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(d.File("a.db")));  // refused before the archive was made
}

}  // namespace
}  // namespace dtg

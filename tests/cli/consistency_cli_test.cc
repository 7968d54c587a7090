// The consistency gate through the built dtgcal (issue 11): gross errors are refused with exit 3
// fit.inconsistent and no output file, clean data pass, --accept-inconsistent keeps the result
// flagged, and certify stores nothing inconsistent unless told to (then every listing flags it).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dtg/measurements.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

std::string Data() { return std::string(DTG_SOURCE_DIR) + "/data/"; }

// A simulated measurements file of the given plan with sigma columns.
std::string Simulate(const ScratchDir& dir, const std::string& plan, int seed) {
  const std::string csv = dir.File("m" + std::to_string(seed) + ".csv");
  const CommandResult r = RunDtgcal({"simulate", "--plan", Data() + "plans/" + plan, "--gyro",
                                     Data() + "gyros/table2.yaml", "--lat", "55.75", "--seed",
                                     std::to_string(seed), "--level", "means", "--csv", csv});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return csv;
}

void ExpectRefused(const std::vector<std::string>& args, const std::string& json,
                   const std::string& named) {
  const CommandResult r = RunDtgcal(args);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("[fit.inconsistent]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(json));
}

TEST(ConsistencyCli, CleanSetsPassEveryMethod) {
  ScratchDir dir;
  const std::string csv = Simulate(dir, "eight-position.yaml", 11);
  for (const char* method : {"analytic", "iterative", "joint"}) {
    const CommandResult r = RunDtgcal({"solve", csv, "--lat", "55.75", "--method", method, "--json",
                                       dir.File(std::string(method) + ".json")});
    ASSERT_EQ(r.exit_code, 0) << method << r.err;
    EXPECT_NE(r.out.find(": consistent"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("site: latitude 55.75 deg"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(ReadFile(dir.File(std::string(method) + ".json")));
    EXPECT_TRUE(j["fit"]["consistent"].get<bool>());
    EXPECT_GE(j["fit"]["p_value"].get<double>(), 1e-3);
    EXPECT_EQ(j["rows"].size(), 8u);
    EXPECT_TRUE(j["gyros"][0]["parameters"]["Kx"].contains("U95"));
  }
}

// One row 20 sigma off: refused by every method, naming the row (on the seed's plan the four
// positions of its start fit an offset equally well: it is named among them); accepted and
// flagged with --accept-inconsistent.
TEST(ConsistencyCli, OutlierRefusedThenAcceptedFlagged) {
  ScratchDir dir;
  MeasurementSet set = ReadMeasurementsCsv(Simulate(dir, "eight-position.yaml", 12));
  set.rows[2].J_mA(0) += 20 * (*set.rows[2].sigma_J_mA)(0);
  WriteMeasurementsCsv(dir.File("bad.csv"), set);
  for (const char* method : {"analytic", "joint"})
    ExpectRefused({"solve", dir.File("bad.csv"), "--lat", "55.75", "--method", method, "--json",
                   dir.File("r.json")},
                  dir.File("r.json"), set.rows[2].start + " " + set.rows[2].position);
  const CommandResult r = RunDtgcal({"solve", dir.File("bad.csv"), "--lat", "55.75",
                                     "--accept-inconsistent", "--json", dir.File("r.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("INCONSISTENT"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(ReadFile(dir.File("r.json")));
  EXPECT_FALSE(j["fit"]["consistent"].get<bool>());
}

// The base not turned: rows claim azimuths 90/180/270 deg but were measured at 0 deg.
TEST(ConsistencyCli, BaseNotTurnedIsRefused) {
  ScratchDir dir;
  const MeasurementSet turned = ReadMeasurementsCsv(Simulate(dir, "four-azimuths.yaml", 13));
  const MeasurementSet at_zero = ReadMeasurementsCsv(Simulate(dir, "four-azimuths.yaml", 13));
  MeasurementSet set = turned;
  // Currents of each row replaced by those of the same label and run at azimuth 0.
  for (MeasurementRow& r : set.rows)
    for (const MeasurementRow& z : at_zero.rows)
      if (z.position == r.position && z.base_azimuth_deg == 0.0) r.J_mA = z.J_mA;
  WriteMeasurementsCsv(dir.File("bad.csv"), set);
  for (const char* method : {"analytic", "joint"})
    ExpectRefused({"solve", dir.File("bad.csv"), "--lat", "55.75", "--method", method, "--json",
                   dir.File("r.json")},
                  dir.File("r.json"), "Rows that contribute most");
}

// A drift jump inside a start (the second half of start s1 after its first row shifted by 0.1 deg/h
// in x).
TEST(ConsistencyCli, DriftJumpIsRefused) {
  ScratchDir dir;
  MeasurementSet set = ReadMeasurementsCsv(Simulate(dir, "four-azimuths.yaml", 14));
  int seen = 0;
  const std::string start = set.rows.front().start;
  for (MeasurementRow& r : set.rows)
    if (r.start == start && seen++ >= 1) r.J_mA(0) -= 0.1 / 74.9;  // w = K J: dJ = -dw / K
  WriteMeasurementsCsv(dir.File("bad.csv"), set);
  ExpectRefused({"solve", dir.File("bad.csv"), "--lat", "55.75", "--method", "joint", "--json",
                 dir.File("r.json")},
                dir.File("r.json"), "start " + start);
}

TEST(ConsistencyCli, OptionsAreChecked) {
  ScratchDir dir;
  const std::string csv = Simulate(dir, "eight-position.yaml", 15);
  EXPECT_EQ(RunDtgcal({"solve", csv, "--lat", "55.75", "--consistency-alpha", "0"}).exit_code, 2);
  EXPECT_EQ(RunDtgcal({"solve", csv, "--lat", "55.75", "--consistency-alpha", "1.5"}).exit_code, 2);
  EXPECT_EQ(
      RunDtgcal({"solve", csv, "--lat", "55.75", "--drift-walk-deg-h-rth", "-1e-3"}).exit_code, 2);
  // Priors need the passport to be estimated.
  const CommandResult r = RunDtgcal({"solve", csv, "--lat", "55.75", "--level-prior-arcsec", "10"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--estimate-passport"), std::string::npos) << r.err;
}

// An exact fit with thousands of degrees of freedom (issue 29): the example's eight rows over
// 300 starts give 3,592 dof and chi2 ~ 1e-24, whose p-value overflowed Boost's tgamma (Gamma of
// dof / 2 beyond 1755) and ended in cli.unexpected; the same with estimated sigmas (the F-test
// and Bartlett's test over 2,400 rows) and without sigmas (the studentized residual's t). The
// data fit exactly, so each test must say p = 1.
TEST(ConsistencyCli, ExactFitWithThousandsOfDegreesOfFreedom) {
  ScratchDir dir;
  const MeasurementSet one = ReadMeasurementsCsv(Data() + "examples/table2-turned-base.csv");
  struct Case {
    const char* name;
    const char* test;
  };
  for (const Case c : {Case{"known", "chi2("}, Case{"estimated", "F("},
                       Case{"none", "max studentized residual"}}) {
    MeasurementSet set = one;
    set.rows.clear();
    for (int s = 0; s < 300; ++s)
      for (MeasurementRow r : one.rows) {
        r.start += "_" + std::to_string(s);
        if (std::string(c.name) == "estimated") r.sigma_dof = 15;
        if (std::string(c.name) == "none") r.sigma_J_mA.reset();
        set.rows.push_back(r);
      }
    const std::string csv = dir.File(std::string(c.name) + ".csv");
    WriteMeasurementsCsv(csv, set);
    const std::string json = dir.File(std::string(c.name) + ".json");
    const CommandResult r = RunDtgcal({"solve", csv, "--lat", "55.75", "--json", json});
    ASSERT_EQ(r.exit_code, 0) << c.name << r.err;
    EXPECT_EQ(r.err.find("unexpected"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find(std::string("consistency: ") + c.test), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(ReadFile(json));
    EXPECT_GT(j["fit"]["dof"].get<int>(), 3510) << c.name;  // Gamma(dof / 2) overflows above 3,510
    EXPECT_EQ(j["fit"]["p_value"].get<double>(), 1.0) << c.name;
    EXPECT_TRUE(j["fit"]["consistent"].get<bool>()) << c.name;
  }
}

// The latitude in DMS with spaces is read; a bad one lists the accepted forms.
TEST(ConsistencyCli, LatitudeForms) {
  ScratchDir dir;
  const std::string csv = Simulate(dir, "eight-position.yaml", 16);
  const CommandResult spaced = RunDtgcal({"solve", csv, "--lat", "55 45 00 N"});
  ASSERT_EQ(spaced.exit_code, 0) << spaced.err;
  EXPECT_NE(spaced.out.find("site: latitude 55.75 deg"), std::string::npos) << spaced.out;
  const CommandResult bad = RunDtgcal({"solve", csv, "--lat", "55 north"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("accepted forms"), std::string::npos) << bad.err;
}

// certify on a real backend needs the site.
TEST(ConsistencyCli, RealBackendNeedsTheSite) {
  ScratchDir dir;
  const CommandResult r =
      RunDtgcal({"certify", "--backend", "tcp:127.0.0.1:1", "--archive", dir.File("a.db")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("[request.site]"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(dir.File("a.db")));
}

}  // namespace
}  // namespace dtg::test

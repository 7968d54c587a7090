// Plausibility through the built dtgcal (issue 25, item 6): a label swap or a reversed axis fits
// the seed's plan as well as the right set-up (chi2 unchanged, exit 0 without a specification),
// and a specification with plausible ranges refuses it (exit 3 fit.implausible) naming the values
// and the cause, with no output file; certify stores nothing implausible and keeps the session.
//
// Expected values come from outside dtgcal: the numpy model's example (data/examples/
// table2-ideal.csv, truth table2-truth.json), the simulator's gyro (data/gyros/table2.yaml) and
// seed eq. 2 on the eight-position plan (docs/physics.md section 8), under which the currents of
// 1B (w_case = (w_r, 0), n = 0) recorded as 1D's (w_case = (-w_r, 0)) are fitted exactly by
// Kx' = -Kx and, from the spin-horizontal start's x row, wgx' = 2 w_b - wgx.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "dtg/measurements.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

std::string Data() { return std::string(DTG_SOURCE_DIR) + "/data/"; }
std::string ShippedSpec() { return Data() + "specs/gvk6.yaml"; }

// Table 2 (data/examples/table2-truth.json, data/gyros/table2.yaml).
constexpr double kKx = 74.932, kWgx = 2.05;
// w_b = W sin(lat), W = 15.0410669 deg/h, lat 55.75 deg (docs/physics.md section 6).
const double kWb_deg_h = 15.0410669 * std::sin(55.75 * M_PI / 180.0);

// The currents measured at one position recorded under the other, and the reverse.
void SwapMeasured(MeasurementSet* set, const std::string& a, const std::string& b) {
  MeasurementRow* ra = nullptr;
  MeasurementRow* rb = nullptr;
  for (MeasurementRow& r : set->rows) {
    if (r.position == a) ra = &r;
    if (r.position == b) rb = &r;
  }
  ASSERT_TRUE(ra && rb);
  std::swap(ra->J_mA, rb->J_mA);
  std::swap(ra->sigma_J_mA, rb->sigma_J_mA);
}

// The number printed after `key` in `text` (e.g. "Kx = "); NaN when absent.
double NumberAfter(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + key.size()));
}

std::string Solve(const ScratchDir& dir, const std::string& csv, const std::string& spec,
                  CommandResult* r) {
  const std::string json = dir.File("r.json");
  std::vector<std::string> args = {"solve", csv, "--lat", "55.75", "--json", json};
  if (!spec.empty()) args.insert(args.end(), {"--spec", spec});
  *r = RunDtgcal(args);
  return json;
}

nlohmann::json Param(const nlohmann::json& result, const char* name) {
  return result["gyros"][0]["parameters"][name];
}

TEST(PlausibilityCli, ALabelSwapFitsAsWellAndIsRefusedNamingKxAndTheSwap) {
  ScratchDir dir;
  MeasurementSet set = ReadMeasurementsCsv(Data() + "examples/table2-ideal.csv");
  SwapMeasured(&set, "1B", "1D");
  WriteMeasurementsCsv(dir.File("swapped.csv"), set);

  // Without plausible ranges: a result, exit 0, with the image of the swap and the same chi2 as
  // the right data (no consistency test can see it).
  CommandResult right;
  const double right_chi2 = nlohmann::json::parse(
      ReadFile(Solve(dir, Data() + "examples/table2-ideal.csv", "", &right)))["fit"]["chi2"];
  ASSERT_EQ(right.exit_code, 0) << right.err;
  dir.Write("limits-only.yaml",
            "format: dtg-gyro-spec/1\nparameters:\n  Kx: {nominal: 75, tolerance: 0.5}\n"
            "  wgx: {nominal: 0, tolerance: 3}\n");
  CommandResult r;
  const std::string json = Solve(dir, dir.File("swapped.csv"), dir.File("limits-only.yaml"), &r);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json swapped = nlohmann::json::parse(ReadFile(json));
  EXPECT_NEAR(Param(swapped, "Kx")["value"].get<double>(), -kKx, 1e-3);
  EXPECT_NEAR(Param(swapped, "wgx")["value"].get<double>(), 2 * kWb_deg_h - kWgx, 1e-3);
  EXPECT_NEAR(swapped["fit"]["chi2"].get<double>(), right_chi2, 1e-9 + 1e-6 * right_chi2);

  // With the shipped specification's ranges: refused, nothing written.
  std::filesystem::remove(json);
  Solve(dir, dir.File("swapped.csv"), ShippedSpec(), &r);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("[fit.implausible]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--spec"), std::string::npos) << r.err;
  EXPECT_NEAR(NumberAfter(r.err, "Kx = "), -kKx, 1e-3) << r.err;
  EXPECT_NEAR(NumberAfter(r.err, "wgx = "), 2 * kWb_deg_h - kWgx, 1e-3) << r.err;
  EXPECT_NE(r.err.find("plausible [50, 100] deg/h/mA"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("swapped or mislabelled"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1B and 1D"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("polarity"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(json));

  // The right data pass the same specification.
  Solve(dir, Data() + "examples/table2-ideal.csv", ShippedSpec(), &r);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// The case: a simulated session (the Table 2 gyro, noise) with 1B and 1D swapped.
TEST(PlausibilityCli, ALabelSwapOfASimulatedSessionIsRefused) {
  ScratchDir dir;
  const std::string csv = dir.File("sim.csv");
  const CommandResult sim = RunDtgcal({"simulate", "--plan", Data() + "plans/eight-position.yaml",
                                       "--gyro", Data() + "gyros/table2.yaml", "--lat", "55.75",
                                       "--seed", "7", "--level", "means", "--csv", csv});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  MeasurementSet set = ReadMeasurementsCsv(csv);
  SwapMeasured(&set, "1B", "1D");
  WriteMeasurementsCsv(dir.File("swapped.csv"), set);
  CommandResult r;
  const std::string json = Solve(dir, dir.File("swapped.csv"), "", &r);
  ASSERT_EQ(r.exit_code, 0) << r.err;  // consistent: the swap is invisible to chi2
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  const nlohmann::json kx = Param(j, "Kx"), wgx = Param(j, "wgx");
  EXPECT_NEAR(kx["value"].get<double>(), -kKx, 5 * kx["sigma"].get<double>());
  EXPECT_NEAR(wgx["value"].get<double>(), 2 * kWb_deg_h - kWgx, 5 * wgx["sigma"].get<double>());
  EXPECT_TRUE(j["fit"]["consistent"].get<bool>());
  std::filesystem::remove(json);
  Solve(dir, dir.File("swapped.csv"), ShippedSpec(), &r);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("[fit.implausible]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1B and 1D"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(json));
}

// Jx recorded with the wrong sign: K' = K diag(-1, 1), the drifts unchanged.
TEST(PlausibilityCli, AReversedAxisIsNamedAPolarity) {
  ScratchDir dir;
  MeasurementSet set = ReadMeasurementsCsv(Data() + "examples/table2-ideal.csv");
  for (MeasurementRow& row : set.rows) row.J_mA(0) = -row.J_mA(0);
  WriteMeasurementsCsv(dir.File("reversed.csv"), set);
  CommandResult r;
  const std::string json = Solve(dir, dir.File("reversed.csv"), ShippedSpec(), &r);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("[fit.implausible]"), std::string::npos) << r.err;
  EXPECT_NEAR(NumberAfter(r.err, "Kx = "), -kKx, 1e-3) << r.err;
  EXPECT_NE(r.err.find("polarity"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("x axis"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("wgx ="), std::string::npos) << r.err;  // the drifts stay plausible
  EXPECT_EQ(r.err.find("swapped"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(json));
}

// certify --spec without --report: the result of a gyro the specification does not describe
// (another model, K about 200) is not stored; the measured session stays and, resumed with the
// right specification, is stored.
TEST(PlausibilityCli, CertifyStoresNothingImplausibleAndTheSessionStays) {
  ScratchDir dir;
  dir.Write("other.yaml",
            "format: dtg-gyro-spec/1\nname: another model\nparameters:\n"
            "  Kx: {plausible: [150, 250]}\n  Ky: {plausible: [150, 250]}\n");
  const std::string db = dir.File("a.db");
  const std::vector<std::string> common = {"certify",         "--seed",    "1", "--sim-model",
                                           "first-order",     "--archive", db,  "--json",
                                           dir.File("r.json")};
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--session", "t1", "--spec", dir.File("other.yaml")});
  CommandResult r = RunDtgcal(args);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("[fit.implausible]"), std::string::npos) << r.err;
  // The Table 2 gyro's scale factors (sigma about 0.07: within 0.5 of the truth).
  EXPECT_NEAR(NumberAfter(r.err, "Kx = "), kKx, 0.5) << r.err;
  EXPECT_NEAR(NumberAfter(r.err, "Ky = "), 74.437, 0.5) << r.err;
  EXPECT_NE(r.err.find("plausible [150, 250]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--resume t1"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(dir.File("r.json")));
  const CommandResult listed = RunDtgcal({"sessions", db});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_NE(listed.out.find("complete"), std::string::npos) << listed.out;
  EXPECT_EQ(listed.out.find("calibration result"), std::string::npos) << listed.out;

  args = common;
  args.insert(args.end(), {"--resume", "t1", "--spec", ShippedSpec()});
  r = RunDtgcal(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("result 1)"), std::string::npos) << r.out;
  EXPECT_TRUE(FileExists(dir.File("r.json")));
}

}  // namespace
}  // namespace dtg::test

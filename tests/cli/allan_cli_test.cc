// dtgcal allan as a user runs it: on simulate's raw samples, on an archive session (and on what
// export --samples writes of it), in deg/h through a solved K, with its figure, its bad inputs and
// the dwell it feeds to `dtgcal plan`. Expected numbers are computed here from the samples.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/test_support.h"

namespace dtg::test {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data";

// The x and y currents of each position of a raw-samples file, read plainly.
std::map<std::string, std::vector<std::array<double, 2>>> ReadColumns(const std::string& path) {
  std::map<std::string, std::vector<std::array<double, 2>>> out;
  std::istringstream in(ReadFile(path));
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line, "start,position,t_s,Jx_mA,Jy_mA");
      header = true;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    out[f[1]].push_back({std::stod(f[3]), std::stod(f[4])});
  }
  return out;
}

// ADEV at m = 1 straight from its definition: sqrt(mean of squared successive differences / 2).
double AdevOfOneSample(const std::vector<double>& y) {
  double s = 0;
  for (std::size_t i = 1; i < y.size(); ++i) s += (y[i] - y[i - 1]) * (y[i] - y[i - 1]);
  return std::sqrt(s / (2.0 * static_cast<double>(y.size() - 1)));
}

// The shipped plan and gyro simulated with every sample kept: m.csv and raw.csv in `dir`.
void SimulateSamples(const ScratchDir& dir) {
  const auto sim = RunDtgcal({"simulate", "--plan", kData + "/plans/eight-position.yaml", "--gyro",
                              kData + "/gyros/table2.yaml", "--lat", "55.75", "--csv",
                              dir.File("m.csv"), "--samples-out", dir.File("raw.csv")});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
}

nlohmann::json Json(const std::string& path) { return nlohmann::json::parse(ReadFile(path)); }

const nlohmann::json& Series(const nlohmann::json& doc, const std::string& position,
                             const std::string& axis) {
  for (const nlohmann::json& s : doc["series"])
    if (s["position"] == position && s["axis"] == axis) return s;
  throw std::runtime_error("no series " + position + "/" + axis);
}

TEST(AllanCli, SimulatedSamplesGiveEveryPositionAndAxisWithItsFigure) {
  ScratchDir dir;
  ASSERT_NO_FATAL_FAILURE(SimulateSamples(dir));
  const auto r = RunDtgcal(
      {"allan", dir.File("raw.csv"), "--json", dir.File("a.json"), "--plot", dir.File("fig")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("angle_random_walk"), std::string::npos);
  EXPECT_NE(r.out.find("recommended dwell"), std::string::npos);
  const nlohmann::json doc = Json(dir.File("a.json"));
  EXPECT_EQ(doc["format"], "dtg-allan/1");
  ASSERT_EQ(doc["series"].size(), 16u);  // 8 positions x 2 axes
  const auto columns = ReadColumns(dir.File("raw.csv"));
  for (const auto& [position, samples] : columns)
    for (int axis = 0; axis < 2; ++axis) {
      const nlohmann::json& s = Series(doc, position, axis ? "y" : "x");
      std::vector<double> y;
      for (const auto& v : samples) y.push_back(v[axis]);
      EXPECT_EQ(s["unit"], "mA");
      EXPECT_NEAR(s["rate_hz"].get<double>(), 100.0, 1e-9);  // the plan's sample_rate_hz
      const nlohmann::json& p0 = s["points"][0];
      EXPECT_NEAR(p0["tau_s"].get<double>(), 0.01, 1e-12);
      EXPECT_EQ(p0["n"].get<long>(), static_cast<long>(y.size()) - 1);
      EXPECT_NEAR(p0["adev"].get<double>() / AdevOfOneSample(y), 1.0, 1e-9) << position;
      const double m_last = s["points"].back()["m"].get<double>();
      EXPECT_LE(m_last, y.size() / 4.0);
      EXPECT_GT(m_last, y.size() / 8.0);  // octaves up to N/4
      for (const nlohmann::json& p : s["points"]) {
        EXPECT_LT(p["ci95"][0].get<double>(), p["ci68"][0].get<double>());
        EXPECT_LT(p["ci68"][0].get<double>(), p["adev"].get<double>());
        EXPECT_GT(p["ci68"][1].get<double>(), p["adev"].get<double>());
        EXPECT_GT(p["ci95"][1].get<double>(), p["ci68"][1].get<double>());
      }
      for (const char* term : {"quantization", "angle_random_walk", "bias_instability",
                               "rate_random_walk", "rate_ramp"})
        EXPECT_TRUE(s["terms"].contains(term)) << term;
    }
  EXPECT_EQ(ReadFile(dir.File("fig.png")).substr(1, 3), "PNG");
  EXPECT_NE(ReadFile(dir.File("fig.svg")).find("<svg"), std::string::npos);
}

TEST(AllanCli, ArchiveSessionExportedSamplesAndDegreesPerHour) {
  ScratchDir dir;
  dir.Write("p.yaml",
            "format: dtg-test-plan/1\nname: short\nsample_rate_hz: 100\ndwell_s: 20\n"
            "settle_s: 1\nbase_azimuths_deg: [0]\nrepeats: 1\nstarts:\n  - id: s1\n"
            "    positions:\n      - {label: 1A, theta_deg: 0, phi_deg: 0}\n"
            "      - {label: 1B, theta_deg: 0, phi_deg: 90}\n"
            "      - {label: 1C, theta_deg: 0, phi_deg: 180}\n"
            "      - {label: 1D, theta_deg: 0, phi_deg: 270}\n  - id: s2\n    positions:\n"
            "      - {label: 2A, theta_deg: 90, phi_deg: 0}\n"
            "      - {label: 2B, theta_deg: 90, phi_deg: 90}\n"
            "      - {label: 2C, theta_deg: 90, phi_deg: 180}\n"
            "      - {label: 2D, theta_deg: 90, phi_deg: 270}\n");
  const std::string db = dir.File("a.db");
  const auto run = RunDtgcal({"run", "--seed", "1", "--plan", dir.File("p.yaml"), "--lat", "55.75",
                              "--backend", "sim", "--archive", db, "--session", "n1"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto ex = RunDtgcal({"export", db, "--session", "n1", "--samples", dir.File("raw.csv"),
                             "--csv", dir.File("m.csv")});
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  const auto a1 = RunDtgcal({"allan", db, "--session", "n1", "--json", dir.File("db.json")});
  ASSERT_EQ(a1.exit_code, 0) << a1.err;
  const auto a2 = RunDtgcal({"allan", dir.File("raw.csv"), "--json", dir.File("csv.json")});
  ASSERT_EQ(a2.exit_code, 0) << a2.err;
  const nlohmann::json from_db = Json(dir.File("db.json")), from_csv = Json(dir.File("csv.json"));
  EXPECT_EQ(from_db["series"], from_csv["series"]);  // export --samples keeps every bit
  EXPECT_EQ(from_db["series"].size(), 16u);
  EXPECT_EQ(a1.out, a2.out);

  const auto one = RunDtgcal(
      {"allan", db, "--session", "n1", "--position", "2C", "--json", dir.File("2c.json")});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(Json(dir.File("2c.json"))["series"].size(), 2u);
  const auto missing = RunDtgcal({"allan", db, "--session", "n1", "--position", "9Z"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("archive.no-position"), std::string::npos) << missing.err;
  const auto nothing = RunDtgcal({"export", db, "--session", "n1"});
  EXPECT_EQ(nothing.exit_code, 2);
  EXPECT_NE(nothing.err.find("cli.export-output"), std::string::npos) << nothing.err;
  const auto csv_position = RunDtgcal({"allan", dir.File("raw.csv"), "--position", "1A",
                                       "--position", "9Z", "--json", dir.File("9z.json")});
  EXPECT_EQ(csv_position.exit_code, 2);
  EXPECT_NE(csv_position.err.find("samples.no-position"), std::string::npos) << csv_position.err;
  EXPECT_FALSE(FileExists(dir.File("9z.json")));
  const auto no_session = RunDtgcal({"allan", db});
  EXPECT_EQ(no_session.exit_code, 2);
  EXPECT_NE(no_session.err.find("--session"), std::string::npos) << no_session.err;
  const auto no_result = RunDtgcal({"allan", db, "--session", "n1", "--unit", "deg/h"});
  EXPECT_EQ(no_result.exit_code, 2);
  EXPECT_NE(no_result.err.find("allan.no-calibration"), std::string::npos) << no_result.err;

  // deg/h through the K of a solve: axis x is Kx Jx + Kxy Jy (seed eq. 2).
  const auto solve = RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--method",
                                "analytic", "--json", dir.File("r.json"), "--accept-inconsistent"});
  ASSERT_EQ(solve.exit_code, 0) << solve.err;
  const auto deg = RunDtgcal({"allan", dir.File("raw.csv"), "--calibration", dir.File("r.json"),
                              "--json", dir.File("deg.json")});
  ASSERT_EQ(deg.exit_code, 0) << deg.err;
  const nlohmann::json p = Json(dir.File("r.json"))["gyros"][0]["parameters"];
  const double Kx = p["Kx"]["value"], Kxy = p["Kxy"]["value"];
  const auto columns = ReadColumns(dir.File("raw.csv"));
  std::vector<double> w;
  for (const auto& v : columns.at("1B")) w.push_back(Kx * v[0] + Kxy * v[1]);
  const nlohmann::json deg_doc = Json(dir.File("deg.json"));
  const nlohmann::json& s = Series(deg_doc, "1B", "x");
  EXPECT_EQ(s["unit"], "deg/h");
  EXPECT_NEAR(s["points"][0]["adev"].get<double>() / AdevOfOneSample(w), 1.0, 1e-9);
  EXPECT_EQ(s["terms"]["angle_random_walk"]["unit"], "deg/h*s^0.5");
  // In deg/h the terms in datasheet units too: N / 60 deg/sqrt(h); the table says them.
  EXPECT_NEAR(s["datasheet"]["angle_random_walk_deg_rth"]["value"].get<double>(),
              s["terms"]["angle_random_walk"]["value"].get<double>() / 60.0, 1e-15);
  EXPECT_NE(deg.out.find("in datasheet units: ARW "), std::string::npos) << deg.out;
  EXPECT_NE(deg.out.find("pooled: axis x, 8 series"), std::string::npos) << deg.out;
  EXPECT_TRUE(Json(dir.File("csv.json"))["series"][0]["datasheet"].is_null());  // mA: no rate
  // The pool of axis x at m = 1: the series' variances weighted by their EDF, by hand.
  double edf = 0, edf_avar = 0;
  for (const nlohmann::json& x : deg_doc["series"])
    if (x["axis"] == "x") {
      const nlohmann::json& q = x["points"][0];
      edf += q["edf"].get<double>();
      edf_avar += q["edf"].get<double>() * std::pow(q["adev"].get<double>(), 2);
    }
  const nlohmann::json& pool = deg_doc["pooled"][0];
  EXPECT_EQ(pool["axis"], "x");
  EXPECT_NEAR(pool["points"][0]["adev"].get<double>(), std::sqrt(edf_avar / edf), 1e-12);
  EXPECT_NEAR(pool["points"][0]["edf"].get<double>(), edf, 1e-9);
  // Kalibr's noise is of rates: refused on currents, naming what would give rates.
  const auto kalibr = RunDtgcal({"allan", dir.File("raw.csv"), "--kalibr", dir.File("imu.yaml")});
  EXPECT_EQ(kalibr.exit_code, 2);
  EXPECT_NE(kalibr.err.find("[request.kalibr]"), std::string::npos) << kalibr.err;
  EXPECT_NE(kalibr.err.find("--calibration"), std::string::npos) << kalibr.err;
  EXPECT_FALSE(FileExists(dir.File("imu.yaml")));
}

TEST(AllanCli, BadSamplesNameFileAndLineAndWriteNothing) {
  ScratchDir dir;
  dir.Write("raw.csv", "start,position,t_s,Jx_mA,Jy_mA\ns1,1A,0,1,2\ns1,1A,0.01,x,2\n");
  const auto bad = RunDtgcal({"allan", dir.File("raw.csv"), "--json", dir.File("a.json")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find(dir.File("raw.csv") + ":3:"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("samples.number"), std::string::npos) << bad.err;
  EXPECT_FALSE(FileExists(dir.File("a.json")));

  std::string text = "start,position,t_s,Jx_mA,Jy_mA\n";
  for (int i = 0; i < 10; ++i) text += "s1,1A," + std::to_string(i * 0.01) + ",1,2\n";
  dir.Write("short.csv", text);
  const auto short_run = RunDtgcal({"allan", dir.File("short.csv"), "--json", dir.File("a.json")});
  EXPECT_EQ(short_run.exit_code, 3);
  EXPECT_NE(short_run.err.find("allan.too-short"), std::string::npos) << short_run.err;
  EXPECT_NE(short_run.err.find("10 sample(s)"), std::string::npos) << short_run.err;
  EXPECT_FALSE(FileExists(dir.File("a.json")));

  const auto clash = RunDtgcal({"allan", dir.File("raw.csv"), "--json", dir.File("raw.csv")});
  EXPECT_EQ(clash.exit_code, 2);
  EXPECT_NE(clash.err.find("request.output-clash"), std::string::npos) << clash.err;
}

TEST(AllanCli, PlanPrintsTheDwellWhereTheCurvesBottomOut) {
  ScratchDir dir;
  ASSERT_NO_FATAL_FAILURE(SimulateSamples(dir));
  ASSERT_EQ(RunDtgcal({"allan", dir.File("raw.csv"), "--json", dir.File("a.json")}).exit_code, 0);
  const nlohmann::json doc = Json(dir.File("a.json"));
  const nlohmann::json& dwell = doc["dwell"];
  // The recommendation is the smallest bottom tau over the series that reach one.
  double smallest = 1e300;
  bool any = false;
  for (const nlohmann::json& s : doc["series"])
    if (s["bottom"]["reached"]) {
      smallest = std::min(smallest, s["bottom"]["tau_s"].get<double>());
      any = true;
    }
  EXPECT_EQ(dwell["bottom_reached"].get<bool>(), any);
  if (any) {
    EXPECT_DOUBLE_EQ(dwell["recommended_s"].get<double>(), smallest);
  }
  const auto plan = RunDtgcal({"plan", kData + "/plans/eight-position.yaml", "--lat", "55.75",
                               "--allan", dir.File("a.json"), "--json", dir.File("p.json")});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_NE(plan.out.find("recommended dwell"), std::string::npos) << plan.out;
  EXPECT_NE(plan.out.find("dwell (s)"), std::string::npos) << plan.out;
  const nlohmann::json report = Json(dir.File("p.json"));
  EXPECT_EQ(report["dwell"]["plan_max_s"].get<double>(), 60.0);  // the plan's dwell_s
  EXPECT_DOUBLE_EQ(report["dwell"]["recommended_s"].get<double>(),
                   dwell["recommended_s"].get<double>());
  const auto not_allan = RunDtgcal({"plan", kData + "/plans/eight-position.yaml", "--lat", "55.75",
                                    "--allan", dir.File("p.json")});
  EXPECT_EQ(not_allan.exit_code, 2);
  EXPECT_NE(not_allan.err.find("allan.format"), std::string::npos) << not_allan.err;
}

}  // namespace
}  // namespace dtg::test

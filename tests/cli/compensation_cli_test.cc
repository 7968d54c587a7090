// dtgcal coefficients and dtgcal apply from outside (issue 27, items 1 and 2): the generated C
// header compiled by the system's C and C++ compilers and run on simulated raw data against the
// library's compensation (dtg::Compensator) and against `dtgcal apply`; the compensated rates
// against the simulation's true rates over several seeds (a coverage check of their sigmas); the
// files of other kinds refused by name; nothing written on a failure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "dtg/calibration_json.h"
#include "dtg/compensator.h"
#include "dtg/measurements.h"
#include "dtg/rotations.h"
#include "dtg/samples_csv.h"
#include "dtg/text_number.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data";
const std::string kPlan = kData + "/plans/eight-position.yaml";

// A CSV with a header row and '#' comments, as columns by name (every value text).
std::map<std::string, std::vector<std::string>> ReadCsv(const std::string& path) {
  std::map<std::string, std::vector<std::string>> cols;
  std::vector<std::string> names;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (names.empty()) {
      names = f;
      continue;
    }
    for (std::size_t i = 0; i < names.size() && i < f.size(); ++i) cols[names[i]].push_back(f[i]);
  }
  return cols;
}

double Num(const std::vector<std::string>& column, std::size_t i) {
  return std::stod(column.at(i));
}

// Runs a shell command; its exit status (output in `log`).
int Shell(const std::string& command, const std::string& log) {
  return std::system((command + " > '" + log + "' 2>&1").c_str());
}

bool HaveCompilers() {
  return std::system("command -v gcc > /dev/null 2>&1") == 0 &&
         std::system("command -v g++ > /dev/null 2>&1") == 0;
}

// One simulated session, solved: m.csv, s.csv (raw samples), t.json (truth), r.json (result).
void SimulateAndSolve(const ScratchDir& dir, const std::string& gyro, int seed) {
  const auto sim = RunDtgcal({"simulate", "--plan", kPlan, "--gyro", gyro, "--lat", "55.75",
                              "--csv", dir.File("m.csv"), "--samples-out", dir.File("s.csv"),
                              "--truth-json", dir.File("t.json"), "--seed", std::to_string(seed)});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const auto solve =
      RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--json", dir.File("r.json")});
  ASSERT_EQ(solve.exit_code, 0) << solve.err;
}

// Reads a number printed with %.17g (exact round trip).
std::vector<std::vector<double>> ReadNumbers(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::vector<double> row;
    for (double x; ls >> x;) row.push_back(x);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

std::string Text17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The C program: reads "Jx Jy nx ny nz start theta phi alpha beta gamma" lines and prints the
// header's rate (deg/h, rad/s), its covariance, the position's specific force and the rate there.
const char* const kProgram = R"(#include <stdio.h>
#include "coef.h"
int main(void) {
  double Jx, Jy, n[3], th, ph, al, be, ga;
  int start;
  while (scanf("%lf %lf %lf %lf %lf %d %lf %lf %lf %lf %lf", &Jx, &Jy, &n[0], &n[1], &n[2], &start,
               &th, &ph, &al, &be, &ga) == 11) {
    double w[2], wr[2], cov[2][2], np[3], wp[2];
    dtg_compensate_deg_h(Jx, Jy, n, start, w);
    dtg_compensate_rad_s(Jx, Jy, n, start, wr);
    dtg_rate_covariance_deg2_h2(Jx, Jy, n, start, cov);
    dtg_specific_force_g(th, ph, al, be, ga, np);
    dtg_compensate_at_position_deg_h(Jx, Jy, th, ph, al, be, ga, start, wp);
    printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", w[0], w[1],
           wr[0], wr[1], cov[0][0], cov[0][1], cov[1][1], np[0], np[1], np[2], wp[0], wp[1]);
  }
  printf("%s %d\n", dtg_gyro_id, DTG_START_COUNT);
  return 0;
}
)";

// |a - b| relative to `scale`, the sum of the magnitudes of the terms that made them: a rate is
// a sum of terms of either sign, and rounding is relative to the terms, not to their sum.
double RelativeTo(double a, double b, double scale) { return std::abs(a - b) / scale; }

// Sum of |terms| of w = K J + w0 + Wn n + wh nz n, per axis.
Eigen::Vector2d RateScale(const Compensator& c, const Eigen::Vector2d& J, const Eigen::Vector3d& n,
                          const Compensator::DriftChoice& d) {
  const Eigen::Matrix2d K = c.parameters().K(), Wn = c.parameters().Wn();
  const Eigen::Vector2d w0 = c.W0_deg_h(d);
  Eigen::Vector2d s;
  for (int a = 0; a < 2; ++a)
    s(a) = std::abs(w0(a)) + std::abs(K(a, 0) * J(0)) + std::abs(K(a, 1) * J(1)) +
           std::abs(Wn(a, 0) * n(0)) + std::abs(Wn(a, 1) * n(1)) +
           std::abs(c.parameters().wh_deg_h_g2 * n(a) * n(2));
  return s;
}

TEST(CoefficientsCli, TheCHeaderCompilesAsC99AndCxxAndComputesAsTheLibraryAndApply) {
  if (!HaveCompilers()) GTEST_SKIP() << "no gcc/g++";
  ScratchDir dir;
  SimulateAndSolve(dir, kData + "/gyros/table2.yaml", 7);
  const auto header = RunDtgcal(
      {"coefficients", dir.File("r.json"), "--format", "c-header", "--out", dir.File("coef.h")});
  ASSERT_EQ(header.exit_code, 0) << header.err;
  for (const std::string w0 : {"start", "mean"}) {
    const auto apply =
        RunDtgcal({"apply", dir.File("r.json"), dir.File("s.csv"), "--measurements",
                   dir.File("m.csv"), "--w0", w0, "--out", dir.File("rates-" + w0 + ".csv")});
    ASSERT_EQ(apply.exit_code, 0) << apply.err;
  }
  dir.Write("main.c", kProgram);
  const std::string c = dir.File("main.c"), hdr = "-I'" + dir.path() + "'";
  ASSERT_EQ(Shell("gcc -std=c99 -Wall -Wextra -Werror -pedantic " + hdr + " '" + c + "' -o '" +
                      dir.File("prog_c") + "' -lm",
                  dir.File("gcc.log")),
            0)
      << ReadFile(dir.File("gcc.log"));
  ASSERT_EQ(Shell("g++ -std=c++17 -Wall -Wextra -Werror -pedantic -x c++ " + hdr + " '" + c +
                      "' -o '" + dir.File("prog_cxx") + "'",
                  dir.File("g++.log")),
            0)
      << ReadFile(dir.File("g++.log"));

  // Every 97th sample, in both drift modes, with random passport angles for the position helper.
  const CalibrationResult result =
      CalibrationFromJsonText(ReadFile(dir.File("r.json")), dir.File("r.json"));
  const Compensator lib(result, "r.json");
  std::map<std::string, StandStop> stops;
  for (const StandStop& s : StandStopsOf(ReadMeasurementsCsv(dir.File("m.csv"))))
    stops[s.label] = s;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> angle_deg(-0.3, 0.3);
  struct Line {
    Eigen::Vector2d J;
    Eigen::Vector3d n;
    int start;
    double theta, phi;
    std::array<double, 3> e_deg;
    std::size_t row;
    std::string mode;
  };
  std::vector<Line> lines;
  std::string input;
  std::vector<SampleBlock> blocks = ReadSamplesCsv(dir.File("s.csv"));
  for (const std::string mode : {"start", "mean"}) {
    const auto rates = ReadCsv(dir.File("rates-" + mode + ".csv"));
    std::size_t row = 0;
    for (const SampleBlock& b : blocks)
      for (std::size_t i = 0; i < b.t_s.size(); ++i, ++row) {
        if (row % 97 != 0) continue;
        Line l;
        l.J = Eigen::Vector2d(b.Jx_mA[i], b.Jy_mA[i]);
        l.n = Eigen::Vector3d(Num(rates.at("nx_g"), row), Num(rates.at("ny_g"), row),
                              Num(rates.at("nz_g"), row));
        l.start = mode == "mean" ? -1 : b.start == "s1" ? 0 : 1;
        ASSERT_EQ(lib.starts()[1], "s2");
        l.theta = stops.at(b.position).theta_deg;
        l.phi = stops.at(b.position).phi_deg;
        l.e_deg = {angle_deg(rng), angle_deg(rng), angle_deg(rng)};
        l.row = row;
        l.mode = mode;
        lines.push_back(l);
        input += Text17(l.J(0)) + " " + Text17(l.J(1)) + " " + Text17(l.n(0)) + " " +
                 Text17(l.n(1)) + " " + Text17(l.n(2)) + " " + std::to_string(l.start) + " " +
                 Text17(l.theta) + " " + Text17(l.phi) + " " + Text17(l.e_deg[0]) + " " +
                 Text17(l.e_deg[1]) + " " + Text17(l.e_deg[2]) + "\n";
      }
  }
  ASSERT_GT(lines.size(), 900u);
  dir.Write("input.txt", input);
  const std::map<std::string, std::map<std::string, std::vector<std::string>>> apply = {
      {"start", ReadCsv(dir.File("rates-start.csv"))},
      {"mean", ReadCsv(dir.File("rates-mean.csv"))}};

  for (const std::string prog : {"prog_c", "prog_cxx"}) {
    ASSERT_EQ(Shell("'" + dir.File(prog) + "' < '" + dir.File("input.txt") + "'",
                    dir.File(prog + ".out")),
              0);
    const auto out = ReadNumbers(dir.File(prog + ".out"));
    ASSERT_EQ(out.size(), lines.size());  // and the last line, the gyro id
    EXPECT_EQ(
        ReadFile(dir.File(prog + ".out")).substr(ReadFile(dir.File(prog + ".out")).rfind('G')),
        "GVK6-T2 2\n");
    double worst_rate = 0, worst_cov = 0, worst_apply = 0, worst_force = 0;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const Line& l = lines[k];
      const std::vector<double>& o = out[k];
      const Compensator::DriftChoice d =
          l.start < 0 ? lib.MeanDrift()
                      : lib.StartDrift(lib.starts()[static_cast<std::size_t>(l.start)]);
      const CompensatedRate w = lib.Rate(l.J, l.n, d);
      const Eigen::Vector2d scale = RateScale(lib, l.J, l.n, d);
      const Eigen::MatrixXd G = lib.RateJacobian(l.J, l.n, d);
      const Eigen::MatrixXd cov_scale =
          G.cwiseAbs() * lib.covariance().cwiseAbs() * G.cwiseAbs().transpose();
      const double rad = kDegToRad / 3600.0;
      for (int a = 0; a < 2; ++a) {
        worst_rate = std::max(worst_rate,
                              RelativeTo(o[static_cast<std::size_t>(a)], w.w_deg_h(a), scale(a)));
        worst_rate = std::max(worst_rate, RelativeTo(o[2 + static_cast<std::size_t>(a)],
                                                     w.w_deg_h(a) * rad, scale(a) * rad));
      }
      // The covariance: G C G^T, plus the starts' scatter for a new turn-on.
      const Eigen::Matrix2d extra =
          l.start < 0 ? *lib.TurnOnScatter_deg2_h2() : Eigen::Matrix2d::Zero();
      const Eigen::Matrix2d& cv = *w.cov_deg2_h2;
      worst_cov =
          std::max({worst_cov, RelativeTo(o[4], cv(0, 0), cov_scale(0, 0) + std::abs(extra(0, 0))),
                    RelativeTo(o[5], cv(0, 1), cov_scale(0, 1) + std::abs(extra(0, 1))),
                    RelativeTo(o[6], cv(1, 1), cov_scale(1, 1) + std::abs(extra(1, 1)))});
      // The position helper against the library's n, and the rate there.
      const Eigen::Vector3d n = SpecificForceAtPosition_g(
          l.theta * kDegToRad, l.phi * kDegToRad,
          {l.e_deg[0] * kDegToRad, l.e_deg[1] * kDegToRad, l.e_deg[2] * kDegToRad});
      for (int i = 0; i < 3; ++i)
        worst_force = std::max(worst_force, std::abs(o[7 + static_cast<std::size_t>(i)] - n(i)));
      const CompensatedRate wp = lib.Rate(l.J, n, d);
      for (int a = 0; a < 2; ++a)
        worst_rate = std::max(worst_rate, RelativeTo(o[10 + static_cast<std::size_t>(a)],
                                                     wp.w_deg_h(a), RateScale(lib, l.J, n, d)(a)));
      // dtgcal apply's file: the same rate and its sigmas.
      const auto& rates = apply.at(l.mode);
      worst_apply =
          std::max({worst_apply, RelativeTo(o[0], Num(rates.at("wx_deg_h"), l.row), scale(0)),
                    RelativeTo(o[1], Num(rates.at("wy_deg_h"), l.row), scale(1)),
                    std::abs(std::sqrt(o[4]) / Num(rates.at("sigma_wx_deg_h"), l.row) - 1),
                    std::abs(std::sqrt(o[6]) / Num(rates.at("sigma_wy_deg_h"), l.row) - 1),
                    std::abs(o[5] / std::sqrt(o[4] * o[6]) - Num(rates.at("corr_wx_wy"), l.row))});
    }
    EXPECT_LT(worst_rate, 1e-12) << prog;
    EXPECT_LT(worst_cov, 1e-12) << prog;
    EXPECT_LT(worst_apply, 1e-12) << prog;
    EXPECT_LT(worst_force, 1e-15) << prog;
    std::cout << prog << ": header vs library, rates " << worst_rate << " covariance " << worst_cov
              << " (relative to the terms' magnitudes); vs dtgcal apply " << worst_apply
              << "; specific force " << worst_force << " g\n";
  }
}

// A gyro of the Table 2 values with no turn-on spread and no walk: every start has the same true
// w0, so the w0 that one session estimates for a start is that of the same start of the next
// session; `noise_mA` per sample, with the shipped 10-bit ADC or none.
std::string GyroYaml(const std::string& id, double noise_mA, bool adc) {
  return "format: dtg-gyro/1\nid: " + id +
         "\nKx: 74.932\nKy: 74.437\nKxy: 1.502\nKyx: -1.436\nwgx: 2.050\nwgy: 2.070\n"
         "wkvx: 0.279\nwkvy: 0.260\nw0x: -1.103\nw0y: -0.874\nturn_on_spread_deg_h: 0\n"
         "drift_random_walk_deg_h_per_rth: 0\nnoise_current_sigma_mA: " +
         FormatDouble(noise_mA) + "\n" + (adc ? "adc_bits: 10\nadc_range_mA: 2.0\n" : "") +
         "lock_repeatability_arcsec: 30\n";
}

TEST(ApplyCli, CompensatedRatesCoverTheTrueRatesWithinTheirSigmas) {
  // Calibrate on one session (session A, the shipped noise), compensate the samples of another
  // (session B, ten times less current noise, so that the calibration's uncertainty dominates)
  // and compare each visit's mean rate with the simulation's true case rate At (0, w_r, w_b), At
  // with the visit's true angles (passport plus lock extras): z^2 = err^2 / (sigma^2 + the
  // visit mean's own noise). Honest sigmas give a mean z^2 of 1.
  ScratchDir dir;
  dir.Write("a.yaml", GyroYaml("GA", 0.01, true));
  dir.Write("b.yaml", GyroYaml("GA", 0.001, false));
  double sum_z2 = 0;
  int n_z2 = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    ScratchDir a, b;
    SimulateAndSolve(a, dir.File("a.yaml"), seed);
    const auto sim =
        RunDtgcal({"simulate", "--plan", kPlan, "--gyro", dir.File("b.yaml"), "--lat", "55.75",
                   "--csv", b.File("m.csv"), "--samples-out", b.File("s.csv"), "--truth-json",
                   b.File("t.json"), "--seed", std::to_string(seed + 1000)});
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    const auto apply = RunDtgcal({"apply", a.File("r.json"), b.File("s.csv"), "--measurements",
                                  b.File("m.csv"), "--out", b.File("rates.csv")});
    ASSERT_EQ(apply.exit_code, 0) << apply.err;
    const nlohmann::json truth = nlohmann::json::parse(ReadFile(b.File("t.json")));
    const Eigen::Vector3d w_g(0.0, truth["site"]["earth_rate_horizontal_deg_h"].get<double>(),
                              truth["site"]["earth_rate_vertical_deg_h"].get<double>());
    const MeasurementSet set = ReadMeasurementsCsv(b.File("m.csv"));
    const auto rates = ReadCsv(b.File("rates.csv"));
    for (const nlohmann::json& v : truth["visits"]) {
      const std::string start = v["start"], position = v["position"];
      double theta = 0, phi = 0;
      for (const MeasurementRow& row : set.rows)
        if (row.start == start && row.position == position) {
          theta = row.theta_deg;
          phi = row.phi_deg;
        }
      const Eigen::Vector3d w_true = CaseFromGeo(theta * kDegToRad, phi * kDegToRad, 0.0,
                                                 v["alpha_deg"].get<double>() * kDegToRad,
                                                 v["beta_deg"].get<double>() * kDegToRad,
                                                 v["gamma_deg"].get<double>() * kDegToRad) *
                                     w_g;
      for (int axis = 0; axis < 2; ++axis) {
        const std::string w = axis ? "wy_deg_h" : "wx_deg_h";
        const std::string s = axis ? "sigma_wy_deg_h" : "sigma_wx_deg_h";
        double sum = 0, sum2 = 0, var_cal = 0;
        int n = 0;
        for (std::size_t i = 0; i < rates.at("start").size(); ++i) {
          if (rates.at("start")[i] != start || rates.at("position")[i] != position) continue;
          const double x = Num(rates.at(w), i);
          sum += x;
          sum2 += x * x;
          var_cal += Num(rates.at(s), i) * Num(rates.at(s), i);
          ++n;
        }
        ASSERT_GT(n, 1000);
        const double mean = sum / n;
        const double var_mean_noise = (sum2 - n * mean * mean) / (n - 1) / n;
        const double err = mean - w_true(axis);
        sum_z2 += err * err / (var_cal / n + var_mean_noise);
        ++n_z2;
      }
    }
  }
  const double mean_z2 = sum_z2 / n_z2;
  std::cout << "coverage: mean z^2 " << mean_z2 << " over " << n_z2 << " visit axes, 20 seeds\n";
  EXPECT_GT(mean_z2, 0.7);
  EXPECT_LT(mean_z2, 1.4);
}

TEST(ApplyCli, RefusesFilesOfOtherKindsByNameAndWritesNothing) {
  ScratchDir dir;
  SimulateAndSolve(dir, kData + "/gyros/table2.yaml", 3);
  dir.Write("rates.csv", "keep\n");
  // The samples of a turn-on the result does not have (start s9 instead of s1).
  std::string s9 = ReadFile(dir.File("s.csv"));
  for (std::size_t at = s9.find("\ns1,"); at != std::string::npos; at = s9.find("\ns1,", at))
    s9.replace(at + 1, 2, "s9");
  dir.Write("s9.csv", s9);
  struct Case {
    std::vector<std::string> args;
    std::string id, words;
  };
  const std::string r = dir.File("r.json"), s = dir.File("s.csv"), m = dir.File("m.csv");
  const std::vector<Case> cases = {
      {{"apply", dir.File("t.json"), s, "--measurements", m},
       "calibration.not-a-result",
       "this is a simulation truth (dtg-sim-truth/1), not a calibration result"},
      {{"apply", s, s, "--measurements", m},
       "calibration.not-a-result",
       "this is a raw-samples file"},
      {{"apply", m, s, "--measurements", m},
       "calibration.not-a-result",
       "this is a measurements file (dtg-measurements/1)"},
      {{"apply", kData + "/examples/table3-passport.json", s, "--measurements", m},
       "calibration.not-a-result",
       "this is a stand passport (dtg-stand-passport/1)"},
      {{"apply", r, s}, "request.measurements", "--measurements"},
      {{"apply", r, s, "--measurements", m, "--plan", kPlan},
       "request.measurements",
       "exclude each other"},
      {{"apply", r, s, "--measurements", m, "--w0", "first"}, "request.w0", "start, mean"},
      {{"apply", r, s, "--measurements", m, "--unit", "deg/s"}, "request.unit", "deg/h, rad/s"},
      {{"apply", r, dir.File("s9.csv"), "--measurements", m}, "apply.start", "--w0 mean"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--out", dir.File("rates.csv")});
    const auto run = RunDtgcal(args);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find("[" + c.id + "]"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(c.words), std::string::npos) << run.err;
    EXPECT_EQ(ReadFile(dir.File("rates.csv")), "keep\n");  // no partial output
  }
  // A label the geometry does not have: named with the samples file's line.
  dir.Write("m2.csv", "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA\ns1,1A,0,0,0,0\n");
  const auto geo = RunDtgcal(
      {"apply", r, s, "--measurements", dir.File("m2.csv"), "--out", dir.File("rates.csv")});
  EXPECT_EQ(geo.exit_code, 2);
  EXPECT_NE(geo.err.find("[apply.geometry]"), std::string::npos) << geo.err;
  EXPECT_NE(geo.err.find("s.csv:"), std::string::npos) << geo.err;
  EXPECT_EQ(ReadFile(dir.File("rates.csv")), "keep\n");
  // An output that is an input is refused before anything is read.
  const auto clash = RunDtgcal({"apply", r, s, "--measurements", m, "--out", m});
  EXPECT_EQ(clash.exit_code, 2);
  EXPECT_NE(clash.err.find("[request.output-clash]"), std::string::npos) << clash.err;
}

TEST(ApplyCli, APlanGivesTheSameRatesAsTheMeasurementsAndRadPerSecondIsTheSameTimesTheFactor) {
  ScratchDir dir;
  SimulateAndSolve(dir, kData + "/gyros/table2.yaml", 4);
  const std::string r = dir.File("r.json"), s = dir.File("s.csv");
  ASSERT_EQ(
      RunDtgcal({"apply", r, s, "--measurements", dir.File("m.csv"), "--out", dir.File("a.csv")})
          .exit_code,
      0);
  ASSERT_EQ(RunDtgcal({"apply", r, s, "--plan", kPlan, "--out", dir.File("b.csv")}).exit_code, 0);
  ASSERT_EQ(
      RunDtgcal({"apply", r, s, "--plan", kPlan, "--unit", "rad/s", "--out", dir.File("c.csv")})
          .exit_code,
      0);
  const auto a = ReadCsv(dir.File("a.csv")), b = ReadCsv(dir.File("b.csv")),
             c = ReadCsv(dir.File("c.csv"));
  EXPECT_EQ(a.at("wx_deg_h"), b.at("wx_deg_h"));
  EXPECT_EQ(a.at("sigma_wy_deg_h"), b.at("sigma_wy_deg_h"));
  const double f = kPi / 180 / 3600;
  for (std::size_t i = 0; i < a.at("wx_deg_h").size(); i += 501) {
    EXPECT_NEAR(Num(c.at("wx_rad_s"), i), Num(a.at("wx_deg_h"), i) * f, 1e-15 * 100);
    EXPECT_NEAR(Num(c.at("sigma_wy_rad_s"), i) / f / Num(a.at("sigma_wy_deg_h"), i), 1, 1e-14);
  }
  // The samples of the 2B position (theta 90, phi 90) see the specific force (1, 0, 0).
  for (std::size_t i = 0; i < a.at("position").size(); ++i)
    if (a.at("position")[i] == "2B") {
      EXPECT_EQ(a.at("nx_g")[i], "1");
      break;
    }
}

TEST(CoefficientsCli, FormatsAgreeAndACertificateGivesItsNumberOnlyForItsOwnResult) {
  ScratchDir dir;
  SimulateAndSolve(dir, kData + "/gyros/table2.yaml", 5);
  const std::string r = dir.File("r.json");
  ASSERT_EQ(
      RunDtgcal({"coefficients", r, "--format", "json", "--out", dir.File("c.json")}).exit_code, 0);
  const nlohmann::json c = nlohmann::json::parse(ReadFile(dir.File("c.json")));
  const nlohmann::json result = nlohmann::json::parse(ReadFile(r));
  const nlohmann::json& p = result["gyros"][0]["parameters"];
  // K, its inverse and Wn from the result's own values (wkvx with its minus sign).
  const auto& K = c["deg_h"]["K_deg_h_per_mA"];
  EXPECT_EQ(K[0][0], p["Kx"]["value"]);
  EXPECT_EQ(K[0][1], p["Kxy"]["value"]);
  EXPECT_EQ(K[1][0], p["Kyx"]["value"]);
  EXPECT_EQ(c["deg_h"]["Wn_deg_h_per_g"][0][1].get<double>(), -p["wkvx"]["value"].get<double>());
  const auto& Ki = c["deg_h"]["K_inv_mA_per_deg_h"];
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) {
      double e = 0;
      for (int j = 0; j < 2; ++j) e += K[i][j].get<double>() * Ki[j][k].get<double>();
      EXPECT_NEAR(e, i == k ? 1.0 : 0.0, 1e-14);
    }
  const double f = kPi / 180 / 3600;
  EXPECT_NEAR(c["rad_s"]["K_rad_s_per_mA"][1][1].get<double>(), K[1][1].get<double>() * f, 1e-18);
  // The turn-on mean and spread over the two starts, by hand.
  const auto& d = result["gyros"][0]["drift"];
  const double x1 = d["s1"]["w0x"]["value"], x2 = d["s2"]["w0x"]["value"];
  EXPECT_NEAR(c["deg_h"]["w0_turn_on_mean_deg_h"][0].get<double>(), (x1 + x2) / 2, 1e-15);
  EXPECT_NEAR(c["deg_h"]["w0_turn_on_spread_deg_h"][0].get<double>(),
              std::abs(x1 - x2) / std::sqrt(2.0), 1e-15);
  EXPECT_EQ(c["deg_h"]["covariance"]["matrix"], result["gyros"][0]["covariance"]["matrix"]);
  EXPECT_TRUE(c["validity"]["certificate_number"].is_null());
  EXPECT_EQ(c["validity"]["gyro"], "GVK6-T2");

  // A certificate of this result: its number and dates are taken.
  nlohmann::json cert = {
      {"format", "dtg-certificate/1"},
      {"certificate_number", "DTG-run1-R1"},
      {"issued_utc", "2026-12-15T09:00:00Z"},
      {"result", {{"gyro_id", "GVK6-T2"}, {"created_utc", "2026-12-14T10:00:00Z"}}},
      {"parameters", nlohmann::json::array()}};
  for (const auto& [name, e] : p.items())
    cert["parameters"].push_back({{"name", name}, {"value", e["value"]}});
  dir.Write("cert.json", cert.dump());
  ASSERT_EQ(RunDtgcal({"coefficients", r, "--format", "yaml", "--certificate",
                       dir.File("cert.json"), "--out", dir.File("c.yaml")})
                .exit_code,
            0);
  const std::string yaml = ReadFile(dir.File("c.yaml"));
  EXPECT_NE(yaml.find("certificate_number: \"DTG-run1-R1\""), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("calibration_utc: \"2026-12-14T10:00:00Z\""), std::string::npos);
  const auto header = RunDtgcal({"coefficients", r, "--format", "c-header", "--certificate",
                                 dir.File("cert.json"), "--c-prefix", "gvk6"});
  ASSERT_EQ(header.exit_code, 0) << header.err;
  EXPECT_NE(header.out.find("certificate: DTG-run1-R1"), std::string::npos);
  EXPECT_NE(header.out.find("static inline void gvk6_compensate_deg_h("), std::string::npos);
  EXPECT_NE(header.out.find("#ifndef GVK6_COEFFICIENTS_H"), std::string::npos);

  // Another result's certificate, and files of other kinds, are refused by name.
  cert["parameters"][0]["value"] = cert["parameters"][0]["value"].get<double>() + 0.01;
  dir.Write("other.json", cert.dump());
  dir.Write("c-out", "keep");
  struct Case {
    std::vector<std::string> args;
    std::string id, words;
  };
  for (const Case& k : std::vector<Case>{
           {{"--format", "json", "--certificate", dir.File("other.json")},
            "coefficients.certificate",
            "the certificate of another result"},
           {{"--format", "json", "--certificate", r},
            "coefficients.certificate",
            "this is a calibration result (dtg-calibration/1)"},
           {{"--format", "xml"}, "request.format", "c-header, yaml, json, kalibr"},
           {{"--format", "c-header", "--c-prefix", "9x"}, "request.c_prefix", "not a C identifier"},
           {{"--format", "kalibr"}, "request.allan", "--allan"},
           {{"--format", "json", "--allan", r}, "request.allan", "--format kalibr"},
       }) {
    std::vector<std::string> args = {"coefficients", r};
    args.insert(args.end(), k.args.begin(), k.args.end());
    args.insert(args.end(), {"--out", dir.File("c-out")});
    const auto run = RunDtgcal(args);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find("[" + k.id + "]"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(k.words), std::string::npos) << run.err;
    EXPECT_EQ(ReadFile(dir.File("c-out")), "keep");
  }
  const auto truth = RunDtgcal({"coefficients", dir.File("t.json"), "--format", "json"});
  EXPECT_EQ(truth.exit_code, 2);
  EXPECT_NE(truth.err.find("this is a simulation truth (dtg-sim-truth/1)"), std::string::npos)
      << truth.err;
}

TEST(CoefficientsCli, KalibrNoiseFromTheAllanAnalysisInKalibrUnits) {
  ScratchDir dir;
  SimulateAndSolve(dir, kData + "/gyros/table2.yaml", 6);
  const std::string r = dir.File("r.json");
  ASSERT_EQ(
      RunDtgcal({"allan", dir.File("s.csv"), "--calibration", r, "--json", dir.File("allan.json")})
          .exit_code,
      0);
  const auto run = RunDtgcal({"coefficients", r, "--format", "kalibr", "--allan",
                              dir.File("allan.json"), "--out", dir.File("imu.yaml")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Expected, from the analysis' pooled curve of each axis (its pooling is checked against numpy
  // by scripts/allan_reference.py): the larger axis' term, deg/h*s^0.5 -> rad/s/sqrt(Hz) by hand.
  const nlohmann::json allan = nlohmann::json::parse(ReadFile(dir.File("allan.json")));
  ASSERT_EQ(allan["pooled"].size(), 2u);
  auto larger_axis = [&](const std::string& term) {
    double larger = 0.0;
    for (const nlohmann::json& p : allan["pooled"]) {
      EXPECT_EQ(p["unit"], "deg/h");
      EXPECT_EQ(p["series"].size(), 8u);  // every visit of the axis
      larger = std::max(larger, p["terms"][term]["value"].get<double>());
    }
    return larger;
  };
  const double f = kPi / 180 / 3600;
  const double density = larger_axis("angle_random_walk") * f;
  // solve on a file states no drift walk: the rate random walk comes from the analysis.
  const double walk = larger_axis("rate_random_walk") * f;
  const std::string yaml = ReadFile(dir.File("imu.yaml"));
  auto value = [&](const std::string& key) {
    const std::size_t at = yaml.find("\n" + key + ": ");
    EXPECT_NE(at, std::string::npos) << yaml;
    return std::stod(yaml.substr(at + key.size() + 3));
  };
  EXPECT_NEAR(value("gyroscope_noise_density") / density, 1.0, 1e-12) << yaml;
  EXPECT_NEAR(value("gyroscope_random_walk") / walk, 1.0, 1e-12) << yaml;
  EXPECT_NEAR(value("update_rate"), 100.0, 1e-6);
  // dtgcal allan --kalibr of the same samples writes the same keys.
  ASSERT_EQ(RunDtgcal({"allan", dir.File("s.csv"), "--calibration", r, "--kalibr",
                       dir.File("imu-allan.yaml")})
                .exit_code,
            0);
  const std::string own = ReadFile(dir.File("imu-allan.yaml"));
  for (const char* key : {"gyroscope_noise_density", "gyroscope_random_walk", "update_rate"}) {
    const std::size_t at = own.find("\n" + std::string(key) + ": ");
    ASSERT_NE(at, std::string::npos) << own;
    EXPECT_EQ(std::stod(own.substr(at + std::string(key).size() + 3)), value(key)) << key;
  }
  // An analysis in mA, turned into rate noise through K (the axes' currents independent), reads
  // the same white noise as the one of the rates.
  ASSERT_EQ(RunDtgcal({"allan", dir.File("s.csv"), "--json", dir.File("allan-mA.json")}).exit_code,
            0);
  const auto in_mA =
      RunDtgcal({"coefficients", r, "--format", "kalibr", "--allan", dir.File("allan-mA.json")});
  ASSERT_EQ(in_mA.exit_code, 0) << in_mA.err;
  const std::size_t at = in_mA.out.find("\ngyroscope_noise_density: ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::stod(in_mA.out.substr(at + 26)) / value("gyroscope_noise_density"), 1.0, 0.01);
  // The white current noise of the shipped gyro, 0.01 mA at 100 Hz, is 0.001 mA*s^0.5: through
  // K (~75 deg/h/mA) about 0.075 deg/h*s^0.5.
  EXPECT_NEAR(value("gyroscope_noise_density") / f, 0.075, 0.01);
}

}  // namespace
}  // namespace dtg::test

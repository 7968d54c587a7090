// `dtgcal plan`: its Cramér–Rao sigmas against the Monte Carlo scatter of the joint estimator
// (the shipped study data/studies/plan-crb.yaml, 2000 trials), and the observability facts of
// docs/physics.md section 11.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dtg/dtg_model.h"
#include "dtg/rotations.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/study/plan_design.h"
#include "dtg/study/study_output.h"
#include "dtg/study/study_runner.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";

TEST(Plan, PredictedSigmasMatchJointMonteCarloWithinTenPercent) {
  const study::StudySpec spec = study::ReadStudySpec(kData + "studies/plan-crb.yaml");
  ASSERT_GE(spec.TotalTrials(), 2000);
  const std::string csv =
      study::TrialsCsvHeader(spec) + study::FormatTrialsCsvRows(spec, study::RunTrials(spec, {}));
  const nlohmann::json s = nlohmann::json::parse(study::SummarizeTrialsCsv(spec, csv));
  const nlohmann::json& joint = s["points"][0]["methods"]["joint"];
  ASSERT_EQ(joint["failures"], 0);

  ScratchDir dir;
  const CommandResult r =
      RunDtgcal({"plan", kData + "plans/four-azimuths.yaml", "--lat", "55.75", "--height", "150",
                 "--gyro", kData + "gyros/table2-white.yaml", "--json", dir.File("p.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json plan = nlohmann::json::parse(ReadFile(dir.File("p.json")));
  EXPECT_EQ(plan["format"], "dtg-plan-report/1");
  EXPECT_EQ(plan["rank"], 24);
  for (const char* p : study::kScoredParameters) {
    const double predicted = plan["parameters"][p]["sigma"];
    const double scatter = joint["parameters"][p]["scatter"];
    EXPECT_NEAR(scatter / predicted, 1.0, 0.10)
        << p << " predicted " << predicted << " MC " << scatter;
  }
}

// docs/physics.md section 11: the seed's plan cannot estimate the passport; 4 azimuths + a
// 10-arcsec level prior can.
TEST(Plan, PassportObservabilityOfTheSeedPlanAndOfFourAzimuths) {
  ScratchDir dir;
  const CommandResult r = RunDtgcal(
      {"plan", kData + "plans/eight-position.yaml", kData + "plans/four-azimuths.yaml", "--lat",
       "55.75", "--estimate-passport", "--level-prior-arcsec", "10", "--json", dir.File("p.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("p.json")));
  ASSERT_EQ(j.size(), 2u);
  EXPECT_FALSE(j[0]["unobservable"].empty());
  EXPECT_LT(j[0]["rank"].get<int>(), j[0]["parameter_count"].get<int>());
  EXPECT_EQ(j[1]["rank"], j[1]["parameter_count"]);
  EXPECT_EQ(j[1]["parameter_count"], 8 + 8 * 2 + 8 * 3);
  EXPECT_TRUE(j[1]["passport"]["2C"]["gamma_deg"]["sigma"].is_number());
  EXPECT_GT(j[1]["duration_s"].get<double>(), 32 * 90.0);
}

// With --sigma-current-mA S the bound is the textbook one: rows with sigma S / sqrt(N), Fisher
// information F = G^T G / sigma^2 from the model's derivatives (central differences of
// PredictCurrents_mA with respect to the 8 gyro parameters and each start's w0 here, an
// implementation that shares nothing with the joint estimator but the model function).
TEST(Plan, WhiteNoiseBoundEqualsIndependentFisherComputation) {
  ScratchDir dir;
  const double S_mA = 0.01;
  const CommandResult r = RunDtgcal({"plan", kData + "plans/four-azimuths.yaml", "--lat", "55.75",
                                     "--sigma-current-mA", "0.01", "--json", dir.File("p.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json plan = nlohmann::json::parse(ReadFile(dir.File("p.json")));
  const TestPlan tp = ReadTestPlanYaml(kData + "plans/four-azimuths.yaml");
  const double N = tp.starts[0].positions[0].dwell_s * tp.sample_rate_hz;
  const double sigma_row = S_mA / std::sqrt(N);
  EXPECT_NEAR(plan["noise"]["row_sigma_Jx_mA"].get<double>(), sigma_row, 1e-12);
  const sim::GyroDescription gyro = sim::ReadGyroDescriptionYaml(kData + "gyros/table2.yaml");
  const Site site = MakeSite(55.75, 0.0);
  const int n_starts = static_cast<int>(tp.starts.size());
  const int n_par = 8 + 2 * n_starts;
  // Parameter vector: Kx Kxy Kyx Ky wgx wgy wkvx wkvy, then w0 per start.
  Eigen::VectorXd x0(n_par);
  for (int k = 0; k < 4; ++k) x0(k) = gyro.parameters.scale_deg_h_mA[k];
  for (int k = 0; k < 4; ++k) x0(4 + k) = gyro.parameters.gdrift_deg_h_g[k];
  for (int s = 0; s < n_starts; ++s) x0.segment<2>(8 + 2 * s) = gyro.w0_mean_deg_h;
  auto currents = [&](const Eigen::VectorXd& x) {
    std::vector<double> J;
    for (int s = 0; s < n_starts; ++s)
      for (const PlannedPosition& p : tp.starts[s].positions) {
        const CaseInputs<double> in =
            CaseInputsOf(CaseFromGeo(p.theta_deg * kDegToRad, p.phi_deg * kDegToRad,
                                     tp.starts[s].base_azimuth_deg * kDegToRad, 0.0, 0.0, 0.0),
                         site.EarthRate_g_deg_h());
        const Eigen::Vector2d j =
            PredictCurrents_mA(x.data(), x.data() + 4, 0.0, x.data() + 8 + 2 * s, in);
        J.push_back(j(0));
        J.push_back(j(1));
      }
    return Eigen::Map<Eigen::VectorXd>(J.data(), J.size()).eval();
  };
  const Eigen::VectorXd J0 = currents(x0);
  Eigen::MatrixXd G(J0.size(), n_par);
  for (int k = 0; k < n_par; ++k) {
    const double h = 1e-6 * std::max(1.0, std::fabs(x0(k)));
    Eigen::VectorXd xp = x0, xm = x0;
    xp(k) += h;
    xm(k) -= h;
    G.col(k) = (currents(xp) - currents(xm)) / (2 * h);
  }
  const Eigen::MatrixXd cov = (G.transpose() * G / (sigma_row * sigma_row)).inverse();
  const char* names[8] = {"Kx", "Kxy", "Kyx", "Ky", "wgx", "wgy", "wkvx", "wkvy"};
  for (int k = 0; k < 8; ++k)
    EXPECT_NEAR(plan["parameters"][names[k]]["sigma"].get<double>() / std::sqrt(cov(k, k)), 1.0,
                1e-5)
        << names[k];
}

// Issue 15, item 6: the optimised plan of the seed plan's stand time against the seed plan, by
// Monte Carlo (2000 joint fits each, data/studies/plan-gain-*.yaml). Every scatter is scaled by
// the seed plan's predicted sigma (`dtgcal plan`), the scaling the search used: the optimised
// plan's worst scaled scatter is at least 25 % below the seed plan's, and its scatter agrees
// with its own prediction within 10 % (the scatter's relative standard error is 1.6 %).
TEST(Plan, OptimisedPlanBeatsTheSeedPlanByAQuarterInTheMonteCarloScatter) {
  auto scatter = [&](const std::string& study_file) {
    const study::StudySpec spec = study::ReadStudySpec(kData + "studies/" + study_file);
    EXPECT_GE(spec.TotalTrials(), 2000);
    const std::string csv =
        study::TrialsCsvHeader(spec) + study::FormatTrialsCsvRows(spec, study::RunTrials(spec, {}));
    const nlohmann::json s = nlohmann::json::parse(study::SummarizeTrialsCsv(spec, csv));
    const nlohmann::json joint = s["points"][0]["methods"]["joint"];
    EXPECT_EQ(joint["failures"], 0) << study_file;
    return joint["parameters"];
  };
  ScratchDir dir;
  const CommandResult r = RunDtgcal({"plan", kData + "plans/eight-position.yaml",
                                     kData + "plans/optimized-seed-time.yaml", "--lat", "55.75",
                                     "--json", dir.File("p.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json plan = nlohmann::json::parse(ReadFile(dir.File("p.json")));
  const nlohmann::json seed = scatter("plan-gain-seed.yaml");
  const nlohmann::json optimized = scatter("plan-gain-optimized.yaml");
  double worst_seed = 0, worst_optimized = 0;
  for (const char* p : study::kScoredParameters) {
    const double scale = plan[0]["parameters"][p]["sigma"];
    worst_seed = std::max(worst_seed, seed[p]["scatter"].get<double>() / scale);
    worst_optimized = std::max(worst_optimized, optimized[p]["scatter"].get<double>() / scale);
    EXPECT_NEAR(
        optimized[p]["scatter"].get<double>() / plan[1]["parameters"][p]["sigma"].get<double>(),
        1.0, 0.10)
        << p;
  }
  std::printf("worst scaled scatter: seed plan %.4f, optimised plan %.4f (%.1f %% lower)\n",
              worst_seed, worst_optimized, 100 * (1 - worst_optimized / worst_seed));
  EXPECT_LE(worst_optimized, 0.75 * worst_seed);
}

TEST(Plan, BadInputRefused) {
  EXPECT_EQ(RunDtgcal({"plan", kData + "plans/eight-position.yaml"}).exit_code, 2);  // no site
  EXPECT_EQ(RunDtgcal({"plan", "/nonexistent.yaml", "--lat", "55"}).exit_code, 2);
  // The plan request's checks: the field's id, worded with the option that fills it.
  struct Case {
    std::vector<std::string> args;
    const char* id;
    const char* words;
  };
  for (const Case& c : std::vector<Case>{
           {{"--sigma-current-mA", "0"},
            "request.sigma_current_mA",
            "--sigma-current-mA=0 is outside (0, 1000] mA"},
           {{"--level-prior-arcsec", "-5"}, "request.prior", "--level-prior-arcsec=-5"},
           {{"--stand-model", "rigid"}, "request.stand_model", "--stand-model='rigid'"},
           {{"--stand-model", "kinematic"},
            "request.stand_model",
            "--stand-model needs --estimate-passport"}}) {
    std::vector<std::string> args = {"plan", kData + "plans/eight-position.yaml", "--lat", "55"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CommandResult r = RunDtgcal(args);
    EXPECT_EQ(r.exit_code, 2) << c.id << ": " << r.err;
    EXPECT_NE(r.err.find("[" + std::string(c.id) + "]"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.words << "\n" << r.err;
  }
}

}  // namespace
}  // namespace dtg::test

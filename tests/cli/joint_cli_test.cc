// dtgcal solve --method joint as a user runs it: the contract JSON, exit 3 with the list of
// unobservable directions, --allow-unobservable, and exit 2 on bad options.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dtg/units.h"
#include "estimators/joint/joint_scenarios.h"

namespace dtg {
namespace {

const Site kSite = MakeSite(55.75, 150.0);

std::string WriteSeedPlanCsv(const test::ScratchDir& dir, bool sigmas) {
  std::mt19937_64 rng(12);
  const auto plan = test::EightPositionPlan();
  MeasurementSet set = test::SyntheticMeasurements(plan, test::Table2Gyro(),
                                                   test::RandomStartDrifts(plan, rng), {}, kSite);
  if (sigmas) test::AddCurrentNoise(&set, 2e-4, rng);
  const std::string path = dir.File("seed.csv");
  WriteMeasurementsCsv(path, set);
  return path;
}

TEST(JointCli, OutputFollowsTheContract) {
  test::ScratchDir dir;
  const std::string csv = WriteSeedPlanCsv(dir, true);
  const test::CommandResult r =
      test::RunDtgcal({"solve", csv, "--lat", "55.75", "--height", "150", "--method", "joint",
                       "--json", dir.File("out.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::ReadFile(dir.File("out.json")));
  EXPECT_EQ(j["format"], "dtg-calibration/1");
  EXPECT_EQ(j["method"], "joint");
  ASSERT_EQ(j["gyros"].size(), 1u);
  const auto& g = j["gyros"][0];
  EXPECT_EQ(g["id"], "gyro");
  for (const char* n : {"Kx", "Ky", "Kxy", "Kyx"}) {
    EXPECT_EQ(g["parameters"][n]["unit"], "deg/h/mA");
    EXPECT_TRUE(g["parameters"][n]["sigma"].is_number());
  }
  EXPECT_NEAR(g["parameters"]["Kx"]["value"].get<double>(), test::Table2Gyro().scale_deg_h_mA[kKx],
              5 * g["parameters"]["Kx"]["sigma"].get<double>());
  for (const char* n : {"wgx", "wgy", "wkvx", "wkvy"})
    EXPECT_EQ(g["parameters"][n]["unit"], "deg/h/g");
  EXPECT_EQ(g["parameters"]["wh"]["fitted"], false);
  EXPECT_TRUE(g["parameters"]["wh"]["sigma"].is_null());
  EXPECT_EQ(g["drift"]["s1"]["w0x"]["unit"], "deg/h");
  EXPECT_FALSE(j.contains("passport"));
  // 16 residuals, 8 + 2 x 2 parameters.
  EXPECT_EQ(j["fit"]["dof"], 4);
  EXPECT_TRUE(j["fit"]["chi2"].is_number());
  EXPECT_EQ(j["observability"]["rank"], 12);
  EXPECT_EQ(j["observability"]["parameters"], 12);
  EXPECT_TRUE(j["observability"]["unobservable"].empty());
  EXPECT_NE(r.out.find("method: joint"), std::string::npos);
}

TEST(JointCli, WithoutSigmaColumnsEstimatesTheNoiseLevel) {
  test::ScratchDir dir;
  std::mt19937_64 rng(3);
  const auto plan = test::AzimuthPlan({0, 180});
  MeasurementSet set = test::SyntheticMeasurements(plan, test::Table2Gyro(),
                                                   test::RandomStartDrifts(plan, rng), {}, kSite);
  std::normal_distribution<double> n(0, 2e-4);
  for (MeasurementRow& row : set.rows) row.J_mA += Eigen::Vector2d(n(rng), n(rng));
  WriteMeasurementsCsv(dir.File("m.csv"), set);
  const test::CommandResult r =
      test::RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--method", "joint", "--json",
                       dir.File("o.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::ReadFile(dir.File("o.json")));
  EXPECT_TRUE(j["fit"]["chi2"].is_null());
  EXPECT_TRUE(j["gyros"][0]["parameters"]["Kx"]["sigma"].is_number());
  // 32 residuals - 16 parameters: the estimated level is within a factor 2 of the truth.
  const double s = j["fit"]["noise_level_mA"].get<double>();
  EXPECT_GT(s, 1e-4);
  EXPECT_LT(s, 4e-4);
}

TEST(JointCli, SeedPlanWithEstimatedPassportExitsThreeWithTheList) {
  test::ScratchDir dir;
  const std::string csv = WriteSeedPlanCsv(dir, true);
  const test::CommandResult r =
      test::RunDtgcal({"solve", csv, "--lat", "55.75", "--method", "joint", "--estimate-passport",
                       "--json", dir.File("out.json")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("alpha["), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("w0"), std::string::npos) << r.err;
  EXPECT_FALSE(test::FileExists(dir.File("out.json")));  // no partial output

  const test::CommandResult a =
      test::RunDtgcal({"solve", csv, "--lat", "55.75", "--method", "joint", "--estimate-passport",
                       "--allow-unobservable", "--json", dir.File("out.json")});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const nlohmann::json j = nlohmann::json::parse(test::ReadFile(dir.File("out.json")));
  EXPECT_EQ(j["observability"]["parameters"], 36);
  EXPECT_LE(j["observability"]["rank"].get<int>(), 17);
  ASSERT_FALSE(j["observability"]["unobservable"].empty());
  EXPECT_TRUE(j["observability"]["unobservable"][0]["parameters"].is_array());
  EXPECT_TRUE(j.contains("passport"));
  EXPECT_TRUE(j["passport"]["1A"]["alpha_deg"].contains("sigma"));
}

TEST(JointCli, PassportRecoveryThroughTheCli) {
  test::ScratchDir dir;
  std::mt19937_64 rng(8);
  const auto plan = test::AzimuthPlan({0, 90, 180, 270});
  const StandPassport truth =
      test::GaugedRandomPassport(plan, 10 * kArcsecToRad, 0.05 * kDegToRad, rng);
  MeasurementSet set = test::SyntheticMeasurements(
      plan, test::Table2Gyro(), test::RandomStartDrifts(plan, rng), truth, kSite);
  test::AddCurrentNoise(&set, 2e-4, rng);
  WriteMeasurementsCsv(dir.File("m.csv"), set);
  WritePassportJson(dir.File("p.json"), test::TiltPriorPassport(truth, 10 * kArcsecToRad));
  const test::CommandResult r = test::RunDtgcal(
      {"solve", dir.File("m.csv"), "--lat", "55.75", "--height", "150", "--method", "joint",
       "--passport", dir.File("p.json"), "--estimate-passport", "--json", dir.File("o.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::ReadFile(dir.File("o.json")));
  for (const auto& [label, e] : truth.positions) {
    const auto& a = j["passport"][label]["gamma_deg"];
    EXPECT_LT(std::abs(a["value"].get<double>() - e.angles_rad[2] * kRadToDeg),
              4 * a["sigma"].get<double>())
        << label;
  }
}

TEST(JointCli, BadOptionsExitTwo) {
  test::ScratchDir dir;
  const std::string csv = WriteSeedPlanCsv(dir, true);
  const std::vector<std::vector<std::string>> bad = {
      {"--method", "joint", "--loss", "squared"},
      {"--method", "joint", "--loss", "huber", "--loss-scale", "-1"},
      {"--method", "joint", "--loss-scale", "nan"},
      {"--method", "joint", "--threads", "-1"},
      {"--method", "joint", "--threads", "two"},
      {"--method", "analytic", "--estimate-passport"},
      {"--method", "iterative", "--fit-wh"},
  };
  for (const auto& extra : bad) {
    std::vector<std::string> args = {"solve", csv, "--lat", "55.75"};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CommandResult r = test::RunDtgcal(args);
    std::string joined;
    for (const auto& a : extra) joined += a + " ";
    EXPECT_EQ(r.exit_code, 2) << joined << r.err;
    EXPECT_FALSE(r.err.empty()) << joined;
  }
  // A robust loss is accepted and named in the fit section.
  const test::CommandResult ok =
      test::RunDtgcal({"solve", csv, "--lat", "55.75", "--method", "joint", "--loss", "cauchy",
                       "--loss-scale", "2"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("cauchy"), std::string::npos);
}

}  // namespace
}  // namespace dtg

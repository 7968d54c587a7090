// `dtgcal plan optimize` as a user runs it: its outputs are taken by `plan` and `simulate` as
// they are, bad input exits 2 with no output, and the shipped optimised plan beats the seed plan
// by the margin as `dtgcal plan` (plan design, not the search) predicts it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace dtg::test {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";

TEST(PlanOptimizeCli, WritesAPlanThatPlanAndSimulateTake) {
  ScratchDir dir;
  const CommandResult r =
      RunDtgcal({"plan", "optimize", "--lat", "55.75", "--theta-deg", "0,90", "--phi-deg",
                 "0,90,180,270", "--max-starts", "2", "--restarts", "4", "--out",
                 dir.File("o.yaml"), "--json", dir.File("o.json"), "--svg", dir.File("o.svg")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("o.json")));
  EXPECT_EQ(j["format"], "dtg-plan-report/1");
  EXPECT_EQ(j["reference"]["plan"], "eight-position");
  // 8 x (60 + 30) + 2 x 20 + 14 x 360 / 22 s (tests/plan_optimize/search_test.cc).
  EXPECT_NEAR(j["reference"]["duration_s"].get<double>(), 989.09, 0.01);
  EXPECT_LE(j["duration_s"].get<double>(), j["optimize"]["budget_s"].get<double>());
  EXPECT_NEAR(j["reference"]["worst_scaled_sigma"].get<double>(), 1.0, 1e-3);
  EXPECT_TRUE(ReadFile(dir.File("o.svg")).rfind("<svg", 0) == 0);
  // In this small space the drift order costs two more index steps than the seed plan's, so at
  // its stand time the dwells are shorter and the plan is worse: said as such, not as "lower".
  const double gain = j["optimize"]["gain"].get<double>();
  EXPECT_LT(gain, 0.0);
  EXPECT_NE(r.out.find(" % higher"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("note: no plan of this search space beats 'eight-position'"),
            std::string::npos)
      << r.out;
  const CommandResult plan =
      RunDtgcal({"plan", dir.File("o.yaml"), "--lat", "55.75", "--json", dir.File("p.json")});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const nlohmann::json p = nlohmann::json::parse(ReadFile(dir.File("p.json")));
  EXPECT_NEAR(p["duration_s"].get<double>(), j["duration_s"].get<double>(), 1e-9);
  EXPECT_NEAR(p["parameters"]["Kx"]["sigma"].get<double>(),
              j["parameters"]["Kx"]["sigma"].get<double>(), 1e-12);
  const CommandResult sim =
      RunDtgcal({"simulate", "--plan", dir.File("o.yaml"), "--gyro", kData + "gyros/table2.yaml",
                 "--lat", "55.75", "--csv", dir.File("m.csv")});
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
}

// A kinematic passport predicts every position of the search: the search's own evaluation of the
// reference plan is then what `dtgcal plan` gives for it with that passport (plan design from the
// joint fit's covariance, another path), and not what it gives on an ideal stand.
TEST(PlanOptimizeCli, KinematicPassportPredictsTheSearchPositions) {
  ScratchDir dir;
  const std::string stand = kData + "examples/kinematic-stand.yaml";
  auto optimize = [&](const std::vector<std::string>& extra, const std::string& json) {
    std::vector<std::string> args = {"plan",         "optimize",
                                     "--lat",        "55.75",
                                     "--theta-deg",  "0,90",
                                     "--phi-deg",    "0,90,180,270",
                                     "--max-starts", "2",
                                     "--restarts",   "2",
                                     "--out",        dir.File(json + ".yaml"),
                                     "--json",       dir.File(json)};
    args.insert(args.end(), extra.begin(), extra.end());
    const CommandResult r = RunDtgcal(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(ReadFile(dir.File(json)))["reference"]["parameters"];
  };
  const nlohmann::json with = optimize({"--passport", stand}, "k.json");
  const nlohmann::json ideal = optimize({}, "i.json");
  const CommandResult plan =
      RunDtgcal({"plan", kData + "plans/eight-position.yaml", "--lat", "55.75", "--passport", stand,
                 "--json", dir.File("p.json")});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const nlohmann::json p = nlohmann::json::parse(ReadFile(dir.File("p.json")))["parameters"];
  for (const char* n : {"Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy"}) {
    const double a = with[n]["sigma"].get<double>(), b = p[n]["sigma"].get<double>();
    EXPECT_NEAR(a, b, 1e-9 * b) << n;
  }
  // The stand's arcminutes move wgx's sigma by about 3e-4 of itself.
  EXPECT_GT(std::abs(with["wgx"]["sigma"].get<double>() / ideal["wgx"]["sigma"].get<double>() - 1),
            1e-4);
}

TEST(PlanOptimizeCli, BadInputExitsTwoWithNoOutput) {
  ScratchDir dir;
  const std::string out = dir.File("o.yaml");
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"plan", "optimize", "--lat", "55.75", "--out", out};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunDtgcal(args);
  };
  // Each refusal names the request field by its option (the library's neutral error, worded by
  // the command line) and the value at fault.
  struct Case {
    std::vector<std::string> args;
    const char* id;
    const char* words;
  };
  for (const Case& c : std::vector<Case>{
           {{"--criterion", "E"}, "request.criterion", "--criterion='E'"},
           {{"--target-sigma", "Kz=0.01"}, "request.target_sigma", "--target-sigma: 'Kz'"},
           {{"--target-sigma", "Kx=-1"}, "request.target_sigma", "--target-sigma Kx=-1"},
           {{"--target-sigma", "wh=0.01"}, "request.target_sigma", "wh needs --fit-wh"},
           {{"--weight", "Kx"}, "cli.usage", "--weight takes NAME=VALUE"},
           {{"--weight", "Kx=-1"}, "request.weight", "--weight Kx=-1"},
           {{"--theta-deg", "30"}, "request.theta_deg", "--theta-deg 30 deg"},
           {{"--theta-deg", "180"}, "request.theta_deg", "--theta-deg=180 is outside [-135, 135]"},
           {{"--phi-deg", "400"}, "request.phi_deg", "--phi-deg=400 is outside [-360, 360]"},
           {{"--max-stand-time-h", "0"}, "request.max_stand_time_h", "--max-stand-time-h=0"},
           {{"--max-stand-time-h", "1e9"},
            "request.max_stand_time_h",
            "--max-stand-time-h=1000000000"},
           {{"--dwell-step-s", "1e-9"}, "request.dwell_step_s", "--dwell-step-s=1e-09"},
           {{"--min-dwell-s", "0"}, "request.min_dwell_s", "--min-dwell-s=0"},
           {{"--sample-rate-hz", "1e6"}, "request.sample_rate_hz", "--sample-rate-hz=1000000"},
           {{"--settle-s", "-1"}, "request.settle_s", "--settle-s=-1"},
           {{"--base-turn-s", "-1"}, "request.base_turn_s", "--base-turn-s=-1"},
           {{"--max-starts", "0"}, "request.max_starts", "--max-starts=0 is outside [1, 50]"},
           {{"--max-positions-per-start", "9"},
            "request.max_positions_per_start",
            "--max-positions-per-start=9 is outside [1, 8]"},
           {{"--restarts", "1001"}, "request.restarts", "--restarts=1001"},
           {{"--sigma-current-mA", "0"}, "request.sigma_current_mA", "--sigma-current-mA=0"},
           {{"--stand-model", "kinematic"},
            "request.stand_model",
            "--stand-model needs --estimate-passport"},
           {{"--gyro", out}, "request.output-clash", "--out"},
           {{"--reference", "/no/such.yaml"}, "plan.open", "/no/such.yaml"}}) {
    const CommandResult r = run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.id << ": " << r.err;
    EXPECT_NE(r.err.find("[" + std::string(c.id) + "]"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.words << "\n" << r.err;
    EXPECT_FALSE(FileExists(out)) << c.id;
  }
  EXPECT_EQ(RunDtgcal({"plan", "optimize", "--out", out}).exit_code, 2);  // no site
  EXPECT_EQ(RunDtgcal({"plan", "--lat", "55.75"}).exit_code, 2);          // no plan
}

// The goal, as plan design predicts it: at the seed plan's stand time the shipped
// optimised plan's worst sigma, each scaled by the seed plan's own, is at least 25 % lower.
TEST(PlanOptimizeCli, ShippedOptimisedPlanIsAtLeastAQuarterBetterThanTheSeedPlan) {
  ScratchDir dir;
  const CommandResult r = RunDtgcal({"plan", kData + "plans/eight-position.yaml",
                                     kData + "plans/optimized-seed-time.yaml", "--lat", "55.75",
                                     "--json", dir.File("p.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("p.json")));
  EXPECT_LE(j[1]["duration_s"].get<double>(), j[0]["duration_s"].get<double>());
  double worst = 0;
  for (const auto& [name, v] : j[0]["parameters"].items())
    worst =
        std::max(worst, j[1]["parameters"][name]["sigma"].get<double>() / v["sigma"].get<double>());
  EXPECT_LE(worst, 0.75);
}

// --spec scales each sigma by its tolerance (unlisted parameters are not scored), --weight
// multiplies; A and D criteria run too.
TEST(PlanOptimizeCli, SpecToleranceAndWeightSetTheScaling) {
  ScratchDir dir;
  dir.Write("spec.yaml",
            "format: dtg-gyro-spec/1\nparameters:\n  Kx: {nominal: 75, tolerance: 0.5}\n"
            "  wgx: {nominal: 2, tolerance: 0.1}\n  w0x: {nominal: 0, tolerance: 2}\n");
  for (const char* criterion : {"A", "D", "minimax"}) {
    const CommandResult r =
        RunDtgcal({"plan", "optimize", "--lat", "55.75", "--spec", dir.File("spec.yaml"),
                   "--weight", "wgx=3", "--criterion", criterion, "--theta-deg", "0,90",
                   "--restarts", "3", "--json", dir.File("o.json")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("o.json")));
    EXPECT_EQ(j["optimize"]["criterion"], criterion);
    EXPECT_DOUBLE_EQ(j["optimize"]["scale_factor"]["Kx"].get<double>(), 1 / 0.5);
    EXPECT_DOUBLE_EQ(j["optimize"]["scale_factor"]["wgx"].get<double>(), 3 / 0.1);
    EXPECT_EQ(j["optimize"]["scale_factor"]["Ky"].get<double>(), 0.0);
    // The worst scaled sigma is the larger of 2 sigma(Kx) and 30 sigma(wgx).
    EXPECT_NEAR(j["worst_scaled_sigma"].get<double>(),
                std::max(2 * j["parameters"]["Kx"]["sigma"].get<double>(),
                         30 * j["parameters"]["wgx"]["sigma"].get<double>()),
                1e-12);
  }
}

// --target-sigma: the shortest plan reaching the seed plan's own sigmas on every parameter; as
// `dtgcal plan` predicts it, it reaches them, and (with the base turns) in less stand time.
TEST(PlanOptimizeCli, TargetSigmasAreReachedInLessTimeThanTheSeedPlan) {
  ScratchDir dir;
  ASSERT_EQ(RunDtgcal({"plan", kData + "plans/eight-position.yaml", "--lat", "55.75", "--json",
                       dir.File("seed.json")})
                .exit_code,
            0);
  const nlohmann::json seed = nlohmann::json::parse(ReadFile(dir.File("seed.json")));
  std::vector<std::string> args = {"plan",           "optimize",        "--lat",      "55.75",
                                   "--azimuths-deg", "0,90,180,270",    "--restarts", "8",
                                   "--out",          dir.File("t.yaml")};
  for (const auto& [name, v] : seed["parameters"].items()) {
    args.push_back("--target-sigma");
    args.push_back(name + "=" + std::to_string(v["sigma"].get<double>()));
  }
  const CommandResult r = RunDtgcal(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(RunDtgcal({"plan", dir.File("t.yaml"), "--lat", "55.75", "--json", dir.File("t.json")})
                .exit_code,
            0);
  const nlohmann::json t = nlohmann::json::parse(ReadFile(dir.File("t.json")));
  for (const auto& [name, v] : seed["parameters"].items())
    EXPECT_LE(t["parameters"][name]["sigma"].get<double>(), v["sigma"].get<double>() * 1.001)
        << name;
  EXPECT_LT(t["duration_s"].get<double>(), 0.9 * seed["duration_s"].get<double>());
}

// The other shipped plans determine what they are for.
TEST(PlanOptimizeCli, ShippedWhAndPassportPlansDetermineTheirParameters) {
  ScratchDir dir;
  CommandResult r = RunDtgcal({"plan", kData + "plans/optimized-wh.yaml", "--lat", "55.75",
                               "--fit-wh", "--json", dir.File("wh.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("wh.json")));
  EXPECT_TRUE(j["parameters"]["wh"]["sigma"].is_number());
  EXPECT_EQ(j["rank"], j["parameter_count"]);
  r = RunDtgcal({"plan", kData + "plans/optimized-passport.yaml", "--lat", "55.75",
                 "--estimate-passport", "--level-prior-arcsec", "10", "--json",
                 dir.File("pp.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(ReadFile(dir.File("pp.json")));
  EXPECT_EQ(j["rank"], j["parameter_count"]);
  EXPECT_TRUE(j["unobservable"].empty());
}

}  // namespace
}  // namespace dtg::test

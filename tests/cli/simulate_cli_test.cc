// dtgcal simulate run as a user would: same seed same bytes, truth written, solve gives the gyro
// back, bad input exits 2 without output files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace dtg {
namespace {

using test::FileExists;
using test::ReadFile;
using test::RunDtgcal;
using test::ScratchDir;

const std::string kPlan = std::string(DTG_SOURCE_DIR) + "/data/plans/eight-position.yaml";
const std::string kGyro = std::string(DTG_SOURCE_DIR) + "/data/gyros/table2.yaml";

std::vector<std::string> Args(const ScratchDir& d, const std::string& tag,
                              const std::string& seed) {
  return {"simulate",
          "--plan",
          kPlan,
          "--gyro",
          kGyro,
          "--lat",
          "55.75",
          "--seed",
          seed,
          "--csv",
          d.File(tag + ".csv"),
          "--truth-json",
          d.File(tag + ".json"),
          "--samples-out",
          d.File(tag + ".raw.csv")};
}

TEST(SimulateCli, SameSeedSameBytes) {
  ScratchDir d;
  ASSERT_EQ(RunDtgcal(Args(d, "a", "17")).exit_code, 0);
  ASSERT_EQ(RunDtgcal(Args(d, "b", "17")).exit_code, 0);
  ASSERT_EQ(RunDtgcal(Args(d, "c", "18")).exit_code, 0);
  for (const char* ext : {".csv", ".json", ".raw.csv"}) {
    EXPECT_EQ(ReadFile(d.File(std::string("a") + ext)), ReadFile(d.File(std::string("b") + ext)))
        << ext;
    EXPECT_NE(ReadFile(d.File(std::string("a") + ext)), ReadFile(d.File(std::string("c") + ext)))
        << ext;
  }
  // 8 positions x 60 s x 100 Hz samples plus the header.
  const std::string raw = ReadFile(d.File("a.raw.csv"));
  EXPECT_EQ(std::count(raw.begin(), raw.end(), '\n'), 8 * 6000 + 1);
}

TEST(SimulateCli, SolveGivesTheGyroBackWithinItsSigmas) {
  ScratchDir d;
  ASSERT_EQ(RunDtgcal(Args(d, "m", "3")).exit_code, 0);
  const auto solved = RunDtgcal({"solve", d.File("m.csv"), "--lat", "55.75", "--method", "analytic",
                                 "--json", d.File("cal.json")});
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  const nlohmann::json cal = nlohmann::json::parse(ReadFile(d.File("cal.json")));
  const nlohmann::json truth = nlohmann::json::parse(ReadFile(d.File("m.json")));
  EXPECT_EQ(truth["format"], "dtg-sim-truth/1");
  EXPECT_EQ(truth["visits"].size(), 8u);
  for (const char* name : {"Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy"}) {
    const auto& p = cal["gyros"][0]["parameters"][name];
    EXPECT_LT(std::fabs(p["value"].get<double>() - truth["gyro"][name].get<double>()),
              4 * p["sigma"].get<double>())
        << name;
  }
  for (const char* start : {"s1", "s2"})
    for (const char* w : {"w0x", "w0y"}) {
      const auto& p = cal["gyros"][0]["drift"][start][w];
      EXPECT_LT(std::fabs(p["value"].get<double>() - truth["starts"][start][w].get<double>()),
                4 * p["sigma"].get<double>())
          << start << " " << w;
    }
}

TEST(SimulateCli, BadGyroFileExitsTwoWithLocationAndWritesNothing) {
  ScratchDir d;
  d.Write("bad.yaml", "Kx: 75\nKy: 74\nnoise_sigma: 0.1\n");
  const auto r = RunDtgcal({"simulate", "--plan", kPlan, "--gyro", d.File("bad.yaml"), "--lat",
                            "55.75", "--csv", d.File("m.csv"), "--truth-json", d.File("t.json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:3:1: unknown key 'noise_sigma'"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(d.File("m.csv")));
  EXPECT_FALSE(FileExists(d.File("t.json")));
}

TEST(SimulateCli, PassportAndBaseAzimuthRoundTripThroughSolve) {
  // The seed's Table 3 angles as a passport; the analytic solution with the same passport gives
  // the gyro back within its sigmas, and the truth lists passport + lock angles per visit.
  ScratchDir d;
  d.Write("p.json", R"({"format": "dtg-stand-passport/1", "stand": "T3", "positions": {
    "1A": {"alpha_deg": 0, "beta_deg": 0, "gamma_deg": 10.75},
    "1B": {"alpha_deg": 0, "beta_deg": 0, "gamma_deg": 10.75},
    "1C": {"alpha_deg": 0, "beta_deg": 0, "gamma_deg": 10.75},
    "1D": {"alpha_deg": 0, "beta_deg": 0, "gamma_deg": 10.75},
    "2A": {"alpha_deg": 0, "beta_deg": 10.75, "gamma_deg": 0},
    "2B": {"alpha_deg": 10.75, "beta_deg": 0, "gamma_deg": 0},
    "2C": {"alpha_deg": 0, "beta_deg": -10.75, "gamma_deg": 0},
    "2D": {"alpha_deg": -10.75, "beta_deg": 0, "gamma_deg": 0}}})");
  ASSERT_EQ(RunDtgcal({"simulate", "--plan", kPlan, "--gyro", kGyro, "--lat", "55.75", "--passport",
                       d.File("p.json"), "--level", "means", "--csv", d.File("m.csv"),
                       "--truth-json", d.File("t.json")})
                .exit_code,
            0);
  const nlohmann::json truth = nlohmann::json::parse(ReadFile(d.File("t.json")));
  EXPECT_NEAR(truth["visits"][0]["gamma_deg"].get<double>(), 10.75, 6 * 30.0 / 3600);
  EXPECT_EQ(truth["passport"]["stand"], "T3");
  const auto solved = RunDtgcal({"solve", d.File("m.csv"), "--lat", "55.75", "--passport",
                                 d.File("p.json"), "--json", d.File("cal.json")});
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  const nlohmann::json cal = nlohmann::json::parse(ReadFile(d.File("cal.json")));
  for (const char* name : {"Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy"}) {
    const auto& p = cal["gyros"][0]["parameters"][name];
    EXPECT_LT(std::fabs(p["value"].get<double>() - truth["gyro"][name].get<double>()),
              4 * p["sigma"].get<double>())
        << name;
  }
  // Means are drawn directly: raw samples cannot be written then.
  EXPECT_EQ(RunDtgcal({"simulate", "--plan", kPlan, "--gyro", kGyro, "--lat", "55.75", "--level",
                       "means", "--csv", d.File("x.csv"), "--samples-out", d.File("x.raw")})
                .exit_code,
            2);
  EXPECT_FALSE(FileExists(d.File("x.csv")));
}

// One description, many gyros: --gyro-id names the simulated gyro, so that two sessions made
// from one file are two gyros in one joint fit; an id that is not one CSV field is refused.
TEST(SimulateCli, GyroIdNamesTheSimulatedGyro) {
  ScratchDir d;
  for (const char* id : {"SN-1", "SN-2"}) {
    std::vector<std::string> a = Args(d, id, id[3] == '1' ? "1" : "2");
    a.insert(a.end(), {"--gyro-id", id});
    ASSERT_EQ(RunDtgcal(a).exit_code, 0) << id;
    EXPECT_NE(ReadFile(d.File(std::string(id) + ".csv")).find("\n" + std::string(id) + ","),
              std::string::npos)
        << id;
  }
  const test::CommandResult r =
      RunDtgcal({"solve", d.File("SN-1.csv"), d.File("SN-2.csv"), "--lat", "55.75", "--method",
                 "joint", "--json", d.File("r.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(d.File("r.json")));
  ASSERT_EQ(j["gyros"].size(), 2u);
  EXPECT_EQ(j["gyros"][0]["id"], "SN-1");
  EXPECT_EQ(j["gyros"][1]["id"], "SN-2");
  std::vector<std::string> bad = Args(d, "bad", "3");
  bad.insert(bad.end(), {"--gyro-id", "a,b"});
  const test::CommandResult b = RunDtgcal(bad);
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("[request.gyro_id]"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("--gyro-id 'a,b'"), std::string::npos) << b.err;  // the option, the value
  EXPECT_FALSE(FileExists(d.File("bad.csv")));
  bad.back() = "";  // given empty: refused, not taken as absent
  const test::CommandResult e = RunDtgcal(bad);
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("[request.gyro_id]"), std::string::npos) << e.err;
  EXPECT_FALSE(FileExists(d.File("bad.csv")));
}

// The simulate request's checks, worded with the options that fill the fields.
TEST(SimulateCli, ABadRequestNamesTheOption) {
  ScratchDir d;
  std::vector<std::string> a = Args(d, "m", "1");  // with --samples-out
  a.insert(a.end(), {"--level", "means"});
  const test::CommandResult r = RunDtgcal(a);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("[request.level]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--samples-out needs --level samples"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(d.File("m.csv")));
  EXPECT_FALSE(FileExists(d.File("m.raw.csv")));
}

TEST(SimulateCli, MissingLatitudeIsBadUsage) {
  ScratchDir d;
  const auto r =
      RunDtgcal({"simulate", "--plan", kPlan, "--gyro", kGyro, "--csv", d.File("m.csv")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(FileExists(d.File("m.csv")));
}

}  // namespace
}  // namespace dtg

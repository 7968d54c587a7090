// A level prior the data contradict, through the built dtgcal (issue 25, item 3): a stand whose
// tilts are 5 arcmin is calibrated on four azimuths with a 10-arcsec level prior. passport
// estimate refuses it (exit 3, passport.prior-conflict, no file); --accept-prior-conflict keeps
// it flagged, and a solve that holds its angles says so in its result.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "support/test_support.h"

namespace dtg::test {
namespace {

std::string Data() { return std::string(DTG_SOURCE_DIR) + "/data/"; }

TEST(PriorConflictCli, ATooTightLevelPriorIsRefusedOrKeptFlagged) {
  ScratchDir dir;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> arcmin5(0.0, 5.0 / 60.0);
  nlohmann::json stand = {{"format", "dtg-stand-passport/1"}, {"stand", "truth"}};
  for (const char* l : {"1A", "1B", "1C", "1D", "2A", "2B", "2C", "2D"})
    stand["positions"][l] = {
        {"alpha_deg", arcmin5(rng)}, {"beta_deg", arcmin5(rng)}, {"gamma_deg", arcmin5(rng)}};
  dir.Write("stand.json", stand.dump());
  const std::string four = dir.File("four.csv"), seed = dir.File("seed.csv");
  for (const auto& [plan, csv] :
       {std::pair{"four-azimuths.yaml", four}, {"eight-position.yaml", seed}}) {
    const CommandResult r = RunDtgcal(
        {"simulate", "--plan", Data() + "plans/" + plan, "--gyro", Data() + "gyros/table2.yaml",
         "--passport", dir.File("stand.json"), "--lat", "55.75", "--seed", "3", "--csv", csv});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::vector<std::string> estimate = {
      "passport", "estimate", four, "--lat", "55.75", "--level-prior-arcsec", "10"};
  std::vector<std::string> refused = estimate;
  refused.insert(refused.end(), {"--out", dir.File("p.json")});
  const CommandResult r = RunDtgcal(refused);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("[passport.prior-conflict]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--level-prior-arcsec about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--accept-prior-conflict"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(dir.File("p.json")));

  std::vector<std::string> kept = estimate;
  kept.insert(kept.end(), {"--accept-prior-conflict", "--out", dir.File("p.json")});
  const CommandResult k = RunDtgcal(kept);
  ASSERT_EQ(k.exit_code, 0) << k.err;
  EXPECT_NE(k.out.find("CONFLICT, kept as asked"), std::string::npos) << k.out;
  const nlohmann::json p = nlohmann::json::parse(ReadFile(dir.File("p.json")));
  EXPECT_TRUE(p["estimation"]["prior_check"]["accepted"].get<bool>());
  EXPECT_LT(p["estimation"]["prior_check"]["p_value"].get<double>(), 1e-3);

  // Without priors the same session is fine: nothing to contradict.
  const CommandResult free =
      RunDtgcal({"passport", "estimate", four, "--lat", "55.75", "--out", dir.File("free.json")});
  EXPECT_EQ(free.exit_code, 0) << free.err;

  const CommandResult s =
      RunDtgcal({"solve", seed, "--lat", "55.75", "--passport", dir.File("p.json"), "--json",
                 dir.File("r.json"), "--accept-inconsistent"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json result = nlohmann::json::parse(ReadFile(dir.File("r.json")));
  EXPECT_TRUE(result["fit"]["passport"]["prior_conflict"].get<bool>()) << result["fit"].dump();
  EXPECT_EQ(result["fit"]["passport"]["file"], dir.File("p.json"));
}

}  // namespace
}  // namespace dtg::test

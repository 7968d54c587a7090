// dtgcal history: every certification of a gyro, oldest first, read back from the archive.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "support/test_support.h"

namespace dtg::test {
namespace {

TEST(HistoryCli, ListsEveryResultOfTheGyroWithItsValues) {
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  for (const char* seed : {"1", "2"}) {
    const CommandResult c =
        RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
                   "--session", std::string("run") + seed, "--seed", seed, "--json",
                   dir.File(std::string("r") + seed + ".json")});
    ASSERT_EQ(c.exit_code, 0) << c.err;
  }
  const nlohmann::json r1 = nlohmann::json::parse(ReadFile(dir.File("r1.json")));
  const std::string gyro = r1["gyros"][0]["id"];
  const CommandResult h = RunDtgcal({"history", db, "--gyro", gyro});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  // Header, 2 results, units line and the trend test's lines, the first with the first run's Kx.
  int lines = 0;
  for (char c : h.out) lines += c == '\n';
  EXPECT_GE(lines, 5) << h.out;
  EXPECT_NE(h.out.find("trend: "), std::string::npos) << h.out;
  char kx[32];
  std::snprintf(kx, sizeof kx, "%.4f", r1["gyros"][0]["parameters"]["Kx"]["value"].get<double>());
  EXPECT_NE(h.out.find(kx), std::string::npos) << h.out;
  const CommandResult none = RunDtgcal({"history", db, "--gyro", "no-such-gyro"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no calibration result for gyro 'no-such-gyro'"), std::string::npos);
  // The serials that have results are listed (the archive's sessions measured `gyro`).
  EXPECT_NE(none.err.find("(gyros with results: " + gyro + ")"), std::string::npos) << none.err;
  EXPECT_EQ(RunDtgcal({"history", dir.File("missing.db"), "--gyro", gyro}).exit_code, 2);
  // --json: both results with value and sigma, and the trend flags of the text.
  ASSERT_EQ(RunDtgcal({"history", db, "--gyro", gyro, "--json", dir.File("h.json")}).exit_code, 0);
  const nlohmann::json hj = nlohmann::json::parse(ReadFile(dir.File("h.json")));
  EXPECT_EQ(hj["format"], "dtg-gyro-history/1");
  ASSERT_EQ(hj["results"].size(), 2u);
  EXPECT_EQ(hj["results"][0]["parameters"]["Kx"]["value"],
            r1["gyros"][0]["parameters"]["Kx"]["value"]);
  EXPECT_EQ(hj["results"][0]["parameters"]["Kx"]["sigma"],
            r1["gyros"][0]["parameters"]["Kx"]["sigma"]);
  EXPECT_TRUE(hj["trend"].is_array());
}

// Turn-on to turn-on repeatability over three certifications of one gyro (two starts each, so six
// turn-ons), checked against the mean and sample standard deviation of the w0 values in the
// result files certify wrote; and the history figure.
TEST(HistoryCli, TurnOnRepeatabilityAndPlot) {
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  std::vector<nlohmann::json> results;
  for (const char* seed : {"1", "2", "3"}) {
    const std::string json = dir.File(std::string("r") + seed + ".json");
    const CommandResult c =
        RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
                   "--session", std::string("run") + seed, "--seed", seed, "--json", json});
    ASSERT_EQ(c.exit_code, 0) << c.err;
    results.push_back(nlohmann::json::parse(ReadFile(json)));
  }
  const std::string gyro = results[0]["gyros"][0]["id"];
  const CommandResult h = RunDtgcal(
      {"history", db, "--gyro", gyro, "--json", dir.File("h.json"), "--plot", dir.File("h.svg")});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_NE(h.out.find("turn-on to turn-on repeatability"), std::string::npos) << h.out;
  const nlohmann::json hj = nlohmann::json::parse(ReadFile(dir.File("h.json")));
  for (const char* w : {"w0x", "w0y"}) {
    std::vector<double> v;
    for (const auto& r : results)
      for (const auto& [start, terms] : r["gyros"][0]["drift"].items())
        v.push_back(terms[w]["value"].get<double>());
    ASSERT_EQ(v.size(), 6u);
    double mean = 0.0, ss = 0.0;
    for (double x : v) mean += x / 6.0;
    for (double x : v) ss += (x - mean) * (x - mean);
    const auto& line = hj["repeatability"]["turn_on"][w];
    EXPECT_EQ(line["n"], 6);
    EXPECT_NEAR(line["mean"].get<double>(), mean, 1e-12);
    EXPECT_NEAR(line["sd"].get<double>(), std::sqrt(ss / 5.0), 1e-12);
    EXPECT_EQ(line["unit"], "deg/h");
    EXPECT_EQ(hj["repeatability"]["by_start"]["s1"][w]["n"], 3);
  }
  const std::string svg = ReadFile(dir.File("h.svg"));
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("Kx (deg/h/mA)"), std::string::npos);
  // --plot onto the archive is refused before anything is written; a plot that cannot be
  // written leaves no JSON either.
  const CommandResult clash = RunDtgcal({"history", db, "--gyro", gyro, "--plot", db});
  EXPECT_EQ(clash.exit_code, 2);
  const CommandResult unwritable =
      RunDtgcal({"history", db, "--gyro", gyro, "--json", dir.File("h2.json"), "--plot",
                 dir.File("no-such-dir/h.svg")});
  EXPECT_EQ(unwritable.exit_code, 2) << unwritable.err;
  EXPECT_FALSE(FileExists(dir.File("h2.json")));
}

}  // namespace
}  // namespace dtg::test

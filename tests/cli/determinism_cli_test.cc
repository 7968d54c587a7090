// Deterministic results (issue 24, item 8): a joint fit with the passport estimated writes the
// same bytes whatever --threads says and however often it runs, so that an archived computation
// rerun elsewhere (another core count, another load) is byte-identical. Before the solver ran on
// one thread, six gyros on two threads changed values and sigmas in their last digits (1e-16
// relative), and two runs on two threads could differ from each other.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "shipped_paths.h"
#include "support/test_support.h"

namespace dtg {
namespace {

const std::string kFourAzimuths = test::kData + "plans/four-azimuths.yaml";

// One simulated four-azimuth session (8 positions x 4 base azimuths) of the Table 2 gyro under
// the id `gyro_id`, its noise drawn from `seed`.
std::string SimulateSession(const test::ScratchDir& dir, const std::string& gyro_id, int seed) {
  const std::string csv = dir.File(gyro_id + ".csv");
  const test::CommandResult r = test::RunDtgcal(
      {"simulate", "--plan", kFourAzimuths, "--gyro", test::kShippedGyro, "--lat", "55.75",
       "--seed", std::to_string(seed), "--gyro-id", gyro_id, "--csv", csv});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return csv;
}

// The sessions as one measurements file: the first file's comments and header, then every
// file's rows.
std::string Concatenate(const test::ScratchDir& dir, const std::vector<std::string>& csvs) {
  std::string all;
  for (size_t i = 0; i < csvs.size(); ++i) {
    std::istringstream in(test::ReadFile(csvs[i]));
    bool header_seen = false;
    for (std::string line; std::getline(in, line);) {
      const bool preamble = !header_seen;
      if (line.rfind("#", 0) != 0) header_seen = true;
      if (i == 0 || !preamble) all += line + "\n";
    }
  }
  const std::string path = dir.File("all.csv");
  dir.Write("all.csv", all);
  return path;
}

std::vector<std::string> SimulateGyros(const test::ScratchDir& dir, int gyros) {
  std::vector<std::string> csvs;
  for (int g = 0; g < gyros; ++g)
    csvs.push_back(SimulateSession(dir, "G" + std::to_string(g), 2 + g));
  return csvs;
}

// Runs `args` + --threads N for N = 1, 2, 3 and 2 again (a repeated run), each writing its
// output through `output_flag` to its own file; returns the outputs' contents.
std::vector<std::string> OutputsByThreads(const test::ScratchDir& dir,
                                          const std::vector<std::string>& args,
                                          const std::string& output_flag) {
  std::vector<std::string> outputs;
  int run = 0;
  for (const char* threads : {"1", "2", "3", "2"}) {
    const std::string out = dir.File("out" + std::to_string(run++) + ".json");
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--threads", threads, output_flag, out});
    const test::CommandResult r = test::RunDtgcal(a);
    EXPECT_EQ(r.exit_code, 0) << "--threads " << threads << ": " << r.err;
    outputs.push_back(test::FileExists(out) ? test::ReadFile(out) : "");
  }
  return outputs;
}

void ExpectAllIdentical(const std::vector<std::string>& outputs) {
  ASSERT_FALSE(outputs.empty());
  ASSERT_FALSE(outputs[0].empty());
  const char* runs[] = {"--threads 1", "--threads 2", "--threads 3", "--threads 2 (again)"};
  for (size_t i = 1; i < outputs.size(); ++i)
    EXPECT_TRUE(outputs[i] == outputs[0]) << runs[i] << " differs from " << runs[0];
}

TEST(Determinism, JointFitOfSeveralGyrosIsByteIdenticalAcrossThreads) {
  test::ScratchDir dir;
  const std::string csv = Concatenate(dir, SimulateGyros(dir, 6));
  const std::vector<std::string> outputs =
      OutputsByThreads(dir,
                       {"solve", csv, "--lat", "55.75", "--method", "joint", "--estimate-passport",
                        "--level-prior-arcsec", "10"},
                       "--json");
  ExpectAllIdentical(outputs);
  // The fit is the one asked for: six gyros, the passport estimated, sigmas present.
  EXPECT_NE(outputs[0].find("\"G5\""), std::string::npos);
  EXPECT_NE(outputs[0].find("\"passport\""), std::string::npos);
}

TEST(Determinism, ShippedExamplesAreByteIdenticalAcrossThreads) {
  for (const char* example : {"table2-ideal", "table2-turned-base"}) {
    test::ScratchDir dir;
    ExpectAllIdentical(
        OutputsByThreads(dir,
                         {"solve", test::kData + "examples/" + example + ".csv", "--lat", "55.75",
                          "--method", "joint", "--estimate-passport", "--allow-unobservable",
                          "--passport", test::kExamplePassport},
                         "--json"));
  }
}

TEST(Determinism, PassportEstimateOverSeveralGyrosIsByteIdenticalAcrossThreads) {
  test::ScratchDir dir;
  std::vector<std::string> args = {"passport", "estimate", "--lat", "55.75", "--level-prior-arcsec",
                                   "10"};
  for (const std::string& csv : SimulateGyros(dir, 5)) args.push_back(csv);
  std::vector<std::string> outputs = OutputsByThreads(dir, args, "--out");
  // The one field that is meant to differ: when the passport was written.
  const std::regex created("\"created_utc\": \"[^\"]*\"");
  for (std::string& o : outputs) {
    EXPECT_TRUE(std::regex_search(o, created));
    o = std::regex_replace(o, created, "\"created_utc\": \"T\"");
  }
  ExpectAllIdentical(outputs);
  EXPECT_NE(outputs[0].find("\"covariance"), std::string::npos);
}

}  // namespace
}  // namespace dtg

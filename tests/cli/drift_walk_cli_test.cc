// certify on a backend that does not say the gyro's drift walk (the emulator over TCP, as a real
// stand): the walk is estimated from the session's own rows and the result and the certificate
// say so (issue 25, item 5). The truth is the gyro description the emulator is started with;
// the same session on the simulator (same seed, same samples) takes the walk from that
// description, so the two differ only in where the walk came from.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "support/child_process.h"
#include "support/test_support.h"

namespace dtg {
namespace {

using dtg::test::ReadFile;
using dtg::test::RunDtgcal;
using dtg::test::ScratchDir;
using hw::test::ChildProcess;
using hw::test::StartEmulator;

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";

// The shipped gyro with its walk set to `walk` (the key's line replaced, every other line kept).
std::string GyroWithWalk(const std::string& walk) {
  std::string text = ReadFile(kData + "gyros/table2.yaml");
  const std::string key = "drift_random_walk_deg_h_per_rth:";
  const std::size_t at = text.find(key);
  const std::size_t end = text.find('\n', at);
  return text.replace(at, end - at, key + " " + walk);
}

// The seed's plan with each start's four positions visited six times in turn: starts of 24
// dwells (about 48 minutes), whose residuals show a walk of a few hundredths.
std::string LongStartsPlan() {
  std::string p =
      "format: dtg-test-plan/1\nname: long-starts\nsample_rate_hz: 100\ndwell_s: 60\n"
      "settle_s: 30\nbase_azimuths_deg: [0]\norder: as-written\nstarts:\n";
  for (const auto& [start, theta] : {std::pair<std::string, int>{"s1", 0}, {"s2", 90}}) {
    p += "  - id: " + start + "\n    positions:\n";
    for (int round = 0; round < 6; ++round)
      for (int k = 0; k < 4; ++k)
        p += "      - {label: " + start.substr(1) + std::string(1, "ABCD"[k]) +
             ", theta_deg: " + std::to_string(theta) + ", phi_deg: " + std::to_string(90 * k) +
             "}\n";
  }
  return p;
}

nlohmann::json Certify(const ScratchDir& dir, const std::string& backend,
                       const std::vector<std::string>& more, const std::string& name,
                       std::string* out = nullptr) {
  std::vector<std::string> args = {"certify",
                                   "--backend",
                                   backend,
                                   "--operator",
                                   "tester",
                                   "--lat",
                                   "55.75",
                                   "--archive",
                                   dir.File(name + ".db"),
                                   "--session",
                                   name,
                                   "--json",
                                   dir.File(name + ".json")};
  args.insert(args.end(), more.begin(), more.end());
  const auto r = RunDtgcal(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (out) *out = r.out;
  return nlohmann::json::parse(ReadFile(dir.File(name + ".json")));
}

double Sigma(const nlohmann::json& result, const std::string& name) {
  return result["gyros"][0]["parameters"][name]["sigma"].get<double>();
}
double DriftLine(const nlohmann::json& result, const std::string& name) {
  return result["gyros"][0]["parameters"][name]["budget"]["drift"].get<double>();
}

TEST(DriftWalkCli, EstimatedOverTheEmulatorAsTheSimulatorStatesIt) {
  ScratchDir dir;
  const double walk = 0.05;  // five times the shipped gyro's: long starts see it clearly
  dir.Write("g.yaml", GyroWithWalk("0.05"));
  dir.Write("long.yaml", LongStartsPlan());
  ChildProcess emulator(
      {"emulator", "--tcp", "127.0.0.1:0", "--gyro", dir.File("g.yaml"), "--seed", "1"});
  const std::string tcp = "tcp:" + StartEmulator(emulator);
  const std::vector<std::string> plan = {"--plan", dir.File("long.yaml"), "--method", "joint"};
  std::string text;
  const nlohmann::json t = Certify(dir, tcp, plan, "tcp", &text);
  std::vector<std::string> on_sim = plan;
  on_sim.insert(on_sim.end(), {"--gyro", dir.File("g.yaml"), "--seed", "1"});
  const nlohmann::json s = Certify(dir, "sim", on_sim, "sim");

  const nlohmann::json& st = s["noise"]["drift_walk"];
  EXPECT_EQ(st["source"], "gyro description");
  EXPECT_DOUBLE_EQ(st["value_deg_h_rth"].get<double>(), walk);

  const nlohmann::json& w = t["noise"]["drift_walk"];
  ASSERT_EQ(w["source"], "estimated") << w.dump();
  const nlohmann::json& e = w["estimate"];
  const double value = w["value_deg_h_rth"].get<double>();
  EXPECT_DOUBLE_EQ(value, e["value_deg_h_rth"].get<double>());
  EXPECT_LT(std::abs(value - walk), 3.0 * e["u_deg_h_rth"].get<double>()) << e.dump();
  EXPECT_GT(e["dof"].get<double>(), 5.0);
  EXPECT_LT(e["p_value"].get<double>(), 0.05);
  EXPECT_NE(text.find("drift walk: "), std::string::npos) << text;
  EXPECT_NE(text.find("estimated from the session's samples"), std::string::npos) << text;

  for (const char* p : {"Kx", "Ky", "wgx", "wkvy"}) {
    // The walk's line scales with the walk (the budget is linear in q^2): the emulator's sigma is
    // the simulator's with its drift line rescaled by value / walk, and so within a few % of it.
    const double us = Sigma(s, p), ds = DriftLine(s, p), ut = Sigma(t, p);
    const double expected =
        std::sqrt(us * us - ds * ds + ds * ds * (value / walk) * (value / walk));
    EXPECT_NEAR(ut / expected, 1.0, 0.02) << p;
    EXPECT_NEAR(ut / us, 1.0, 0.08) << p << ": " << ut << " against " << us;
    EXPECT_NEAR(DriftLine(t, p) / ds, value / walk, 0.03) << p;
  }

  // The certificate says it too.
  const auto report = RunDtgcal(
      {"report", dir.File("tcp.db"), "--session", "tcp", "--out", dir.File("cert"), "--no-pdf"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const nlohmann::json c = nlohmann::json::parse(ReadFile(dir.File("cert/certificate.json")));
  EXPECT_EQ(c["drift_walk"]["source"], "estimated");
  EXPECT_DOUBLE_EQ(c["drift_walk"]["value_deg_h_rth"].get<double>(), value);
  const std::string html = ReadFile(dir.File("cert/certificate.html"));
  EXPECT_NE(html.find("Drift random walk (the budget's drift line): "), std::string::npos);
  EXPECT_NE(html.find("estimated from the session&#39;s samples"), std::string::npos);
}

// The seed's plan with the shipped gyro (0.01 deg/h/rt(h)) cannot tell the walk from none: the
// result says so, with the bound the data leave, instead of a silent 0; the sigmas then lack
// only the walk's small line, as on the simulator.
TEST(DriftWalkCli, TheSeedPlanSaysItShowsNoWalk) {
  ScratchDir dir;
  ChildProcess emulator({"emulator", "--tcp", "127.0.0.1:0", "--seed", "7"});
  const std::string tcp = "tcp:" + StartEmulator(emulator);
  std::string text;
  const nlohmann::json t = Certify(dir, tcp, {}, "tcp", &text);
  const nlohmann::json s = Certify(dir, "sim", {"--seed", "7"}, "sim");
  const nlohmann::json& w = t["noise"]["drift_walk"];
  EXPECT_EQ(w["source"], "none") << w.dump();
  EXPECT_EQ(w["value_deg_h_rth"].get<double>(), 0.0);
  EXPECT_GE(w["estimate"]["upper95_deg_h_rth"].get<double>(), 0.01);  // the truth not excluded
  EXPECT_GE(w["estimate"]["p_value"].get<double>(), 0.05);
  EXPECT_NE(w["note"].get<std::string>().find("the data show no walk"), std::string::npos);
  EXPECT_NE(text.find("drift walk: none"), std::string::npos) << text;
  EXPECT_EQ(s["noise"]["drift_walk"]["source"], "gyro description");
  const double us = Sigma(s, "Kx"), ds = DriftLine(s, "Kx");
  EXPECT_NEAR(Sigma(t, "Kx"), std::sqrt(us * us - ds * ds), 1e-3 * us);
  EXPECT_NEAR(Sigma(t, "Kx") / us, 1.0, 0.03);
}

}  // namespace
}  // namespace dtg

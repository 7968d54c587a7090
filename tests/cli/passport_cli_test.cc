// The stand passport lifecycle through the built dtgcal (issue 12): a simulated stand with
// arcminute errors is calibrated with one gyro at four base azimuths by `passport estimate`; the
// file it writes is read back by solve, carries its covariance into a second gyro's sigmas, and
// a passport that lacks a position is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "support/test_support.h"
#include "support/tilted_plan.h"

namespace dtg::test {
namespace {

std::string Data() { return std::string(DTG_SOURCE_DIR) + "/data/"; }

const char* const kLabels[] = {"1A", "1B", "1C", "1D", "2A", "2B", "2C", "2D"};

// The stand's truth: every angle of every position 2 arcmin (1-sigma) off.
nlohmann::json TruthStand(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> arcmin2(0.0, 2.0 / 60.0);
  nlohmann::json j = {{"format", "dtg-stand-passport/1"}, {"stand", "truth"}};
  for (const char* l : kLabels)
    j["positions"][l] = {
        {"alpha_deg", arcmin2(rng)}, {"beta_deg", arcmin2(rng)}, {"gamma_deg", arcmin2(rng)}};
  return j;
}

std::string Simulate(const ScratchDir& dir, const std::string& plan, const std::string& stand,
                     int seed, const std::string& name) {
  const std::string csv = dir.File(name);
  const CommandResult r = RunDtgcal({"simulate", "--plan", Data() + "plans/" + plan, "--gyro",
                                     Data() + "gyros/table2.yaml", "--passport", stand, "--lat",
                                     "55.75", "--seed", std::to_string(seed), "--csv", csv});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return csv;
}

TEST(PassportCli, EstimateWritesAPassportThatSolveReadsWithItsCovariance) {
  ScratchDir dir;
  const nlohmann::json truth = TruthStand(5);
  dir.Write("truth.json", truth.dump());
  const std::string g1 = Simulate(dir, "four-azimuths.yaml", dir.File("truth.json"), 3, "g1.csv");
  const std::string p = dir.File("p.json");
  const CommandResult e = RunDtgcal({"passport", "estimate", g1, "--lat", "55.75",
                                     "--level-prior-arcsec", "900", "--stand", "SN-7", "--out", p});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("stand passport of 'SN-7' (model free)"), std::string::npos) << e.out;
  const nlohmann::json pj = nlohmann::json::parse(ReadFile(p));
  EXPECT_EQ(pj["format"], "dtg-stand-passport/1");
  EXPECT_EQ(pj["model"], "free");
  ASSERT_EQ(pj["covariance"]["parameters"].size(), 24u);
  ASSERT_EQ(pj["covariance"]["matrix"].size(), 24u);
  EXPECT_EQ(pj["estimation"]["sources"][0], g1);
  EXPECT_GT(pj["estimation"]["p_value"].get<double>(), 1e-3);
  // The angles come back within their sigmas, in the gauge mean gamma = 0.
  double mean_gamma = 0.0;
  for (const char* l : kLabels) mean_gamma += truth["positions"][l]["gamma_deg"].get<double>() / 8;
  double z2 = 0.0;
  int n = 0;
  for (const char* l : kLabels)
    for (const char* a : {"alpha", "beta", "gamma"}) {
      const double t = truth["positions"][l][std::string(a) + "_deg"].get<double>() -
                       (std::string(a) == "gamma" ? mean_gamma : 0.0);
      const double v = pj["positions"][l][std::string(a) + "_deg"].get<double>();
      const double s = pj["positions"][l]["sigma_" + std::string(a) + "_deg"].get<double>();
      EXPECT_LT(std::fabs(v - t), 4.0 * s) << l << " " << a;
      z2 += (v - t) * (v - t) / (s * s);
      ++n;
    }
  EXPECT_LT(z2 / n, 3.0);
  // The covariance's diagonal is the sigmas'.
  const double s1a = pj["positions"]["1A"]["sigma_alpha_deg"].get<double>();
  EXPECT_NEAR(pj["covariance"]["matrix"][0][0].get<double>(), s1a * s1a, 1e-12 * s1a * s1a);

  // A second gyro on the seed's plan, the passport held: the stand's share is in its sigmas.
  const std::string g2 = Simulate(dir, "eight-position.yaml", dir.File("truth.json"), 9, "g2.csv");
  const CommandResult s =
      RunDtgcal({"solve", g2, "--lat", "55.75", "--passport", p, "--json", dir.File("r.json")});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("stand "), std::string::npos) << s.out;
  const nlohmann::json r = nlohmann::json::parse(ReadFile(dir.File("r.json")));
  const nlohmann::json& kx = r["gyros"][0]["parameters"]["Kx"];
  ASSERT_TRUE(kx.contains("budget")) << kx.dump();
  EXPECT_GT(kx["budget"]["stand"].get<double>(), 0.0);
  EXPECT_NEAR(
      kx["sigma"].get<double>(),
      std::hypot(kx["budget"]["measurement"].get<double>(), kx["budget"]["stand"].get<double>()),
      1e-12);
  EXPECT_EQ(r["noise"]["stand"]["covariance"], "full");

  // The estimated passport also works as priors of a joint fit (its sigmas), and with plan.
  const CommandResult j = RunDtgcal(
      {"solve", g2, "--lat", "55.75", "--method", "joint", "--estimate-passport", "--passport", p});
  EXPECT_EQ(j.exit_code, 0) << j.err;
  const CommandResult pl =
      RunDtgcal({"plan", Data() + "plans/eight-position.yaml", "--lat", "55.75", "--passport", p});
  EXPECT_EQ(pl.exit_code, 0) << pl.err;
}

TEST(PassportCli, RefusalsNameWhatIsWrong) {
  ScratchDir dir;
  dir.Write("truth.json", TruthStand(6).dump());
  const std::string g1 = Simulate(dir, "eight-position.yaml", dir.File("truth.json"), 4, "g1.csv");
  // A passport lacking a position of the file: exit 2, the position named, no output.
  nlohmann::json seven = TruthStand(6);
  seven["positions"].erase("2C");
  dir.Write("seven.json", seven.dump());
  const CommandResult m = RunDtgcal({"solve", g1, "--lat", "55.75", "--passport",
                                     dir.File("seven.json"), "--json", dir.File("r.json")});
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_NE(m.err.find("position '2C'"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("[passport.missing-position]"), std::string::npos) << m.err;
  EXPECT_FALSE(FileExists(dir.File("r.json")));
  // The output may not be an input.
  const CommandResult clash = RunDtgcal(
      {"passport", "estimate", g1, "--lat", "55.75", "--level-prior-arcsec", "900", "--out", g1});
  EXPECT_EQ(clash.exit_code, 2) << clash.err;
  EXPECT_NE(ReadFile(g1).find("dtg-measurements/1"), std::string::npos);
  // A model there is not; files without a site; a bad prior.
  const CommandResult kin = RunDtgcal({"passport", "estimate", g1, "--lat", "55.75", "--model",
                                       "physical", "--out", dir.File("k.json")});
  EXPECT_EQ(kin.exit_code, 2);
  EXPECT_NE(kin.err.find("[request.model]"), std::string::npos) << kin.err;
  const CommandResult site = RunDtgcal({"passport", "estimate", g1, "--out", dir.File("k.json")});
  EXPECT_EQ(site.exit_code, 2);
  EXPECT_NE(site.err.find("[request.site]"), std::string::npos) << site.err;
  const CommandResult prior =
      RunDtgcal({"passport", "estimate", g1, "--lat", "55.75", "--level-prior-arcsec", "-3",
                 "--out", dir.File("k.json")});
  EXPECT_EQ(prior.exit_code, 2);
  EXPECT_FALSE(FileExists(dir.File("k.json")));
  // One azimuth without priors determines no stand: exit 3, no output, and the way out named is
  // this command's own (priors or the kinematic model), not solve's --allow-unobservable.
  const CommandResult free =
      RunDtgcal({"passport", "estimate", g1, "--lat", "55.75", "--out", dir.File("k.json")});
  EXPECT_EQ(free.exit_code, 3) << free.err;
  EXPECT_NE(free.err.find("--level-prior-arcsec"), std::string::npos) << free.err;
  EXPECT_EQ(free.err.find("--allow-unobservable"), std::string::npos) << free.err;
  EXPECT_FALSE(FileExists(dir.File("k.json")));
  // A covariance that is not symmetric is refused when read.
  nlohmann::json bad = nlohmann::json::parse(R"({"format": "dtg-stand-passport/1",
      "positions": {"1A": {"alpha_deg": 0, "beta_deg": 0, "gamma_deg": 0}},
      "covariance": {"parameters": ["1A.alpha_deg", "1A.beta_deg", "1A.gamma_deg"],
                     "unit": "deg^2", "matrix": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}})");
  dir.Write("bad.json", bad.dump());
  const CommandResult b =
      RunDtgcal({"solve", g1, "--lat", "55.75", "--passport", dir.File("bad.json")});
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("not symmetric"), std::string::npos) << b.err;
}

// The archive keeps the stand's passports (issue 12, item 3): estimated from archive sessions and
// stored as versions; certify on that stand applies the current one and records it; history and
// passport list show it; more sessions make a new version.
TEST(PassportCli, ArchiveKeepsVersionsAndCertifyAppliesTheCurrentOne) {
  ScratchDir dir;
  dir.Write("truth.json", TruthStand(8).dump());
  const std::string db = dir.File("a.db");
  auto certify = [&](const std::string& session, const std::string& plan,
                     std::vector<std::string> extra) {
    std::vector<std::string> args = {"certify",
                                     "--seed",
                                     "1",
                                     "--backend",
                                     "sim",
                                     "--sim-model",
                                     "first-order",
                                     "--plan",
                                     Data() + "plans/" + plan,
                                     "--stand-passport",
                                     dir.File("truth.json"),
                                     "--archive",
                                     db,
                                     "--session",
                                     session,
                                     "--json",
                                     dir.File(session + ".json")};
    args.insert(args.end(), extra.begin(), extra.end());
    const CommandResult r = RunDtgcal(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(ReadFile(dir.File(session + ".json")));
  };
  const nlohmann::json first = certify("cal1", "four-azimuths.yaml", {});
  EXPECT_FALSE(first["fit"].contains("passport"));  // the archive had none: the ideal stand
  const CommandResult none = RunDtgcal({"passport", "list", db});
  EXPECT_EQ(none.exit_code, 0) << none.err;
  EXPECT_NE(none.out.find("no stand passports"), std::string::npos) << none.out;
  const CommandResult e = RunDtgcal({"passport", "estimate", "--archive", db, "--session", "cal1",
                                     "--level-prior-arcsec", "900", "--store"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("stored as version 1 of stand"), std::string::npos) << e.out;
  const nlohmann::json second = certify("g2", "eight-position.yaml", {});
  ASSERT_TRUE(second["fit"].contains("passport")) << second["fit"].dump();
  EXPECT_EQ(second["fit"]["passport"]["version"], 1);
  EXPECT_TRUE(second["gyros"][0]["parameters"]["Kx"].contains("budget"));
  const std::string serial = second["gyros"][0]["id"].get<std::string>();
  const CommandResult h = RunDtgcal({"history", db, "--gyro", serial});
  EXPECT_EQ(h.exit_code, 0) << h.err;
  EXPECT_NE(h.out.find(" v1"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("ideal"), std::string::npos) << h.out;  // cal1's result
  // Re-estimated from both sessions: version 2, listed with its sources.
  ASSERT_EQ(
      RunDtgcal({"passport", "estimate", "--archive", db, "--session", "cal1", "--session", "g2",
                 "--level-prior-arcsec", "900", "--store", "--out", dir.File("v2.json")})
          .exit_code,
      0);
  const CommandResult l = RunDtgcal({"passport", "list", db});
  EXPECT_NE(l.out.find("cal1, " + db + ":g2"), std::string::npos) << l.out;
  EXPECT_NE(l.out.find("       2 "), std::string::npos) << l.out;
  EXPECT_EQ(certify("g3", "eight-position.yaml", {})["fit"]["passport"]["version"], 2);
  EXPECT_FALSE(certify("g4", "eight-position.yaml", {"--ideal-stand"})["fit"].contains("passport"));
  // solve --archive applies the current passport too (the session's site), and records it; the
  // same numbers as certify's stored result for that session and passport.
  const CommandResult sa =
      RunDtgcal({"solve", "--archive", db, "--session", "g3", "--json", dir.File("s3.json")});
  ASSERT_EQ(sa.exit_code, 0) << sa.err;
  EXPECT_NE(sa.err.find("passport version 2"), std::string::npos) << sa.err;
  const nlohmann::json s3 = nlohmann::json::parse(ReadFile(dir.File("s3.json")));
  EXPECT_EQ(s3["fit"]["passport"]["version"], 2);
  const nlohmann::json g3 = nlohmann::json::parse(ReadFile(dir.File("g3.json")));
  EXPECT_NEAR(s3["gyros"][0]["parameters"]["Kx"]["value"].get<double>(),
              g3["gyros"][0]["parameters"]["Kx"]["value"].get<double>(), 1e-9);
  const CommandResult si = RunDtgcal({"solve", "--archive", db, "--session", "g3", "--ideal-stand",
                                      "--json", dir.File("si.json")});
  ASSERT_EQ(si.exit_code, 0) << si.err;
  EXPECT_FALSE(nlohmann::json::parse(ReadFile(dir.File("si.json")))["fit"].contains("passport"));
  const CommandResult nos = RunDtgcal({"solve", "--archive", db, "--session", "nope"});
  EXPECT_EQ(nos.exit_code, 2);
  EXPECT_NE(nos.err.find("[archive.no-session]"), std::string::npos) << nos.err;
  const CommandResult nosession = RunDtgcal({"solve", "--archive", db});
  EXPECT_EQ(nosession.exit_code, 2);
  EXPECT_NE(nosession.err.find("--session"), std::string::npos) << nosession.err;
  // --store needs the archive.
  const CommandResult bad =
      RunDtgcal({"passport", "estimate", dir.File("x.csv"), "--lat", "55", "--store"});
  EXPECT_EQ(bad.exit_code, 2);
}

// Several files in one joint fit: starts named FILE/START, one shared passport.
TEST(PassportCli, SolveTakesSeveralFiles) {
  ScratchDir dir;
  dir.Write("truth.json", TruthStand(7).dump());
  const std::string a = Simulate(dir, "eight-position.yaml", dir.File("truth.json"), 1, "a.csv");
  const std::string b = Simulate(dir, "eight-position.yaml", dir.File("truth.json"), 2, "b.csv");
  const CommandResult two = RunDtgcal(
      {"solve", a, b, "--lat", "55.75", "--method", "joint", "--json", dir.File("r.json")});
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const nlohmann::json r = nlohmann::json::parse(ReadFile(dir.File("r.json")));
  EXPECT_TRUE(r["gyros"][0]["drift"].contains("a/s1")) << r["gyros"][0]["drift"].dump();
  EXPECT_TRUE(r["gyros"][0]["drift"].contains("b/s2"));
  EXPECT_EQ(r["fit"]["dof"], 2 * 2 * 8 - (8 + 2 * 4));
  const CommandResult analytic = RunDtgcal({"solve", a, b, "--lat", "55.75"});
  EXPECT_EQ(analytic.exit_code, 2);
  EXPECT_NE(analytic.err.find("--method joint"), std::string::npos) << analytic.err;
}

TEST(PassportCli, KinematicPassportServesAFrameStopNoSessionVisited) {
  ScratchDir dir;
  const std::string stand = Data() + "examples/kinematic-stand.yaml";
  const std::string truth = dir.File("truth.json");
  const CommandResult sim =
      RunDtgcal({"simulate", "--plan", Data() + "plans/four-azimuths.yaml", "--gyro",
                 Data() + "gyros/table2.yaml", "--passport", stand, "--lat", "55.75", "--seed",
                 "21", "--csv", dir.File("g1.csv"), "--truth-json", truth});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  // The truth JSON carries the stand's sources (the example file's, arcsec).
  const nlohmann::json tj = nlohmann::json::parse(ReadFile(truth));
  EXPECT_EQ(tj["passport"]["model"], "kinematic");
  EXPECT_DOUBLE_EQ(
      tj["passport"]["kinematic"]["physical"]["frame_index_arcsec"]["90"].get<double>(), -80.0);
  const std::string p = dir.File("k.json");
  const CommandResult e =
      RunDtgcal({"passport", "estimate", dir.File("g1.csv"), "--lat", "55.75", "--model",
                 "kinematic", "--level-prior-arcsec", "900", "--out", p});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("kinematic model"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("platform_nonorthogonality"), std::string::npos) << e.out;
  const nlohmann::json pj = nlohmann::json::parse(ReadFile(p));
  EXPECT_EQ(pj["model"], "kinematic");
  // The example's non-orthogonality (-70 arcsec) comes back within its sigma.
  const nlohmann::json& qy = pj["kinematic"]["parameters"][2];
  EXPECT_EQ(qy["name"], "platform_nonorthogonality");
  EXPECT_LT(std::fabs(qy["value_arcsec"].get<double>() + 70.0),
            4.0 * qy["sigma_arcsec"].get<double>())
      << qy.dump();

  // A second gyro on a plan with 45-degree frame positions: the kinematic passport predicts them.
  dir.Write("tilted.yaml", test::kTiltedPlanYaml);
  const CommandResult sim2 = RunDtgcal({"simulate", "--plan", dir.File("tilted.yaml"), "--gyro",
                                        Data() + "gyros/table2.yaml", "--passport", stand, "--lat",
                                        "55.75", "--seed", "22", "--csv", dir.File("g2.csv")});
  ASSERT_EQ(sim2.exit_code, 0) << sim2.err;
  const CommandResult s =
      RunDtgcal({"solve", dir.File("g2.csv"), "--lat", "55.75", "--method", "joint", "--fit-wh",
                 "--passport", p, "--json", dir.File("r.json")});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json r = nlohmann::json::parse(ReadFile(dir.File("r.json")));
  const nlohmann::json& kx = r["gyros"][0]["parameters"]["Kx"];
  EXPECT_LT(std::fabs(kx["value"].get<double>() - 74.932), 4.0 * kx["sigma"].get<double>());
  EXPECT_GT(kx["budget"]["stand"].get<double>(), 0.0);
  // The free passport of the same sessions does not describe those positions: exit 2.
  const CommandResult f =
      RunDtgcal({"passport", "estimate", dir.File("g1.csv"), "--lat", "55.75",
                 "--level-prior-arcsec", "900", "--out", dir.File("free.json")});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const CommandResult fs = RunDtgcal(
      {"solve", dir.File("g2.csv"), "--lat", "55.75", "--passport", dir.File("free.json")});
  EXPECT_EQ(fs.exit_code, 2);
  EXPECT_NE(fs.err.find("[passport.missing-position]"), std::string::npos) << fs.err;
  // Bad input: an option for the other model; a stand truth with a stop that is not one.
  const CommandResult u =
      RunDtgcal({"passport", "estimate", dir.File("g1.csv"), "--lat", "55.75",
                 "--unvisited-index-sigma-arcsec", "30", "--out", dir.File("x.json")});
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_NE(u.err.find("[request.model]"), std::string::npos) << u.err;
  dir.Write("bad.yaml", "format: dtg-stand-kinematic/1\nframe_index_arcsec: {30: 5}\n");
  const CommandResult b =
      RunDtgcal({"simulate", "--plan", Data() + "plans/eight-position.yaml", "--gyro",
                 Data() + "gyros/table2.yaml", "--passport", dir.File("bad.yaml"), "--lat", "55.75",
                 "--csv", dir.File("b.csv")});
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("bad.yaml:2"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("[passport.stop]"), std::string::npos) << b.err;
  EXPECT_FALSE(FileExists(dir.File("b.csv")));
  EXPECT_FALSE(FileExists(dir.File("x.json")));
}

}  // namespace
}  // namespace dtg::test

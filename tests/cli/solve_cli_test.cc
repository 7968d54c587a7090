// dtgcal solve as a user runs it: the shipped examples (made by an independent numpy model,
// scripts/make_examples.py) solve to the Table 2 gyro; every malformed input is refused with
// exit 2, a message naming file:line:column, and no output file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dtg/estimators/seed/eight_position.h"
#include "dtg/estimators/seed/seed_solvers.h"
#include "dtg/study/worst_pattern.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

const std::string kExamples = std::string(DTG_SOURCE_DIR) + "/data/examples/";

const char* const kHeader = "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA\n";

// The eight rows of table2-ideal.csv without its sigma columns, as a template for bad files.
std::string GoodBody() {
  return "s1,1A,0,0,0.012171818141753128,0.12579315779104833\n"
         "s1,1B,0,90,0.12737840608673603,0.014292830059520853\n"
         "s1,1C,0,180,0.016729167990799466,-0.10156459113620805\n"
         "s1,1D,0,270,-0.098477419954183465,0.0099357365953194124\n"
         "s2,2A,90,0,0.015440083454348805,0.15116089653710726\n"
         "s2,2B,90,90,0.15308690212687467,0.011107819920929012\n"
         "s2,2C,90,180,0.013575161967788589,-0.12730628266999564\n"
         "s2,2D,90,270,-0.12407165670473728,0.012746793946182616\n";
}

void ExpectTable2(const nlohmann::json& j, double tol) {
  const nlohmann::json truth = nlohmann::json::parse(ReadFile(kExamples + "table2-truth.json"));
  for (const char* name : {"Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy"})
    EXPECT_NEAR(j["gyros"][0]["parameters"][name]["value"].get<double>(),
                truth["gyro"][name].get<double>(), tol)
        << name;
  for (const char* start : {"s1", "s2"})
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(j["gyros"][0]["drift"][start][c ? "w0y" : "w0x"]["value"].get<double>(),
                  truth["w0_deg_h"][start][c].get<double>(), tol);
}

TEST(SolveCli, ExamplesSolveToTable2ByBothMethods) {
  ScratchDir dir;
  for (const char* method : {"analytic", "iterative"}) {
    const std::string out = dir.File(std::string(method) + ".json");
    const CommandResult r = RunDtgcal({"solve", kExamples + "table2-ideal.csv", "--lat", "55.75",
                                       "--method", method, "--json", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("Kx"), std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(ReadFile(out));
    EXPECT_EQ(j["format"], "dtg-calibration/1");
    EXPECT_EQ(j["method"], method);
    EXPECT_EQ(j["fit"]["dof"], 4);
    EXPECT_EQ(j["observability"]["rank"], 12);
    EXPECT_TRUE(j["observability"]["unobservable"].empty());
    EXPECT_EQ(j["gyros"][0]["parameters"]["Kx"]["unit"], "deg/h/mA");
    EXPECT_EQ(j["gyros"][0]["parameters"]["wh"]["fitted"], false);
    EXPECT_TRUE(j["gyros"][0]["parameters"]["wh"]["sigma"].is_null());
    ExpectTable2(j, 1e-9);
  }
}

TEST(SolveCli, DmsLatitudeEqualsDecimal) {
  const CommandResult dec = RunDtgcal({"solve", kExamples + "table2-ideal.csv", "--lat", "55.75"});
  const CommandResult dms =
      RunDtgcal({"solve", kExamples + "table2-ideal.csv", "--lat", "55d45'N"});
  ASSERT_EQ(dms.exit_code, 0) << dms.err;
  EXPECT_EQ(dec.out, dms.out);
}

TEST(SolveCli, TurnedBaseBiasedWithoutPassportExactWithIt) {
  ScratchDir dir;
  const CommandResult plain = RunDtgcal({"solve", kExamples + "table2-turned-base.csv", "--lat",
                                         "55.75", "--json", dir.File("plain.json")});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const nlohmann::json p = nlohmann::json::parse(ReadFile(dir.File("plain.json")));
  EXPECT_GT(std::fabs(p["gyros"][0]["parameters"]["Kx"]["value"].get<double>() - 74.932), 0.3);
  const CommandResult fixed =
      RunDtgcal({"solve", kExamples + "table2-turned-base.csv", "--lat", "55.75", "--passport",
                 kExamples + "table3-passport.json", "--json", dir.File("fixed.json")});
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  ExpectTable2(nlohmann::json::parse(ReadFile(dir.File("fixed.json"))), 1e-9);
}

TEST(SolveCli, SiteFile) {
  ScratchDir dir;
  dir.Write("site.yaml", "latitude_deg: 55d45'N\nheight_m: 150\n");
  const CommandResult r = RunDtgcal({"solve", kExamples + "table2-ideal.csv", "--site",
                                     dir.File("site.yaml"), "--json", dir.File("r.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("r.json")));
  EXPECT_NEAR(j["site"]["g_mps2"].get<double>(), 9.815246, 1e-6);  // docs/physics.md section 14
  ExpectTable2(j, 1e-9);
}

struct BadCase {
  const char* name;
  std::string contents;
  std::string expect_in_message;  // e.g. "bad.csv:3:9"
  int exit_code = 2;
};

std::vector<BadCase> BadCsvCases() {
  const std::string body = GoodBody();
  std::string ragged = std::string(kHeader) + body;
  ragged.replace(ragged.find("s1,1B,0,90,"), 11, "s1,1B,0,90,7,");
  std::string nonnum = std::string(kHeader) + body;
  nonnum.replace(nonnum.find("0.12737840608673603"), 19, "0.127x");
  std::string nan = std::string(kHeader) + body;
  nan.replace(nan.find("0.12737840608673603"), 19, "nan");
  std::string inf = std::string(kHeader) + body;
  inf.replace(inf.find("0.12737840608673603"), 19, "inf");
  std::string range = std::string(kHeader) + body;
  range.replace(range.find("s1,1B,0,90,"), 11, "s1,1B,0,900,");
  std::string dup_label = std::string(kHeader) + body;
  dup_label.replace(dup_label.find("s1,1B,0,90,"), 11, "s1,1A,0,90,");
  std::string empty_field = std::string(kHeader) + body;
  empty_field.replace(empty_field.find("s1,1B,"), 6, "s1,,");
  std::string garbage =
      "\x7f"
      "ELF\x02\x01\x01\x00\x00\x00garbage";
  garbage[6] = '\0';
  return {
      {"empty", "", "bad.csv: empty"},
      {"only_comments", "# nothing\n#\n", "bad.csv: no header"},
      {"header_only", kHeader, "bad.csv: header but no measurement rows"},
      {"missing_column", "start,position,theta_deg,Jx_mA,Jy_mA\ns1,1A,0,1,2\n",
       "bad.csv:1:1: required column 'phi_deg'"},
      {"duplicate_column", "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA,Jx_mA\n",
       "bad.csv:1:46: column 'Jx_mA' appears twice"},
      {"ragged", ragged, "bad.csv:3:"},
      {"not_a_number", nonnum, "bad.csv:3:12: Jx_mA = '0.127x'"},
      {"nan", nan, "bad.csv:3:12"},
      {"inf", inf, "bad.csv:3:12"},
      {"angle_out_of_range", range, "bad.csv:3:9: phi_deg = 900"},
      {"label_two_angles", dup_label, "bad.csv:3: position '1A'"},
      {"empty_field", empty_field, "bad.csv:3:4: empty position"},
      {"binary", garbage, "bad.csv:1:7: NUL byte"},  // the reader stops at the first NUL
      {"one_sigma_column",
       "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA,sigma_Jx_mA\ns1,1A,0,0,1,2,0.1\n",
       "bad.csv:1:1: give both sigma_Jx_mA and sigma_Jy_mA"},
      {"negative_sigma",
       "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA,sigma_Jx_mA,sigma_Jy_mA\n"
       "s1,1A,0,0,1,2,-0.1,0.1\n",
       "bad.csv:2:15: sigma must be positive"},
      {"unterminated_quote", std::string(kHeader) + "\"s1,1A,0,0,1,2\n",
       "bad.csv:2:1: unterminated"},
  };
}

TEST(SolveCli, MalformedMeasurementsRefusedWithLocationAndNoOutput) {
  for (const BadCase& c : BadCsvCases()) {
    ScratchDir dir;
    dir.Write("bad.csv", c.contents);
    const std::string csv = dir.File("bad.csv");
    const CommandResult r =
        RunDtgcal({"solve", csv, "--lat", "55.75", "--json", dir.File("out.json")});
    EXPECT_EQ(r.exit_code, c.exit_code) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(csv.substr(0, csv.size() - 7) + c.expect_in_message), std::string::npos)
        << c.name << ": " << r.err;
    EXPECT_EQ(dir.Files(), std::vector<std::string>{"bad.csv"}) << c.name << ": output written";
    EXPECT_TRUE(r.out.empty()) << c.name << ": " << r.out;
  }
}

TEST(SolveCli, MalformedPassportRefused) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"format\": \"dtg-stand-passport/1\",\n \"positions\": {\"1A\": {\"alpha_deg\": }}}",
       "p.json:2:36: invalid JSON"},
      // Another format: named as what the file says it is, and what --passport takes.
      {"{\"format\": \"other/1\", \"positions\": {}}",
       "p.json: this is a file of format 'other/1'; --passport takes dtg-stand-passport/1 or "
       "dtg-stand-kinematic/1"},
      {"{\"positions\": {}}", "\"format\" must be"},
      {"{\"format\": \"dtg-stand-passport/1\", \"positions\": {\"1A\": {\"alpha_deg\": 0, "
       "\"beta_deg\": 0}}}",
       "/positions/1A: 'gamma_deg' is required"},
      {"{\"format\": \"dtg-stand-passport/1\", \"positions\": {\"1A\": {\"alpha_deg\": \"x\", "
       "\"beta_deg\": 0, \"gamma_deg\": 0}}}",
       "/positions/1A/alpha_deg: expected a number"},
      {"{\"format\": \"dtg-stand-passport/1\", \"positions\": {\"1A\": {\"alpha_deg\": 45, "
       "\"beta_deg\": 0, \"gamma_deg\": 0}}}",
       "beyond +-30 deg"},
      {"", "p.json: empty file"},
  };
  for (const auto& [text, expect] : cases) {
    ScratchDir dir;
    dir.Write("p.json", text);
    const CommandResult r =
        RunDtgcal({"solve", kExamples + "table2-ideal.csv", "--lat", "55.75", "--passport",
                   dir.File("p.json"), "--json", dir.File("out.json")});
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_FALSE(FileExists(dir.File("out.json")));
  }
}

TEST(SolveCli, BadOptionsAreUsageErrors) {
  const std::string csv = kExamples + "table2-ideal.csv";
  const std::vector<std::vector<std::string>> cases = {
      {"solve", csv},                    // no site
      {"solve", csv, "--lat", "95"},     // out of range
      {"solve", csv, "--lat", "abc"},    // not a latitude
      {"solve", csv, "--lat", "37d E"},  // a longitude
      {"solve", csv, "--lat", "55", "--method", "magic"},
      {"solve", csv, "--lat", "55", "--site", "x.yaml"},  // both
      {"solve", "/nonexistent/m.csv", "--lat", "55"},
      {"solve", csv, "--lat", "55", "--json", "/nonexistent/dir/out.json"},
      {"solve", csv, "--lat", "55", "--method", "iterative", "--tolerance", "2"},
      {"frobnicate"},
      {},
  };
  for (const auto& args : cases) {
    const CommandResult r = RunDtgcal(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.exit_code, 2) << joined << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << joined;
  }
}

TEST(SolveCli, MissingPositionIsExitThreeNamingIt) {
  ScratchDir dir;
  std::string body = GoodBody();
  body.erase(body.find("s2,2C"), body.find("s2,2D") - body.find("s2,2C"));
  dir.Write("m.csv", std::string(kHeader) + body);
  const CommandResult r =
      RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--json", dir.File("out.json")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("2A"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(dir.File("out.json")));
}

// The sign pattern of +-eps on the 24 angles that maximises the iteration's spectral radius
// (docs/physics.md section 10), as a passport.
StandPassport WorstPattern(double eps_deg, const Site& site) {
  std::vector<study::LabelledPosition> positions;
  for (const auto& p : EightPositionPlan())
    positions.push_back({p.label, p.start, p.theta_deg, p.phi_deg});
  StandPassport passport;
  for (const auto& [label, s] : study::WorstSignPattern(positions, Table2Gyro(), site))
    for (int k = 0; k < 3; ++k)
      passport.positions[label].angles_rad[k] = s[k] * eps_deg * kDegToRad;
  return passport;
}

TEST(SolveCli, DivergentIterationIsExitThreeWithSpectralRadius) {
  // Currents from a stand misaligned by the worst sign pattern at 12 deg (rho > 1), with that
  // passport given: the analytic solution is exact, the iterative one must refuse.
  ScratchDir dir;
  const Site site = MakeSite(55.75, 0.0);
  const StandPassport passport = WorstPattern(12.0, site);
  const MeasurementSet set =
      SyntheticMeasurements(EightPositionPlan(), Table2Gyro(), {}, passport, site);
  const EightPositionProblem problem = BuildEightPositionProblem(set, "gyro", passport, site);
  ASSERT_GT(IterationSpectralRadius(problem), 1.0);
  WriteMeasurementsCsv(dir.File("m.csv"), set);
  WritePassportJson(dir.File("p.json"), passport);
  const CommandResult a = RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--passport",
                                     dir.File("p.json"), "--json", dir.File("a.json")});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NEAR(
      nlohmann::json::parse(ReadFile(dir.File("a.json")))["gyros"][0]["parameters"]["Kx"]["value"]
          .get<double>(),
      74.932, 1e-8);
  const CommandResult r =
      RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--passport", dir.File("p.json"),
                 "--method", "iterative", "--json", dir.File("out.json")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("spectral radius"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(FileExists(dir.File("out.json")));
}

TEST(Help, EveryOptionStatesItsUnit) {
  const CommandResult r = RunDtgcal({"solve", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--lat", "deg", "--height", " m", "--passport", "deg/h/mA", "--json"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

// main() builds only the named subcommand; the top-level help and a mistyped name must still see
// every one of them (docs/formats.md: every subcommand documented; bad usage is exit 2).
TEST(Help, TopLevelListsEverySubcommandAndATypoIsUsageError) {
  const CommandResult help = RunDtgcal({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* c :
       {"allan", "apply", "certify", "coefficients", "emulator", "export", "history", "plan",
        "report", "run", "sessions", "simulate", "solve", "study"})
    EXPECT_NE(help.out.find(std::string("  ") + c + " "), std::string::npos) << c;
  const CommandResult typo = RunDtgcal({"sovle", "x.csv"});
  EXPECT_EQ(typo.exit_code, 2);
  const CommandResult sub = RunDtgcal({"export", "--help"});
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("--lock-repeatability-arcsec"), std::string::npos);
}

}  // namespace
}  // namespace dtg::test

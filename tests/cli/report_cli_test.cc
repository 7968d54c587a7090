// dtgcal report and certify --report, run as a user would, without Chromium (--no-pdf; the
// rendering in a browser and the PDF are report_render_test.py's): the certificate's content,
// its fingerprint of the exported measurements, the decision against a specification, the
// banner of an inconsistent result, and that a refused report writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dtg/hw/archive/archive.h"
#include "dtg/report/sha256.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

// One certified sim session "run1" (the first-order world: fast) in DIR/a.db.
std::string CertifiedArchive(const ScratchDir& dir) {
  const std::string db = dir.File("a.db");
  const CommandResult c = RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order",
                                     "--archive", db, "--session", "run1", "--seed", "3"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  return db;
}

TEST(ReportCli, CertificateShowsEveryParameterWithItsUAndInlineFigures) {
  ScratchDir dir;
  const std::string db = CertifiedArchive(dir);
  const CommandResult r =
      RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("cert"), "--no-pdf"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = ReadFile(dir.File("cert/certificate.html"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("cert/certificate.json")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("cert/certificate.pdf")));
  EXPECT_EQ(j["format"], "dtg-certificate/1");
  EXPECT_EQ(j["valid_calibration"], true);
  EXPECT_TRUE(j["banner"].is_null());
  EXPECT_EQ(j["coverage_factor"], 2.0);
  ASSERT_GE(j["parameters"].size(), 8u);
  for (const auto& p : j["parameters"]) {
    EXPECT_NE(html.find(p["value_text"].get<std::string>()), std::string::npos) << p;
    if (p["U_text"].is_string()) {
      EXPECT_NE(html.find(p["U_text"].get<std::string>()), std::string::npos) << p;
      // U = 2u to two significant digits: within 5 % of 2u.
      EXPECT_NEAR(p["U"].get<double>(), 2.0 * p["u"].get<double>(),
                  0.05 * 2.0 * p["u"].get<double>());
    }
    EXPECT_NE(html.find(p["ieee813"].get<std::string>()), std::string::npos) << p;
  }
  EXPECT_FALSE(j["drift"].empty());
  // Every parameter, gyro and turn-on drift, carries its IEEE Std 813 term, shown on the page.
  for (const auto* list : {&j["parameters"], &j["drift"]})
    for (const auto& p : *list) {
      EXPECT_FALSE(p["ieee813"].get<std::string>().empty()) << p;
      EXPECT_NE(html.find(p["ieee813"].get<std::string>()), std::string::npos) << p;
    }
  EXPECT_EQ(j["history"]["this_result"], j["result"]["id"]);
  EXPECT_EQ(j["history"]["results"].size(), 1u);
  EXPECT_FALSE(j["allan"].empty());
  // The noise table: per axis the pool of the session's series, in datasheet units (by hand:
  // deg/sqrt(h) = deg/h*s^0.5 / 60, deg/h/sqrt(h) = deg/h/s^0.5 * 60).
  ASSERT_EQ(j["allan_noise"].size(), 2u);
  for (const auto& pool : j["allan_noise"]) {
    EXPECT_EQ(pool["unit"], "deg/h");
    EXPECT_EQ(pool["series"].size() * 2, j["allan"].size());
    const auto& d = pool["datasheet"];
    EXPECT_NEAR(d["angle_random_walk_deg_rth"]["value"].get<double>(),
                pool["terms"]["angle_random_walk"]["value"].get<double>() / 60.0, 1e-15);
    EXPECT_NEAR(d["rate_random_walk_deg_h_rth"]["value"].get<double>(),
                pool["terms"]["rate_random_walk"]["value"].get<double>() * 60.0, 1e-12);
  }
  EXPECT_NE(html.find("id=\"noise\"", html.find("id=\"allan\"")), std::string::npos);
  EXPECT_NE(html.find("angle random walk, deg/&radic;h"), std::string::npos);
  EXPECT_EQ(j["residuals"].size(), j["measurements"]["rows"].get<std::size_t>());
  // Self-contained: the figures are inline <svg>, nothing is fetched.
  EXPECT_NE(html.find("<svg", html.find("id=\"residuals\"")), std::string::npos);
  EXPECT_NE(html.find("<svg", html.find("id=\"allan\"")), std::string::npos);
  // The gyro's history with this result marked, and its turn-on repeatability.
  EXPECT_NE(html.find("<svg", html.find("id=\"history\"")), std::string::npos);
  EXPECT_NE(html.find("id=\"repeatability\""), std::string::npos);
  EXPECT_NE(html.find("id=\"correlation\""), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  // The fingerprint is that of the file `export` writes.
  const CommandResult e =
      RunDtgcal({"export", db, "--session", "run1", "--csv", dir.File("m.csv")});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_EQ(j["measurements"]["sha256"], report::Sha256Hex(ReadFile(dir.File("m.csv"))));
  EXPECT_NE(html.find(j["measurements"]["sha256"].get<std::string>()), std::string::npos);
  EXPECT_NE(html.find(j["certificate_number"].get<std::string>()), std::string::npos);
  // A certificate is never overwritten.
  const CommandResult again =
      RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("cert"), "--no-pdf"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("[report.exists]"), std::string::npos) << again.err;
}

// The specification's limits placed about each value by its own U (from a first report), so the
// outcome of each rule is known by hand: Kx's tolerance 10 U about it (PASS), Ky 100 U away
// (FAIL), Kxy's upper limit U/2 above it (inside the tolerance, within w = U of the limit:
// CONDITIONAL PASS), Kyx's lower limit U/2 above it (outside by less than w: CONDITIONAL FAIL).
// Under the lab's simple acceptance (U ignored) Kxy passes and Kyx fails.
TEST(ReportCli, SpecificationDecidesUnderTheLabsDecisionRule) {
  ScratchDir dir;
  const std::string db = CertifiedArchive(dir);
  ASSERT_EQ(
      RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("a"), "--no-pdf"}).exit_code,
      0);
  const nlohmann::json a = nlohmann::json::parse(ReadFile(dir.File("a/certificate.json")));
  ASSERT_EQ(a["parameters"][0]["name"], "Kx");
  ASSERT_EQ(a["parameters"][3]["name"], "Kyx");
  auto value = [&](int k) { return a["parameters"][k]["value"].get<double>(); };
  auto U = [&](int k) { return a["parameters"][k]["U"].get<double>(); };
  auto entry = [](const char* name, double nominal, double tolerance) {
    return std::string("  ") + name + ": {nominal: " + std::to_string(nominal) +
           ", tolerance: " + std::to_string(tolerance) + "}\n";
  };
  dir.Write("spec.yaml", "format: dtg-gyro-spec/1\nname: test\nparameters:\n" +
                             entry("Kx", value(0), 10 * U(0)) +
                             entry("Ky", value(1) + 100 * U(1), U(1)) +
                             entry("Kxy", value(2) + 0.5 * U(2) - 1.0, 1.0) +
                             entry("Kyx", value(3) + 0.5 * U(3) + 1.0, 1.0));
  const CommandResult r = RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("b"),
                                     "--no-pdf", "--spec", dir.File("spec.yaml")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json b = nlohmann::json::parse(ReadFile(dir.File("b/certificate.json")));
  EXPECT_EQ(b["parameters"][0]["spec"]["decision"], "PASS");
  EXPECT_EQ(b["parameters"][1]["spec"]["decision"], "FAIL");
  EXPECT_EQ(b["parameters"][2]["spec"]["decision"], "CONDITIONAL PASS");
  EXPECT_EQ(b["parameters"][3]["spec"]["decision"], "CONDITIONAL FAIL");
  // The acceptance limits are the tolerance limits moved inwards by w = U.
  const auto& kx = b["parameters"][0];
  EXPECT_NEAR(kx["spec"]["acceptance_high"].get<double>(),
              kx["spec"]["high"].get<double>() - kx["U"].get<double>(), 1e-12);
  EXPECT_EQ(b["specification"]["decision"], "FAIL");
  EXPECT_EQ(b["specification"]["rule"]["kind"], "guarded-acceptance");
  EXPECT_NEAR(b["specification"]["rule"]["false_acceptance_probability"].get<double>(), 0.0227501,
              1e-7);  // Phi(-2): w / u = 2
  EXPECT_NE(r.out.find("specification: FAIL"), std::string::npos) << r.out;
  const std::string html = ReadFile(dir.File("b/certificate.html"));
  EXPECT_NE(html.find("ILAC-G8:09/2019 4.2.3"), std::string::npos);
  EXPECT_NE(html.find("CONDITIONAL PASS"), std::string::npos);

  // The lab states simple acceptance: the value against the tolerance limits alone.
  std::string lab = ReadFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml");
  lab = lab.substr(0, lab.find("decision_rule:")) + "decision_rule: {rule: simple-acceptance}\n";
  dir.Write("lab.yaml", lab);
  const CommandResult s =
      RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("c"), "--no-pdf", "--spec",
                 dir.File("spec.yaml"), "--lab", dir.File("lab.yaml")});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json c = nlohmann::json::parse(ReadFile(dir.File("c/certificate.json")));
  EXPECT_EQ(c["parameters"][2]["spec"]["decision"], "PASS");
  EXPECT_EQ(c["parameters"][3]["spec"]["decision"], "FAIL");
  EXPECT_EQ(c["specification"]["rule"]["kind"], "simple-acceptance");
  EXPECT_EQ(c["specification"]["rule"]["false_acceptance_probability"], 0.5);
  EXPECT_EQ(c["specification"]["rule"]["source"], "the lab file's decision_rule");
}

TEST(ReportCli, InconsistentResultCarriesTheBanner) {
  ScratchDir dir;
  const std::string db = CertifiedArchive(dir);
  {
    // The latest result is certified: store a copy flagged inconsistent, as
    // --accept-inconsistent would.
    hw::Archive archive(db, false);
    const auto session = archive.FindSession("run1");
    nlohmann::json result = nlohmann::json::parse(archive.Results(session->id).back().json);
    result["fit"]["consistent"] = false;
    archive.AppendResult(session->id, result["method"], result.dump());
  }
  const CommandResult r =
      RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("c"), "--no-pdf"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = ReadFile(dir.File("c/certificate.html"));
  EXPECT_NE(html.find("NOT A VALID CALIBRATION: inconsistent data"), std::string::npos);
  EXPECT_NE(r.err.find("NOT A VALID CALIBRATION"), std::string::npos) << r.err;
}

// A passport with sigmas: each parameter's u splits into the lines noise, stand, lock and drift
// (formats.md, estimate `budget`), whose quadrature sum is u; each is on the certificate, and
// the certificate's JSON twin carries the result's covariance, whose diagonal is u^2.
TEST(ReportCli, BudgetLinesOfAStandPassport) {
  ScratchDir dir;
  nlohmann::json positions;
  for (const char* l : {"1A", "1B", "1C", "1D", "2A", "2B", "2C", "2D"})
    positions[l] = {{"alpha_deg", 0.0},        {"beta_deg", 0.0},
                    {"gamma_deg", 0.0},        {"sigma_alpha_deg", 0.001},
                    {"sigma_beta_deg", 0.001}, {"sigma_gamma_deg", 0.001}};
  dir.Write("p.json", nlohmann::json{{"format", "dtg-stand-passport/1"},
                                     {"stand", "SIM-STAND-1"},
                                     {"positions", positions}}
                          .dump());
  const CommandResult c =
      RunDtgcal({"certify", "--seed", "1", "--backend", "sim", "--sim-model", "first-order",
                 "--archive", dir.File("a.db"), "--session", "run1", "--passport",
                 dir.File("p.json"), "--report", dir.File("cert"), "--no-pdf"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("cert/certificate.json")));
  const std::string html = ReadFile(dir.File("cert/certificate.html"));
  EXPECT_EQ(j["result"]["passport"], dir.File("p.json"));
  const auto& kx = j["parameters"][0];
  ASSERT_EQ(kx["budget"].size(), 4u) << kx;
  double sum2 = 0.0;
  std::vector<std::string> sources;
  for (const auto& b : kx["budget"]) {
    sum2 += std::pow(b["u"].get<double>(), 2);
    sources.push_back(b["source"]);
    // The budget is its own table: a column per source, each line's u with two significant
    // digits in it.
    const std::size_t budget = html.find("id=\"budget\"");
    ASSERT_NE(budget, std::string::npos);
    EXPECT_NE(html.find("<th>" + b["source"].get<std::string>(), budget), std::string::npos) << b;
    EXPECT_NE(html.find(">" + b["u_text"].get<std::string>() + "<", budget), std::string::npos)
        << b;
  }
  EXPECT_EQ(sources, (std::vector<std::string>{"noise", "stand", "lock", "drift"}));
  // The lines come from a propagation through the method (central differences), u from the
  // method itself: they agree to the propagation's closure.
  EXPECT_NEAR(std::sqrt(sum2), kx["u"].get<double>(), 1e-6 * kx["u"].get<double>());
  EXPECT_GT(kx["budget"][1]["u"].get<double>(), 0.0);  // the stand's sigmas
  const auto& cov = j["covariance"];
  ASSERT_TRUE(cov.is_object()) << j.dump();
  ASSERT_EQ(cov["labels"][0], "Kx");
  EXPECT_EQ(cov["units"][0], "deg/h/mA");
  const double u = kx["u"].get<double>();
  EXPECT_NEAR(cov["matrix"][0][0].get<double>(), u * u, 1e-12 * u * u);
}

TEST(ReportCli, BadInputWritesNothing) {
  ScratchDir dir;
  const std::string db = CertifiedArchive(dir);
  const CommandResult none =
      RunDtgcal({"report", db, "--session", "nope", "--out", dir.File("x"), "--no-pdf"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("[archive.no-session]"), std::string::npos) << none.err;
  dir.Write("bad.yaml", "format: dtg-gyro-spec/1\nparameters: {Kz: {nominal: 1, tolerance: 1}}\n");
  const CommandResult spec = RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("x"),
                                        "--no-pdf", "--spec", dir.File("bad.yaml")});
  EXPECT_EQ(spec.exit_code, 2);
  EXPECT_NE(spec.err.find("[spec.parameter]"), std::string::npos) << spec.err;
  // No Chromium and no --no-pdf: refused before anything is written.
  setenv("DTGCAL_CHROMIUM", dir.File("no-such-chromium").c_str(), 1);
  const CommandResult chromium =
      RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("x")});
  unsetenv("DTGCAL_CHROMIUM");
  EXPECT_EQ(chromium.exit_code, 2);
  EXPECT_NE(chromium.err.find("[report.chromium]"), std::string::npos) << chromium.err;
  EXPECT_NE(chromium.err.find("--no-pdf"), std::string::npos) << chromium.err;
  // The archive as an output.
  EXPECT_EQ(RunDtgcal({"report", db, "--session", "run1", "--out", db, "--no-pdf"}).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.File("x")));
}

TEST(ReportCli, CertifyWritesTheReportOfTheStoredResult) {
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  const CommandResult c =
      RunDtgcal({"certify", "--seed", "1", "--backend", "sim", "--sim-model", "first-order",
                 "--archive", db, "--session", "run1", "--report", dir.File("cert"), "--no-pdf"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("cert/certificate.json")));
  EXPECT_EQ(j["session"]["name"], "run1");
  EXPECT_NE(c.out.find("certificate DTG-run1-R"), std::string::npos) << c.out;
  // Targets are checked before the run: an existing certificate stops certify at once.
  const CommandResult again =
      RunDtgcal({"certify", "--seed", "1", "--backend", "sim", "--sim-model", "first-order",
                 "--archive", db, "--session", "run2", "--report", dir.File("cert"), "--no-pdf"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("[report.exists]"), std::string::npos) << again.err;
  EXPECT_EQ(RunDtgcal({"sessions", db}).out.find("run2"), std::string::npos);
  // So is a bad specification.
  dir.Write("bad.yaml", "format: dtg-gyro-spec/1\nparameters: {}\n");
  const CommandResult spec =
      RunDtgcal({"certify", "--seed", "1", "--backend", "sim", "--sim-model", "first-order",
                 "--archive", db, "--session", "run3", "--report", dir.File("cert3"), "--no-pdf",
                 "--spec", dir.File("bad.yaml")});
  EXPECT_EQ(spec.exit_code, 2);
  EXPECT_NE(spec.err.find("[spec.schema]"), std::string::npos) << spec.err;
  EXPECT_EQ(RunDtgcal({"sessions", db}).out.find("run3"), std::string::npos);
}

// A certification with the shipped lab file and the operator's details: every ISO/IEC 17025
// 7.8 item in the JSON twin (and so on the page), the lab kept by the archive, the number the
// lab's prefix and the archive's sequence.
TEST(ReportCli, LabFileGivesTheIsoContentAndTheNumber) {
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  const std::string lab = std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml";
  const CommandResult c = RunDtgcal({"certify",
                                     "--backend",
                                     "sim",
                                     "--sim-model",
                                     "first-order",
                                     "--archive",
                                     db,
                                     "--session",
                                     "run1",
                                     "--lab",
                                     lab,
                                     "--report",
                                     dir.File("cert"),
                                     "--no-pdf",
                                     "--item-model",
                                     "GVK-6",
                                     "--owner-id",
                                     "INV-0815",
                                     "--received",
                                     "2026-12-01",
                                     "--temperature-c",
                                     "21.4",
                                     "--condition",
                                     "relative humidity=45 %",
                                     "--deviation",
                                     "Dwell shortened by the operator."});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("cert/certificate.json")));
  const std::string html = ReadFile(dir.File("cert/certificate.html"));
  EXPECT_EQ(j["certificate_number"], "EX-2026-0001");  // the lab's prefix, 4 digits, first
  EXPECT_EQ(j["status"], "draft");
  EXPECT_EQ(j["for_issue"], false);  // simulated data are never for issue
  EXPECT_EQ(j["lab"]["name"], "Example Gyro Calibration Laboratory");
  EXPECT_EQ(j["lab"]["archive_version"], 1);
  EXPECT_NE(j["lab"]["work_location"].get<std::string>().find("Stand room 2"), std::string::npos);
  EXPECT_EQ(j["customer"]["source"], "the lab file's default customer");
  // The item's model, serial and owner's id are separate fields.
  EXPECT_EQ(j["item"]["model"], "GVK-6");
  EXPECT_EQ(j["item"]["serial"], "GVK6-T2");  // the simulated gyro's id (data/gyros/table2.yaml)
  EXPECT_EQ(j["item"]["owner_id"], "INV-0815");
  EXPECT_EQ(j["dates"]["received"], "2026-12-01");
  EXPECT_EQ(j["dates"]["issued"], j["issued_utc"].get<std::string>().substr(0, 10));
  EXPECT_EQ(j["procedure"]["id"], "EX-CP-DTG-01");
  EXPECT_EQ(j["procedure"]["method"], "analytic");
  EXPECT_EQ(j["conditions"][0]["value"], "21.4 degC");
  EXPECT_EQ(j["conditions"][1]["quantity"], "relative humidity");
  EXPECT_EQ(j["conditions"][1]["value"], "45 %");
  // Traceability: the Earth rate is the WGS84 constant 7.292115e-5 rad/s = 15.041067 deg/h.
  const std::string earth = j["traceability"][0]["value"];
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6f deg/h", 7.292115e-5 * 180.0 / M_PI * 3600.0);
  EXPECT_NE(earth.find(rate), std::string::npos) << earth;
  bool shunt = false;
  for (const auto& t : j["traceability"])
    shunt = shunt || t["value"].get<std::string>().find("EX-R-0042") != std::string::npos;
  EXPECT_TRUE(shunt) << j["traceability"].dump();
  // The ideal stand (no passport) is a deviation and a warning; the operator's deviation follows.
  ASSERT_GE(j["deviations"].size(), 2u);
  EXPECT_NE(j["deviations"][0].get<std::string>().find("taken as ideal"), std::string::npos);
  EXPECT_EQ(j["deviations"].back(), "Dwell shortened by the operator.");
  EXPECT_EQ(j["labels"]["ideal_stand"], true);
  EXPECT_NE(j["labels"]["simulated"].get<std::string>().find("simulator"), std::string::npos);
  EXPECT_NE(j["statements"][0].get<std::string>().find("relate only to the item calibrated"),
            std::string::npos);
  EXPECT_EQ(j["authorisation"]["status"], "draft");
  EXPECT_TRUE(j["authorisation"]["signatory"].is_null());  // blank until approved
  EXPECT_EQ(j["authorisation"]["authorised_signatories"].size(), 2u);
  EXPECT_NE(j["uncertainty_statement"].get<std::string>().find("k = 2"), std::string::npos);
  for (const char* id :
       {"lab-name", "work-location", "customer", "item-model", "item-serial", "item-owner-id",
        "date-received", "procedure", "conditions", "traceability", "deviations", "statement-item",
        "authorisation", "budget", "watermark", "simulated", "ideal-stand"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_NE(html.find("counter(pages)"), std::string::npos);  // "page x of y" on every page

  // The archive keeps the lab: a report without --lab uses it and keeps the result's number.
  const CommandResult again =
      RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("again"), "--no-pdf"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json a = nlohmann::json::parse(ReadFile(dir.File("again/certificate.json")));
  EXPECT_EQ(a["certificate_number"], "EX-2026-0001");
  EXPECT_EQ(a["lab"]["name"], "Example Gyro Calibration Laboratory");
  // The next result takes the next number.
  ASSERT_EQ(RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
                       "--session", "run2", "--report", dir.File("cert2"), "--no-pdf"})
                .exit_code,
            0);
  EXPECT_EQ(
      nlohmann::json::parse(ReadFile(dir.File("cert2/certificate.json")))["certificate_number"],
      "EX-2026-0002");
  // The history compares like with like: run1 and run2 (same plan, method, stand, simulator).
  const nlohmann::json h = nlohmann::json::parse(ReadFile(dir.File("cert2/certificate.json")));
  EXPECT_EQ(h["history"]["results"].size(), 2u);
  EXPECT_EQ(h["history"]["scope"]["left_out"], 0);
  hw::Archive archive(db, hw::OpenMode::kReadOnly);
  EXPECT_EQ(archive.Labs().size(), 1u);
  EXPECT_EQ(archive.CertificateNumbers().size(), 2u);
}

// Without a lab file, given or kept, the certificate says it is not for issue, and the archive is
// not written.
TEST(ReportCli, NoLabFileIsNotForIssue) {
  ScratchDir dir;
  const std::string db = CertifiedArchive(dir);
  const CommandResult r =
      RunDtgcal({"report", db, "--session", "run1", "--out", dir.File("c"), "--no-pdf"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("c/certificate.json")));
  const std::string html = ReadFile(dir.File("c/certificate.html"));
  EXPECT_TRUE(j["lab"].is_null());
  EXPECT_EQ(j["not_for_issue"], "no lab file: not for issue");
  EXPECT_NE(html.find("id=\"not-for-issue\""), std::string::npos);
  EXPECT_NE(html.find("No lab file: not for issue"), std::string::npos);
  EXPECT_NE(html.find("no lab file: not for issue"), std::string::npos);  // the page header
  EXPECT_EQ(j["certificate_number"], "DTG-run1-R1");
  hw::Archive archive(db, hw::OpenMode::kReadOnly);
  EXPECT_TRUE(archive.CertificateNumbers().empty());
}

// A bad lab file or a bad detail is refused before the run: no stand time, no session.
TEST(ReportCli, BadLabFileAndDetailsAreRefusedBeforeTheRun) {
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  dir.Write("lab.yaml", "format: dtg-lab/1\nname: Lab\n");
  auto certify = [&](std::vector<std::string> more) {
    std::vector<std::string> args = {
        "certify", "--backend", "sim", "--sim-model", "first-order", "--archive",
        db,        "--session", "x",   "--report",    dir.File("c"), "--no-pdf"};
    args.insert(args.end(), more.begin(), more.end());
    return RunDtgcal(args);
  };
  const CommandResult lab = certify({"--lab", dir.File("lab.yaml")});
  EXPECT_EQ(lab.exit_code, 2);
  EXPECT_NE(lab.err.find("[lab.schema]"), std::string::npos) << lab.err;
  const CommandResult date = certify({"--received", "2026-02-30"});
  EXPECT_EQ(date.exit_code, 2);
  EXPECT_NE(date.err.find("--received"), std::string::npos) << date.err;
  EXPECT_NE(date.err.find("[request.received]"), std::string::npos) << date.err;
  const CommandResult hot = certify({"--temperature-c", "95"});
  EXPECT_EQ(hot.exit_code, 2);
  EXPECT_NE(hot.err.find("--temperature-c=95 is outside"), std::string::npos) << hot.err;
  const CommandResult cond = certify({"--condition", "humid"});
  EXPECT_EQ(cond.exit_code, 2);
  EXPECT_NE(cond.err.find("--condition"), std::string::npos) << cond.err;
  EXPECT_NE(cond.err.find("[request.conditions]"), std::string::npos) << cond.err;
  EXPECT_FALSE(std::filesystem::exists(db));
  EXPECT_FALSE(std::filesystem::exists(dir.File("c")));
}

// A real stand's session names its operator: without --operator and $USER it is refused before
// the archive or the stand is touched, naming the option; $USER is taken when set.
TEST(ReportCli, RealBackendNeedsTheOperator) {
  ScratchDir dir;
  const char* user = std::getenv("USER");
  const std::string saved = user ? user : "";
  unsetenv("USER");
  const CommandResult r = RunDtgcal(
      {"certify", "--backend", "tcp:127.0.0.1:1", "--lat", "55.75", "--archive", dir.File("a.db")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give --operator [request.operator]"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("a.db")));
  // With $USER the run goes on to the stand (nothing listens there: a link failure, exit 4).
  setenv("USER", "tester", 1);
  const CommandResult u = RunDtgcal({"run", "--backend", "tcp:127.0.0.1:1", "--lat", "55.75",
                                     "--archive", dir.File("b.db"), "--link-timeout", "1"});
  EXPECT_EQ(u.exit_code, 4) << u.err;
  if (user)
    setenv("USER", saved.c_str(), 1);
  else
    unsetenv("USER");
  // The simulator may stay anonymous.
  unsetenv("USER");
  const CommandResult sim = RunDtgcal(
      {"run", "--backend", "sim", "--sim-model", "first-order", "--archive", dir.File("c.db")});
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  if (user) setenv("USER", saved.c_str(), 1);
}

}  // namespace
}  // namespace dtg::test

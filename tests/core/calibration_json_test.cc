// dtg-calibration/1 written and read in one place (dtg/calibration_json.h): a document typed by
// hand is read into the fields its text states; every field survives a write and a read; a value
// of the wrong kind is refused naming its JSON path.
#include <gtest/gtest.h>

#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "dtg/units.h"

namespace dtg {
namespace {

// A result as an older dtgcal stored it in an archive: no covariance, no budget, no site.
constexpr const char* kHandWritten = R"({
  "format": "dtg-calibration/1",
  "method": "iterative",
  "gyros": [{
    "id": "GVK6-T2",
    "parameters": {
      "Kx": {"value": 74.93, "sigma": 0.02, "unit": "deg/h/mA", "dof": "inf", "U95": 0.0392},
      "Kxy": {"value": -0.41, "sigma": 0.015, "unit": "deg/h/mA"},
      "wh": {"value": 0.0, "sigma": null, "unit": "deg/h/g^2", "fitted": false}
    },
    "drift": {"s1": {"w0x": {"value": -1.1, "sigma": 0.003}, "w0y": {"value": -0.88,
                                                                   "sigma": null}}}
  }],
  "fit": {"residual_rms_deg_h": 0.012, "dof": 4, "chi2": 3.5, "p_value": 0.48,
          "consistent": true, "test": "chi2", "iterations": 7, "spectral_radius": 0.031,
          "session": "S-17", "passport": {"archive": "lab.db", "stand": "SN-001", "version": 3}},
  "rows": [{"gyro": "GVK6-T2", "start": "s1", "position": "1A", "line": 12,
            "residual_mA": [0.001, -0.002], "residual_sigma": [0.5, -1.0]}],
  "observability": {"rank": 9, "parameters": 9, "unobservable": []}
})";

TEST(CalibrationJson, ReadsTheFieldsAHandWrittenDocumentStates) {
  const CalibrationResult r = CalibrationFromJsonText(kHandWritten, "lab.db: result 3");
  EXPECT_EQ(r.method, Method::kIterative);
  EXPECT_FALSE(r.site.has_value());
  ASSERT_EQ(r.gyros.size(), 1u);
  const GyroCalibration& g = r.gyros[0];
  EXPECT_EQ(g.id, "GVK6-T2");
  EXPECT_EQ(g.parameters.size(), 3u);  // only those the document lists
  EXPECT_DOUBLE_EQ(g.parameters.at("Kx").value, 74.93);
  EXPECT_DOUBLE_EQ(*g.parameters.at("Kx").sigma, 0.02);
  EXPECT_FALSE(g.parameters.at("Kx").dof.has_value());  // "inf"
  EXPECT_NEAR(*g.parameters.at("Kx").k95, 0.0392 / 0.02, 1e-15);
  EXPECT_FALSE(g.parameters.contains("Ky"));
  EXPECT_FALSE(g.parameters.at("wh").fitted);
  EXPECT_FALSE(g.parameters.at("wh").sigma.has_value());
  EXPECT_TRUE(g.parameters.at("Kx").budget.empty());
  // Table order, whatever the document's order.
  const std::vector<ParameterEstimates::ConstEntry> entries = g.parameters.Entries();
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_STREQ(entries[0].info.name, "Kx");
  EXPECT_STREQ(entries[1].info.name, "Kxy");
  EXPECT_STREQ(entries[2].info.name, "wh");
  EXPECT_DOUBLE_EQ(g.drift_deg_h.at("s1")[kW0x].value, -1.1);
  EXPECT_FALSE(g.drift_deg_h.at("s1")[kW0y].sigma.has_value());
  EXPECT_EQ(r.dof, 4);
  EXPECT_DOUBLE_EQ(*r.chi2, 3.5);
  EXPECT_EQ(*r.consistent, true);
  EXPECT_EQ(r.consistency_test, "chi2");
  EXPECT_EQ(*r.details.iterations, 7);
  EXPECT_DOUBLE_EQ(*r.details.spectral_radius, 0.031);
  EXPECT_FALSE(r.details.opposite_pairs.has_value());
  EXPECT_EQ(r.provenance.session, "S-17");
  ASSERT_TRUE(r.provenance.passport.has_value());
  EXPECT_EQ(r.provenance.passport->archive, "lab.db");
  EXPECT_EQ(r.provenance.passport->stand, "SN-001");
  EXPECT_EQ(*r.provenance.passport->version, 3);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(r.rows[0].line, 12);
  EXPECT_DOUBLE_EQ(r.rows[0].residual_mA(1), -0.002);
  EXPECT_DOUBLE_EQ((*r.rows[0].residual_sigma)(1), -1.0);
  EXPECT_FALSE(r.rows[0].leverage.has_value());
  EXPECT_EQ(r.rank, 9);
  EXPECT_TRUE(r.noise.empty());
}

Estimate Full(double value, double sigma) {
  Estimate e;
  e.value = value;
  e.sigma = sigma;
  e.dof = 11.0;
  e.k95 = 2.0;  // U95 = 2 sigma exactly: the round trip of U95 / sigma is exact
  e.budget.noise = 0.5 * sigma;
  e.budget.lock = 0.25 * sigma;
  e.budget.drift = 0.125 * sigma;
  e.budget.stand = 0.75 * sigma;
  e.budget.measurement = 0.625 * sigma;
  return e;
}

// Every field of the type set to something other than its default.
CalibrationResult EveryField() {
  CalibrationResult r;
  r.method = Method::kJoint;
  GyroCalibration g;
  g.id = "G1";
  for (const ParameterInfo& p : kGyroParameterTable) g.parameters[p] = Full(1.0 + p.index, 0.25);
  g.parameters["wh"].fitted = false;
  g.drift_deg_h["s1"] = {Full(-1.0, 0.5), Full(0.5, 0.5)};
  g.covariance_labels = {"Kx", "w0x[s1]"};
  g.covariance = (Eigen::Matrix2d() << 0.0625, 0.01, 0.01, 0.25).finished();
  r.gyros.push_back(g);
  r.passport_deg = std::map<std::string, std::array<Estimate, 3>>{
      {"1A", {Full(0.001, 0.0005), Full(-0.002, 0.0005), Full(0.0, 0.0005)}}};
  r.passport_labels = {"1A"};
  r.passport_covariance_rad2 = Eigen::Matrix3d::Identity() * 1e-10;
  r.residual_rms_deg_h = 0.01;
  r.dof = 40;
  r.chi2 = 38.5;
  r.p_value = 0.54;
  r.consistent = true;
  r.consistency_test = "chi2";
  r.culprit = "no row stands out";
  RowResidual row;
  row.gyro = "G1";
  row.start = "s1";
  row.position = "1A";
  row.line = 3;
  row.residual_mA = {0.001, -0.001};
  row.residual_sigma = Eigen::Vector2d(0.5, -0.5);
  row.leverage = Eigen::Vector2d(0.25, 0.125);
  row.chi2_drop = 0.75;
  row.deleted_residual_mA = Eigen::Vector2d(0.002, -0.002);
  row.weight = 0.5;
  r.rows.push_back(row);
  r.noise.estimated_sigmas.push_back({"G1", 1, 16, 15.0, 0.25, true});
  r.noise.drift_walk_deg_h_rth = 0.002;
  r.noise.drift_walk = DriftWalkNote{
      DriftWalkSource::kEstimated, 0.002,
      DriftWalkEstimateNote{0.002, 0.0005, 8.0, 0.0012, 0.0031, 0.003, 84}, "the data show a walk"};
  r.noise.analysis = "a note";
  r.noise.stand = StandUncertaintyNote{"SN-001", "full", 24};
  r.noise.budget = BudgetNote{"", "closed form", 32, 1e-13};
  r.rank = 20;
  r.parameter_count = 21;
  r.unobservable.push_back({{"alpha[1A]", "w0y[s1]"}, {0.6, -0.8}, 1e-12});
  r.details = {std::nullopt, 5,  std::nullopt, "DENSE_SCHUR", "CONVERGENCE", 0.004,
               "priors",     {}, 12,           "huber"};
  r.details.inner_constraints.push_back({{{"1A", {0.0, 0.0, 0.5}}, {"1B", {0.0, 0.0, 0.5}}}, 0.0});
  r.details.inner_constraints.push_back(
      {{{"1A", {0.6, 0.0, 0.0}}, {"1B", {-0.8, 0.0, 0.0}}}, 1e-4});
  PriorCheck check;
  check.chi2 = 40.5;
  check.dof = 12;
  check.p_value = 1e-4;
  check.conflict = true;
  check.accepted = true;
  check.worst.push_back({"2C", 1, 0.0, 30 * kArcsecToRad, 21 * kArcsecToRad, 3.5});
  check.fitting_level_sigma_rad = 180 * kArcsecToRad;
  r.prior_check = check;
  r.provenance.session = "S-1";
  r.provenance.passport = PassportReference{"stand.json", "", "SN-001", std::nullopt, true};
  r.provenance.archive = "lab.db";
  r.provenance.sessions = {"S-1", "S-2"};
  r.site = ResultSiteOf(MakeSite(55.75, 150.0));
  return r;
}

TEST(CalibrationJson, EveryFieldSurvivesAWriteAndARead) {
  const CalibrationResult r = EveryField();
  const std::string once = ToJson(r).dump(2);
  const CalibrationResult back = CalibrationFromJsonText(once, "test");
  EXPECT_EQ(ToJson(back).dump(2), once);
  // The typed fields themselves, not only the text.
  EXPECT_EQ(back.method, Method::kJoint);
  EXPECT_DOUBLE_EQ(*back.gyros[0].parameters.at("Ky").budget.lock, 0.0625);
  EXPECT_EQ(back.noise.estimated_sigmas[0].axis, 1);
  EXPECT_EQ(back.details.loss, "huber");
  EXPECT_EQ(back.details.inner_constraints[1].weights.at("1B")[0], -0.8);
  EXPECT_EQ(back.prior_check->worst[0].label, "2C");
  EXPECT_EQ(back.prior_check->worst[0].component, 1);
  EXPECT_EQ(back.noise.drift_walk->source, DriftWalkSource::kEstimated);
  EXPECT_EQ(back.noise.drift_walk->estimate->contrasts, 84);
  EXPECT_DOUBLE_EQ(*back.noise.drift_walk->estimate->u_deg_h_rth, 0.0005);
  EXPECT_EQ(back.provenance.sessions.size(), 2u);
  EXPECT_NEAR(back.passport_covariance_rad2(2, 2), 1e-10, 1e-24);
  EXPECT_NEAR(back.site->earth_rate_horizontal_deg_h,
              kEarthRate_deg_h * std::cos(55.75 * kDegToRad), 1e-12);
  // A budget that was not computed keeps its reason.
  CalibrationResult skipped = r;
  skipped.noise.budget = BudgetNote{"not computed: 900 rows", "", 0, 0.0};
  const CalibrationResult skipped_back = CalibrationFromJson(ToJson(skipped), "test");
  EXPECT_EQ(skipped_back.noise.budget->not_computed, "not computed: 900 rows");
}

// A result written before the walk's source was recorded reads without it (and without a
// source invented for it); one at 0 (none) keeps its estimate without a standard uncertainty.
TEST(CalibrationJson, TheDriftWalkNoteIsOptionalAndTyped) {
  const std::string head =
      R"({"format": "dtg-calibration/1", "method": "analytic", "gyros": [{}], "noise": )";
  const CalibrationResult old =
      CalibrationFromJsonText(head + R"({"drift_walk_deg_h_rth": 0.01}})", "old.json");
  EXPECT_EQ(*old.noise.drift_walk_deg_h_rth, 0.01);
  EXPECT_FALSE(old.noise.drift_walk);
  const CalibrationResult none = CalibrationFromJsonText(
      head + R"({"drift_walk": {"source": "none", "value_deg_h_rth": 0, "estimate":
          {"value_deg_h_rth": 0, "u_deg_h_rth": null, "dof": 0, "lower95_deg_h_rth": 0,
           "upper95_deg_h_rth": 0.09, "p_value": 1, "contrasts": 4}}}})",
      "none.json");
  EXPECT_EQ(none.noise.drift_walk->source, DriftWalkSource::kNone);
  EXPECT_FALSE(none.noise.drift_walk->estimate->u_deg_h_rth);
  EXPECT_EQ(none.noise.drift_walk->estimate->upper95_deg_h_rth, 0.09);
  EXPECT_EQ(ToJson(none)["noise"]["drift_walk"]["source"], "none");
}

// The message of reading `text`, which must be refused as calibration.format (what() ends with
// the id; the message is what comes before it).
std::string Refusal(const std::string& text) {
  try {
    CalibrationFromJsonText(text, "r.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_EQ(e.id(), "calibration.format");
    const std::string what = e.what(), id = " [calibration.format]";
    EXPECT_EQ(what.substr(what.size() - id.size()), id);
    return what.substr(0, what.size() - id.size());
  }
  ADD_FAILURE() << "accepted: " << text;
  return "";
}

TEST(CalibrationJson, ValuesOfTheWrongKindAreRefusedNamingTheirPath) {
  const std::string head = R"({"format": "dtg-calibration/1", "method": "joint", "gyros": )";
  EXPECT_EQ(Refusal(head + R"([{"parameters": {"Kx": {"value": "75"}}}]})"),
            "r.json: /gyros/0/parameters/Kx/value: expected a finite number");
  EXPECT_EQ(Refusal(head + R"([{"parameters": {"Kz": {"value": 75}}}]})"),
            "r.json: /gyros/0/parameters/Kz: expected a gyro parameter of the table");
  EXPECT_EQ(Refusal(head + R"([]})"), "r.json: /gyros: expected at least one gyro");
  EXPECT_EQ(Refusal(head + R"([{}], "fit": {"dof": 2.5}})"),
            "r.json: /fit/dof: expected an integer");
  EXPECT_EQ(Refusal(head + R"([{}], "rows": [{"residual_mA": [1]}]})"),
            "r.json: /rows/0/residual_mA: expected two numbers");
  EXPECT_EQ(Refusal(R"({"format": "dtg-calibration/1", "method": "best", "gyros": [{}]})"),
            "r.json: /method: expected analytic, iterative or joint");
  EXPECT_EQ(
      Refusal(head +
              R"([{}], "noise": {"drift_walk": {"source": "guessed", "value_deg_h_rth": 0}}})"),
      "r.json: /noise/drift_walk/source: expected \"given\", \"gyro description\", "
      "\"estimated\" or \"none\"");
  // A document of another kind is named as what it is (dtg/file_kind.h); the input that named
  // it is the front end's to spell (neutral: "the input").
  EXPECT_EQ(Refusal(R"({"format": "dtg-plan-report/1"})"),
            "r.json: this is a dtg-plan-report/1 file; the input takes dtg-calibration/1");
  EXPECT_EQ(Refusal(R"({"method": "analytic"})"),
            "r.json: /format: expected \"dtg-calibration/1\" (the result solve and certify "
            "write)");
}

}  // namespace
}  // namespace dtg

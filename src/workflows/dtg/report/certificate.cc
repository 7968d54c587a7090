#include "dtg/report/certificate.h"

#include <fmt/format.h>

#include <optional>

#include "dtg/allan/rate_series.h"
#include "dtg/app/gyro_spec.h"
#include "dtg/app/output_paths.h"
#include "dtg/app/session_export.h"
#include "dtg/app/session_pick.h"
#include "dtg/app/session_samples.h"
#include "dtg/app/version.h"
#include "dtg/calibration_json.h"
#include "dtg/calibration_scale.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/pg_db.h"
#include "dtg/parameters.h"
#include "dtg/report/certificate_iso.h"
#include "dtg/report/certificate_lab.h"
#include "dtg/report/decision_rule.h"
#include "dtg/report/expanded_uncertainty.h"
#include "dtg/report/gyro_history.h"
#include "dtg/report/noise_table.h"
#include "dtg/report/passport_used.h"
#include "dtg/report/sha256.h"

namespace dtg::report {

namespace {

using ordered_json = nlohmann::ordered_json;

ordered_json OrNull(const std::optional<double>& v) { return v ? ordered_json(*v) : nullptr; }

// One line of the parameter table: the stored estimate, its rounded value and U, the budget
// lines (each as u and U), the standard's name and, with a spec, the decision.
ordered_json ParameterLine(const std::string& name, const std::string& unit, const Estimate& e,
                           const app::GyroSpec* spec, const DecisionRule& rule) {
  ordered_json line;
  line["name"] = name;
  line["ieee813"] = std::string(Ieee813Name(name));  // the parameter table's column
  line["unit"] = unit;
  const RoundedResult rounded = RoundWithUncertainty(e.value, e.sigma);
  line["value"] = e.value;
  line["u"] = OrNull(e.sigma);
  line["U"] = OrNull(rounded.U);
  line["value_text"] = rounded.value_text;
  line["U_text"] = rounded.U_text ? ordered_json(*rounded.U_text) : nullptr;
  line["u_text"] = rounded.u_text ? ordered_json(*rounded.u_text) : nullptr;
  line["fitted"] = e.fitted;
  if (!e.budget.empty()) {
    // The lines that add in quadrature to u, in the certificate's order; a result stored before
    // the sources were separated has "measurement" and "stand" only, shown as they are.
    const UncertaintyBudget& b = e.budget;
    using Line = std::pair<const char*, std::optional<double>>;
    const std::vector<Line> lines =
        b.noise ? std::vector<Line>{{"noise", b.noise},
                                    {"stand", b.stand},
                                    {"lock", b.lock},
                                    {"drift", b.drift}}
                : std::vector<Line>{{"measurement", b.measurement}, {"stand", b.stand}};
    ordered_json budget = ordered_json::array();
    for (const auto& [source, u_line] : lines) {
      if (!u_line) continue;
      // Each line with two significant digits of its own: a small line stays readable beside
      // the large ones (the value's rounding is U's business, not the lines').
      const RoundedResult r = RoundWithUncertainty(0.0, *u_line);
      budget.push_back({{"source", source},
                        {"u", *u_line},
                        {"u_text", SignificantText(*u_line)},
                        {"U_text", r.U_text ? ordered_json(*r.U_text) : nullptr}});
    }
    line["budget"] = budget;
    // The combined u beside its lines, to the same two significant digits they have.
    if (e.sigma) line["budget_u_text"] = SignificantText(*e.sigma);
  }
  if (spec) {
    const auto it = spec->limits.find(name);
    if (it != spec->limits.end()) {
      const app::SpecLimit& l = it->second;
      const Decision d = Decide(rule, rounded.value, rounded.U, l.low(), l.high());
      // The acceptance limits the rule compared with (the tolerance limits moved inwards by the
      // guard band w); without U under a guarded rule there are none.
      const bool simple = rule.kind == DecisionRuleKind::kSimpleAcceptance;
      const bool has_band = simple || rounded.U.has_value();
      const double w = simple ? 0.0 : rule.guard_band_U * rounded.U.value_or(0.0);
      line["spec"] = {{"nominal", l.nominal},
                      {"tolerance", l.tolerance},
                      {"low", l.low()},
                      {"high", l.high()},
                      {"guard_band", has_band ? ordered_json(w) : ordered_json()},
                      {"acceptance_low", has_band ? ordered_json(l.low() + w) : ordered_json()},
                      {"acceptance_high", has_band ? ordered_json(l.high() - w) : ordered_json()},
                      {"decision", DecisionName(d)}};
    }
  }
  return line;
}

ordered_json SessionPart(const hw::SessionRecord& s, const std::string& archive,
                         const CalibrationResult& result) {
  ordered_json j;
  j["name"] = s.name;
  j["archive"] = archive;
  j["gyro"] = s.gyro_serial;
  j["stand"] = s.stand_serial;
  j["operator"] = s.operator_name;
  j["plan"] = s.plan_name;
  j["backend"] = s.backend;
  j["state"] = s.state;
  j["created_utc"] = s.created_utc;
  j["acquisition_software"] = s.software_version;
  j["site"] = result.site ? ResultSiteJson(*result.site)
                          : ordered_json(nlohmann::json::parse(s.site_json, nullptr, false));
  return j;
}

ordered_json ConsistencyPart(const CalibrationResult& r) {
  ordered_json j;
  j["test"] = r.consistency_test.empty() ? ordered_json(nullptr) : ordered_json(r.consistency_test);
  j["chi2"] = OrNull(r.chi2);
  j["dof"] = static_cast<double>(r.dof);
  j["p_value"] = OrNull(r.p_value);
  j["consistent"] = r.consistent ? ordered_json(*r.consistent) : ordered_json(nullptr);
  return j;
}

// The drift walk the budget's drift line is of, and where it came from (the result's
// noise.drift_walk, with its sentence); a result stored before the source was recorded gives the
// value its gate applied, source unknown.
ordered_json DriftWalkPart(const CalibrationResult& r) {
  if (r.noise.drift_walk) {
    ordered_json j = DriftWalkNoteJson(*r.noise.drift_walk);
    j["text"] = FormatDriftWalkNote(*r.noise.drift_walk);
    return j;
  }
  ordered_json j;
  j["source"] = nullptr;
  j["value_deg_h_rth"] = OrNull(r.noise.drift_walk_deg_h_rth);
  j["text"] = r.noise.drift_walk_deg_h_rth
                  ? fmt::format("{:.3g} deg/h/rt(h); its source was not recorded with the result",
                                *r.noise.drift_walk_deg_h_rth)
                  : std::string("not recorded with the result");
  return j;
}

ordered_json Pair(const Eigen::Vector2d& v) { return {v(0), v(1)}; }

// The residual of each row with the sigma of its measured means (the exported rows), matched
// by (start, position).
ordered_json ResidualsPart(const CalibrationResult& result, const MeasurementSet& set) {
  ordered_json rows = ordered_json::array();
  for (const RowResidual& r : result.rows) {
    ordered_json line;
    line["start"] = r.start;
    line["position"] = r.position;
    line["residual_mA"] = Pair(r.residual_mA);
    line["residual_sigma"] = r.residual_sigma ? Pair(*r.residual_sigma) : ordered_json(nullptr);
    line["sigma_J_mA"] = nullptr;
    for (const MeasurementRow& m : set.rows)
      if (m.start == r.start && m.position == r.position && m.sigma_J_mA)
        line["sigma_J_mA"] = Pair(*m.sigma_J_mA);
    rows.push_back(line);
  }
  return rows;
}

ordered_json AllanPart(const std::vector<allan::AllanSeries>& series) {
  ordered_json out = ordered_json::array();
  for (const allan::AllanSeries& s : series) {
    ordered_json points = ordered_json::array();
    for (const allan::AllanPoint& p : s.points)
      points.push_back({{"tau_s", p.tau_s}, {"adev", p.adev}, {"ci68", p.ci68}});
    out.push_back({{"start", s.start},
                   {"position", s.position},
                   {"axis", s.axis},
                   {"unit", s.unit},
                   {"rate_hz", s.rate_hz},
                   {"points", points}});
  }
  return out;
}

// The session's raw samples through dtg_allan, in deg/h through the certified K (the rates the
// certificate is about), in mA when the result gives no K.
std::vector<allan::AllanSeries> SessionAllan(const CertificateRequest& rq,
                                             const CalibrationResult& result,
                                             const std::string& gyro) {
  app::SessionSamples samples = app::ReadSessionSamples(rq.archive, rq.session);
  std::optional<Eigen::Matrix2d> K;
  try {
    K = ScaleMatrixOf(result, rq.archive + ":" + rq.session, gyro);
  } catch (const Error&) {
    K.reset();
  }
  const std::vector<allan::RateSeries> rates =
      allan::RateSeriesOf(samples.blocks, K, samples.source);
  std::vector<allan::AllanSeries> series;
  for (const allan::RateSeries& r : rates)
    if (r.y.size() >= allan::kMinSamples)
      series.push_back(allan::AnalyseSeries(r, allan::AllanOptions{}, samples.source));
  return series;
}

// The history a certificate shows: the results of the gyro comparable with this one (same plan,
// method, stand and source), this result marked, and what was left out.
ordered_json CertificateHistory(const std::string& archive, const hw::SessionRecord& session,
                                std::int64_t result_id) {
  const GyroHistory all = ReadGyroHistory(archive, session.gyro_serial);
  int left_out = 0;
  ordered_json history =
      HistoryJson(ComparableHistory(all, result_id, &left_out), session.gyro_serial);
  history["this_result"] = result_id;
  history["scope"] = {
      {"plan", session.plan_name},
      {"stand", session.stand_serial},
      {"simulated", session.backend == "sim"},
      {"left_out", left_out},
      {"text", fmt::format("results of this gyro with the same plan ({}), method, stand ({}) and "
                           "source ({}); {} other result(s) of the gyro left out",
                           session.plan_name, session.stand_serial,
                           session.backend == "sim" ? "simulator" : "protocol backend", left_out)}};
  return history;
}

}  // namespace

void CertificateDetails::Validate() const {
  auto one_line = [](const std::string& field, const std::string& text) {
    if (text.find('\n') != std::string::npos || text.find('\r') != std::string::npos)
      ThrowBadField("request." + field, RequestField(field) + " must be one line",
                    {field, text, "one line", "", {}});
  };
  for (const auto& [field, text] :
       std::vector<std::pair<std::string, std::string>>{{"customer", customer},
                                                        {"item_model", item_model},
                                                        {"owner_id", owner_id},
                                                        {"received", received}})
    one_line(field, text);
  if (!received.empty() && !IsCalendarDate(received))
    ThrowBadField(
        "request.received",
        RequestField("received") + "='" + Excerpt(received) + "' is not a date YYYY-MM-DD",
        {"received", received, "YYYY-MM-DD", "", {}});
  if (temperature_c)
    CheckInRange("request.temperature_c", "temperature_c", *temperature_c,
                 kAmbientTemperatureRange_c, "degC");
  for (const std::string& c : conditions) {
    one_line("conditions", c);
    const std::size_t eq = c.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == c.size())
      ThrowBadField("request.conditions",
                    RequestField("conditions") + " '" + Excerpt(c) +
                        "' is not NAME=VALUE (e.g. 'relative humidity=45 %')",
                    {"conditions", c, "NAME=VALUE", "", {}});
  }
  for (const std::string& d : deviations) {
    one_line("deviations", d);
    if (d.find_first_not_of(" \t") == std::string::npos)
      ThrowBadField("request.deviations", RequestField("deviations") + " is empty",
                    {"deviations", d, "", "", {}});
  }
}

void CertificateRequest::Validate() const {
  app::RequireField("archive", !archive.empty());
  app::RequireField("session", !session.empty() || !gyro.empty());
  details.Validate();
}

Certificate BuildCertificate(const CertificateRequest& request) {
  request.Validate();
  // The specification is read first: a bad file is refused before the archive is touched.
  std::optional<app::GyroSpec> spec;
  if (!request.spec_file.empty()) spec = app::ReadGyroSpecWithLimits(request.spec_file);
  std::optional<LabFile> given_lab;
  if (!request.lab_file.empty()) given_lab = ReadLabFile(request.lab_file);

  hw::Archive archive(request.archive, hw::OpenMode::kReadOnly);
  // The session by its own name from here on (messages, the export's fingerprint).
  CertificateRequest rq = request;
  rq.session = rq.session.empty()
                   ? app::SessionOfLatestResult(archive, rq.archive, rq.gyro)
                   : app::ResolveSessionName(archive, rq.archive, rq.session, rq.gyro);
  const hw::SessionRecord session = app::RequireStoredSession(archive, rq.archive, rq.session);
  const std::vector<hw::ResultRecord> results = archive.Results(session.id);
  if (results.empty())
    ThrowBadField("report.no-result",
                  rq.archive + ": session '" + rq.session +
                      "' has no stored calibration result (certify it first, with " +
                      RequestField("resume", rq.session) + ")",
                  {"session", rq.session, "", "", {{"resume", rq.session}}});
  const hw::ResultRecord& stored = results.back();
  const CalibrationResult result =
      CalibrationFromJsonText(stored.json, rq.archive + ": result " + std::to_string(stored.id));
  const GyroCalibration& gyro = result.gyros.front();

  app::SessionExportRequest export_request;
  export_request.archive = rq.archive;
  export_request.session = rq.session;
  const hw::ExportResult exported = app::ExportStoredSession(export_request);
  const std::string csv = app::FormatExportedCsv(exported, export_request);

  // The lab and the number, once the session and its result are known (a refused report takes
  // no number). Without a lab the archive is only read.
  const AppliedLab lab = ApplyLab(rq.archive, given_lab);
  Certificate c;
  ordered_json& j = c.json;
  j["format"] = "dtg-certificate/1";
  j["certificate_number"] = lab.lab ? IssueNumber(rq.archive, lab, stored.id)
                                    : fmt::format("DTG-{}-R{}", session.name, stored.id);
  j["issued_utc"] = hw::UtcNow();
  j["software_version"] = app::kSoftwareVersion;
  // The archive as the certificate names it: never a password of the URI it was opened with (the
  // web view opens it with the signed-in user's login).
  const std::string where =
      hw::IsServerLocation(rq.archive) ? hw::RedactedUri(rq.archive) : rq.archive;
  j["session"] = SessionPart(session, where, result);
  ordered_json& r = j["result"];
  r["id"] = stored.id;
  r["created_utc"] = stored.created_utc;
  r["method"] = MethodName(result.method);
  r["gyro_id"] = gyro.id;
  r["passport"] = PassportUsed(result);
  r["passport_record"] = result.provenance.passport
                             ? PassportReferenceJson(*result.provenance.passport)
                             : ordered_json(nullptr);
  j["measurements"] = {{"sha256", Sha256Hex(csv)},
                       {"rows", exported.set.rows.size()},
                       {"bytes", csv.size()},
                       {"how",
                        "SHA-256 of the measurements file (dtg-measurements/1) that the "
                        "export of session " +
                            rq.session + " of " + where + " writes"}};
  j["coverage_factor"] = kCoverageFactor;
  const app::GyroSpec* spec_ptr = spec ? &*spec : nullptr;
  // The lab's decision rule, else the default (guarded, non-binary, w = U): named either way.
  const DecisionRule rule =
      lab.lab && lab.lab->decision_rule ? *lab.lab->decision_rule : DecisionRule{};
  ordered_json params = ordered_json::array();
  for (const ParameterEstimates::ConstEntry& p : gyro.parameters.Entries())
    params.push_back(ParameterLine(p.info.name, p.info.unit, p.estimate, spec_ptr, rule));
  j["parameters"] = params;
  ordered_json drift = ordered_json::array();
  for (const auto& [start, w0] : gyro.drift_deg_h)
    for (const ParameterInfo& p : kStartDriftTable) {
      ordered_json line = ParameterLine(p.name, p.unit, w0[p.index], spec_ptr, rule);
      line["start"] = start;
      drift.push_back(line);
    }
  j["drift"] = drift;
  j["drift_walk"] = DriftWalkPart(result);
  // The parameters' covariance as the result states it (labels, units, matrix): what a
  // navigation filter takes the calibration with.
  j["covariance"] = gyro.covariance.size() > 0 ? GyroCovarianceJson(gyro) : ordered_json(nullptr);
  j["consistency"] = ConsistencyPart(result);
  const bool inconsistent = j["consistency"]["consistent"] == false;
  j["valid_calibration"] = !inconsistent;
  j["banner"] = inconsistent ? ordered_json("NOT A VALID CALIBRATION: inconsistent data") : nullptr;
  j["residuals"] = ResidualsPart(result, exported.set);
  // The gyro's history in this archive, this result marked: how it compares with its earlier
  // certifications, and its turn-on to turn-on repeatability.
  try {
    j["history"] = CertificateHistory(rq.archive, session, stored.id);
  } catch (const Error&) {
    j["history"] = nullptr;  // another result of the gyro unreadable: no history, the rest holds
  }
  IsoInputs iso;
  iso.session = &session;
  iso.events = archive.Events(session.id);
  iso.stored = &stored;
  iso.result = &result;
  iso.lab = &lab;
  iso.details = &rq.details;
  if (result.provenance.passport && result.provenance.passport->version)
    for (const hw::PassportRecord& p : archive.Passports(result.provenance.passport->stand))
      if (p.version == *result.provenance.passport->version) iso.passport = p;
  iso.issued_utc = j["issued_utc"];
  AddIsoContent(iso, &j);
  c.allan = SessionAllan(rq, result, gyro.id);
  j["allan"] = AllanPart(c.allan);
  j["allan_noise"] = CertificateNoiseJson(c.allan);
  if (spec) {
    Decision overall = Decision::kPass;
    for (const ordered_json* list : {&j["parameters"], &j["drift"]})
      for (const ordered_json& line : *list) {
        if (!line.contains("spec")) continue;
        const std::string d = line["spec"]["decision"];
        for (Decision each :
             {Decision::kPass, Decision::kConditionalPass, Decision::kConditionalFail,
              Decision::kFail, Decision::kIndeterminate})
          if (d == DecisionName(each)) overall = WorseDecision(overall, each);
      }
    const bool stated = lab.lab && lab.lab->decision_rule;
    j["specification"] = {
        {"file", spec->source},
        {"name", spec->name},
        {"decision", DecisionName(overall)},
        {"rule",
         {{"kind", rule.kind == DecisionRuleKind::kSimpleAcceptance ? "simple-acceptance"
                                                                    : "guarded-acceptance"},
          {"name", rule.Name()},
          {"guard_band_U",
           rule.kind == DecisionRuleKind::kSimpleAcceptance ? 0.0 : rule.guard_band_U},
          {"non_binary", rule.kind == DecisionRuleKind::kGuardedAcceptance && rule.non_binary},
          {"false_acceptance_probability", rule.FalseAcceptanceProbability(kCoverageFactor)},
          {"source", stated ? "the lab file's decision_rule"
                            : "the default (the lab file states no decision_rule)"},
          {"text", rule.Statement(kCoverageFactor)}}}};
  } else {
    j["specification"] = nullptr;
  }
  return c;
}

}  // namespace dtg::report

#include "dtg/report/certificate_iso.h"

#include <fmt/format.h>

#include "dtg/app/session_site.h"
#include "dtg/plan.h"
#include "dtg/report/passport_used.h"
#include "dtg/units.h"

namespace dtg::report {

namespace {

using ordered_json = nlohmann::ordered_json;

ordered_json TextOrNull(const std::string& s) {
  return s.empty() ? ordered_json() : ordered_json(s);
}

std::string DateOf(const std::string& utc) { return utc.substr(0, 10); }

ordered_json Line(const std::string& quantity, const std::string& value,
                  const std::string& source) {
  return {{"quantity", quantity}, {"value", value}, {"source", source}};
}

const char* MethodText(Method m) {
  switch (m) {
    case Method::kAnalytic:
      return "the seed's analytic solution (eq. 7) of the positions' mean torquer currents";
    case Method::kIterative:
      return "the seed's successive approximations of the positions' mean torquer currents";
    case Method::kJoint:
      return "joint nonlinear least squares over every measured row (Ceres)";
  }
  return "";
}

ResultSite SiteOf(const IsoInputs& in) {
  if (in.result->site) return *in.result->site;
  return ResultSiteOf(app::SessionSite(*in.session));
}

ordered_json LabPart(const AppliedLab& applied) {
  if (!applied.lab) return nullptr;
  const LabFile& l = *applied.lab;
  ordered_json j;
  j["name"] = l.name;
  j["address"] = l.address;
  j["accreditation"] = TextOrNull(l.accreditation);
  j["country"] = TextOrNull(l.country);
  j["work_location"] = l.work_location.empty() ? "at the laboratory's address" : l.work_location;
  j["file"] = l.source;
  j["archive_version"] = applied.version;
  return j;
}

ordered_json CustomerPart(const IsoInputs& in) {
  const CertificateDetails& d = *in.details;
  if (!d.customer.empty())
    return {
        {"name", d.customer}, {"address", TextOrNull(d.customer_address)}, {"source", "request"}};
  if (in.lab->lab && in.lab->lab->customer)
    return {{"name", in.lab->lab->customer->name},
            {"address", TextOrNull(in.lab->lab->customer->address)},
            {"source", "the lab file's default customer"}};
  return nullptr;
}

// The quantities of the session and the operator that influence the result.
ordered_json ConditionsPart(const IsoInputs& in, const ResultSite& site) {
  const CertificateDetails& d = *in.details;
  ordered_json out = ordered_json::array();
  if (d.temperature_c) {
    ordered_json t = Line("ambient temperature", fmt::format("{:g} degC", *d.temperature_c),
                          "stated by the operator");
    t["value_c"] = *d.temperature_c;  // the number, for the DCC's quantity
    out.push_back(t);
  } else {
    out.push_back(Line("ambient temperature", "not recorded", "no temperature was stated"));
  }
  for (const std::string& c : d.conditions) {
    const std::size_t eq = c.find('=');
    out.push_back(Line(c.substr(0, eq), c.substr(eq + 1), "stated by the operator"));
  }
  out.push_back(Line("site latitude, height",
                     fmt::format("{:.8g} deg, {:g} m", site.latitude_deg, site.height_m),
                     "recorded with the session"));
  out.push_back(Line("local gravity", fmt::format("{:.7g} m/s^2", site.g_mps2), site.g_source));
  out.push_back(Line("stand lock repeatability",
                     fmt::format("{:g} arcsec (1 sigma per angle per lock)",
                                 app::SessionLockRepeatability_arcsec(*in.session)),
                     "recorded with the session"));
  try {
    const TestPlan plan = ParseTestPlanYaml(in.session->plan_yaml, in.session->name + ":plan");
    out.push_back(
        Line("torquer-current sampling",
             fmt::format("{:g} Hz, {} positions, {:g} s measuring (dwell and settle)",
                         plan.sample_rate_hz, plan.PositionCount(), plan.MeasuringTime_s()),
             "the session's test plan " + in.session->plan_name));
  } catch (const Error&) {
    // A plan stored by an older binary that no longer reads: its other lines still hold.
  }
  return out;
}

// The passport used, as traceability: its version and the sessions it was estimated from.
std::string PassportTrace(const IsoInputs& in) {
  const std::optional<PassportReference>& p = in.result->provenance.passport;
  if (!p)
    return "none: the stand was taken as ideal (no stand passport), so its orientation errors "
           "and their uncertainty are not in the result";
  if (p->version && in.passport) {
    std::string sources;
    const nlohmann::json s = nlohmann::json::parse(in.passport->sources_json, nullptr, false);
    if (s.is_array())
      for (const auto& x : s)
        if (x.is_string()) sources += (sources.empty() ? "" : ", ") + x.get<std::string>();
    return fmt::format("stand passport {} (model {}, stored {} by passport estimate from {})",
                       PassportUsed(*in.result), in.passport->model, in.passport->created_utc,
                       sources.empty() ? std::string("sources not recorded") : sources);
  }
  if (p->version) return "stand passport " + PassportUsed(*in.result);
  return "stand passport file " + p->file +
         " (given with the solve; where its angles came from is not recorded in the archive)";
}

ordered_json TraceabilityPart(const IsoInputs& in, const ResultSite& site) {
  ordered_json lines = ordered_json::array();
  lines.push_back(Line(
      "Earth rotation rate",
      fmt::format("{:.7g} rad/s = {:.6f} deg/h; at latitude {:.8g} deg: horizontal {:.6f} deg/h, "
                  "vertical {:.6f} deg/h",
                  kEarthRate_rad_s, kEarthRate_deg_h, site.latitude_deg,
                  site.earth_rate_horizontal_deg_h, site.earth_rate_vertical_deg_h),
      "WGS84 defining constant (NIMA TR8350.2), resolved at the site's latitude"));
  lines.push_back(Line("local gravity", fmt::format("{:.7g} m/s^2", site.g_mps2),
                       site.g_source == "site file"
                           ? "the site file's value (the lab's gravity survey)"
                           : "WGS84 normal gravity at the site's latitude and height "
                             "(GeographicLib)"));
  const std::string survey = in.lab->lab && !in.lab->lab->site_survey.empty()
                                 ? in.lab->lab->site_survey
                                 : "not stated (no site survey in the lab file)";
  lines.push_back(Line("site latitude and height",
                       fmt::format("{:.8g} deg, {:g} m", site.latitude_deg, site.height_m),
                       "survey: " + survey));
  lines.push_back(
      Line("stand orientation errors", PassportTrace(in), "stand " + in.session->stand_serial));
  if (in.lab->lab) {
    for (const LabInstrument& i : in.lab->lab->current_chain)
      lines.push_back(
          Line("torquer current", i.instrument, "calibrated: " + i.calibration + ", due " + i.due));
  } else {
    lines.push_back(Line("torquer current", "not stated",
                         "no lab file: the current-measurement chain is not named"));
  }
  return lines;
}

bool StandTakenAsIdeal(const CalibrationResult& r) { return !r.provenance.passport; }

// The deviations the archive and the result show, then the operator's.
ordered_json DeviationsPart(const IsoInputs& in, bool simulated) {
  ordered_json out = ordered_json::array();
  const CalibrationResult& r = *in.result;
  if (StandTakenAsIdeal(r))
    out.push_back(
        "The stand was taken as ideal (no stand passport): every parameter's stand line is 0 "
        "and the stand's uncertainty is left out of u and U.");
  else if (!r.noise.stand)
    out.push_back(
        "The stand passport carries no uncertainty: the stand's contribution is left out of u "
        "and U.");
  if (r.provenance.passport && r.provenance.passport->prior_conflict)
    out.push_back("The stand passport was kept although the data contradict its priors.");
  if (r.consistent && !*r.consistent)
    out.push_back("The data failed the consistency test; the result was stored flagged.");
  if (in.session->state != "complete")
    out.push_back("The session is " + in.session->state + ", not complete.");
  int runs = 0;  // each run of the sequencer starts with "measuring N of M position(s)"
  for (const hw::EventRecord& e : in.events)
    if (e.kind == "run" && e.message.rfind("measuring ", 0) == 0) ++runs;
  if (runs > 1)
    out.push_back(
        fmt::format("The session was interrupted and resumed ({} runs of the sequencer).", runs));
  const std::string calibrated = DateOf(in.stored->created_utc);
  if (in.lab->lab)
    for (const LabInstrument& i : in.lab->lab->current_chain)
      if (i.due < calibrated)
        out.push_back("The instrument " + i.instrument +
                      " was used after its calibration was due (" + i.due + ").");
  if (!simulated && !in.details->temperature_c)
    out.push_back("The ambient temperature was not recorded.");
  for (const std::string& d : in.details->deviations) out.push_back(d);
  return out;
}

ordered_json LabelsPart(const IsoInputs& in, const std::optional<std::string>& simulated) {
  ordered_json j;
  j["simulated"] = simulated ? ordered_json(*simulated) : ordered_json();
  j["ideal_stand"] = StandTakenAsIdeal(*in.result);
  ordered_json warnings = ordered_json::array();
  if (simulated)
    warnings.push_back("SIMULATED: the data come from the " + *simulated +
                       ", not from a gyro on a stand; this is not a calibration.");
  if (StandTakenAsIdeal(*in.result))
    warnings.push_back(
        "Ideal stand: no stand passport was applied, so the stand's orientation errors and their "
        "uncertainty are not in these results (every stand line is 0).");
  if (!in.lab->lab)
    warnings.push_back(
        "No lab file: not for issue. Give a lab file (dtg-lab/1) to name the laboratory, "
        "its procedure, signatories and current-measurement chain, and to number the "
        "certificate.");
  j["warnings"] = warnings;
  return j;
}

ordered_json AuthorisationPart(const AppliedLab& lab) {
  ordered_json signatories = ordered_json::array();
  if (lab.lab)
    for (const LabSignatory& s : lab.lab->signatories)
      signatories.push_back({{"name", s.name}, {"role", s.role}});
  return {{"status", "draft"},
          {"signatory", nullptr},
          {"role", nullptr},
          {"signed_utc", nullptr},
          {"authorised_signatories", signatories},
          {"text",
           "DRAFT: not approved. The approval fills in the signatory, the role and the "
           "date."}};
}

}  // namespace

std::optional<std::string> SimulatedSource(const hw::SessionRecord& s,
                                           const std::vector<hw::EventRecord>& events) {
  if (s.backend == "sim") return "simulator (backend sim, stand " + s.stand_serial + ")";
  for (const hw::EventRecord& e : events)
    if (e.kind == "session" && e.message.find("DTG-STAND-EMU") != std::string::npos)
      return "emulator (backend " + s.backend + ", device DTG-STAND-EMU, stand " + s.stand_serial +
             ")";
  return std::nullopt;
}

void AddIsoContent(const IsoInputs& in, ordered_json* c) {
  ordered_json& j = *c;
  const std::optional<std::string> simulated = SimulatedSource(*in.session, in.events);
  const ResultSite site = SiteOf(in);
  const LabFile* lab = in.lab->lab ? &*in.lab->lab : nullptr;
  j["title"] = "Calibration certificate";
  j["status"] = "draft";
  j["for_issue"] = lab != nullptr && !simulated;
  j["not_for_issue"] = !lab        ? ordered_json("no lab file: not for issue")
                       : simulated ? ordered_json("simulated data: not for issue")
                                   : ordered_json();
  j["lab"] = LabPart(*in.lab);
  j["customer"] = CustomerPart(in);
  const CertificateDetails& d = *in.details;
  j["item"] = {{"description", "two-axis dynamically tuned gyroscope (DTG)"},
               {"model", TextOrNull(d.item_model)},
               {"serial", in.session->gyro_serial},
               {"owner_id", TextOrNull(d.owner_id)}};
  j["dates"] = {{"received", TextOrNull(d.received)},
                {"calibration_from", DateOf(in.session->created_utc)},
                {"calibration_to", DateOf(in.stored->created_utc)},
                {"issued", DateOf(in.issued_utc)}};
  j["procedure"] = {{"id", lab ? ordered_json(lab->procedure_id) : ordered_json()},
                    {"title", lab ? ordered_json(lab->procedure_title) : ordered_json()},
                    {"method", MethodName(in.result->method)},
                    {"method_text", MethodText(in.result->method)},
                    {"plan", in.session->plan_name}};
  j["conditions"] = ConditionsPart(in, site);
  j["uncertainty_statement"] =
      "The expanded uncertainty U is the standard uncertainty u multiplied by the coverage factor "
      "k = 2, which for a normal distribution corresponds to a coverage probability of about "
      "95 %. It was determined following JCGM 100:2008 (GUM); U has two significant digits and "
      "each value is rounded to U's last digit.";
  j["traceability"] = TraceabilityPart(in, site);
  j["deviations"] = DeviationsPart(in, simulated.has_value());
  j["statements"] = {
      "The results relate only to the item calibrated, as received, under the conditions stated.",
      "This certificate shall not be reproduced except in full without the written approval of "
      "the laboratory."};
  j["authorisation"] = AuthorisationPart(*in.lab);
  j["labels"] = LabelsPart(in, simulated);
}

}  // namespace dtg::report

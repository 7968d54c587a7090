#include "dtg/app/coefficients.h"

#include <Eigen/LU>
#include <cctype>
#include <cmath>

#include "dtg/app/coefficients_kalibr.h"
#include "dtg/app/output_paths.h"
#include "dtg/app/result_input.h"
#include "dtg/app/version.h"
#include "dtg/atomic_file.h"
#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "dtg/json_util.h"
#include "dtg/request_checks.h"
#include "dtg/text_number.h"
#include "dtg/units.h"

namespace dtg::app {

using ordered_json = nlohmann::ordered_json;

namespace {

// deg/h -> rad/s: every coefficient of the model is a rate per something.
constexpr double kRadSPerDegH = kDegToRad / kSecondsPerHour;

bool IsCIdentifier(const std::string& s) {
  if (s.empty() || s.size() > 31 || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

ordered_json Matrix(const Eigen::MatrixXd& m, double factor) {
  ordered_json rows = ordered_json::array();
  for (int i = 0; i < m.rows(); ++i) {
    ordered_json row = ordered_json::array();
    for (int k = 0; k < m.cols(); ++k) row.push_back(m(i, k) * factor);
    rows.push_back(row);
  }
  return rows;
}

ordered_json Vec2(const Eigen::Vector2d& v, double factor) {
  return {v(0) * factor, v(1) * factor};
}

// "deg/h/mA" in the other rate unit.
std::string InRateUnit(std::string unit, bool rad_s) {
  if (rad_s && unit.rfind("deg/h", 0) == 0) unit.replace(0, 5, "rad/s");
  return unit;
}

// One unit system's coefficients: names carry the unit (`K_deg_h_per_mA`, `K_rad_s_per_mA`).
ordered_json UnitSection(const Compensator& c, bool rad_s) {
  const double f = rad_s ? kRadSPerDegH : 1.0;
  const std::string u = rad_s ? "rad_s" : "deg_h", u2 = rad_s ? "rad2_s2" : "deg2_h2";
  const Eigen::Matrix2d K = c.parameters().K();
  ordered_json s;
  s["K_" + u + "_per_mA"] = Matrix(K, f);
  s["K_inv_mA_per_" + u] = Matrix(K.inverse(), 1.0 / f);
  s["Wn_" + u + "_per_g"] = Matrix(c.parameters().Wn(), f);
  s["wh_" + u + "_per_g2"] = c.parameters().wh_deg_h_g2 * f;
  ordered_json w0 = ordered_json::object();
  for (const std::string& start : c.starts()) w0[start] = Vec2(c.W0_deg_h(c.StartDrift(start)), f);
  s["w0_" + u] = w0;
  s["w0_turn_on_mean_" + u] = Vec2(c.W0_deg_h(c.MeanDrift()), f);
  if (const auto& scatter = c.TurnOnScatter_deg2_h2()) {
    s["w0_turn_on_spread_" + u] =
        Vec2(Eigen::Vector2d(std::sqrt((*scatter)(0, 0)), std::sqrt((*scatter)(1, 1))), f);
    s["w0_turn_on_scatter_" + u2] = Matrix(*scatter, f * f);
  } else {
    s["w0_turn_on_spread_" + u] = nullptr;
    s["w0_turn_on_scatter_" + u2] = nullptr;
  }
  if (c.covariance_labels().empty()) {
    s["covariance"] = nullptr;
  } else {
    ordered_json cov;
    cov["labels"] = c.covariance_labels();
    cov["units"] = ordered_json::array();
    for (const std::string& label : c.covariance_labels())
      cov["units"].push_back(InRateUnit(UnitOfParameter(label.substr(0, label.find('['))), rad_s));
    cov["entry_unit"] = "unit of the row's label x unit of the column's label";
    cov["matrix"] = Matrix(c.covariance(), f * f);
    s["covariance"] = cov;
  }
  return s;
}

ordered_json EstimateJson(const Estimate& e, const char* unit) {
  ordered_json j;
  j["value"] = e.value;
  j["sigma"] = e.sigma ? ordered_json(*e.sigma) : ordered_json(nullptr);
  j["unit"] = unit;
  j["fitted"] = e.fitted;
  return j;
}

ordered_json ValidityJson(const CoefficientsValidity& v) {
  auto text = [](const std::string& s) {
    return s.empty() ? ordered_json(nullptr) : ordered_json(s);
  };
  ordered_json j;
  j["gyro"] = v.gyro;
  j["result"] = v.source;
  j["method"] = v.method;
  j["session"] = text(v.session);
  j["archive"] = text(v.archive);
  j["passport"] = v.passport;
  j["site"] = v.site ? ResultSiteJson(*v.site) : ordered_json(nullptr);
  j["consistent"] = v.consistent ? ordered_json(*v.consistent) : ordered_json(nullptr);
  j["p_value"] = v.p_value ? ordered_json(*v.p_value) : ordered_json(nullptr);
  j["certificate_number"] = text(v.certificate_number);
  j["certificate_issued_utc"] = text(v.certificate_issued_utc);
  j["calibration_utc"] = text(v.calibration_utc);
  j["temperature"] = v.temperature;
  return j;
}

std::string PassportText(const CalibrationResult& r) {
  const std::optional<PassportReference>& p = r.provenance.passport;
  if (!p) return r.passport_deg ? "estimated with the fit" : "ideal stand";
  if (!p->file.empty()) return p->file + (p->stand.empty() ? "" : " (stand " + p->stand + ")");
  return p->archive + ": stand " + p->stand +
         (p->version ? " v" + std::to_string(*p->version) : std::string());
}

CoefficientsValidity ValidityOf(const CalibrationResult& r, const Compensator& c,
                                const std::string& source) {
  CoefficientsValidity v;
  v.source = source;
  v.gyro = c.gyro().id;
  v.method = MethodName(r.method);
  v.session = r.provenance.session;
  v.archive = r.provenance.archive;
  v.passport = PassportText(r);
  v.site = r.site;
  v.consistent = r.consistent;
  v.p_value = r.p_value;
  return v;
}

// The certificate's number and dates, once it is shown to certify this gyro's values.
void TakeCertificate(const std::string& path, const Compensator& c, CoefficientsValidity* v) {
  const nlohmann::json j = ReadJsonFile(path, "certificate");
  auto fail = [&](const std::string& why) {
    ThrowBadField("coefficients.certificate", path + ": " + why,
                  {"certificate", path, "dtg-certificate/1 of this result", "", {}});
  };
  if (!j.is_object() || !j.contains("format") || j["format"] != "dtg-certificate/1") {
    const std::string kind = DescribeDtgDocument(j.dump());
    fail("this is " + (kind.empty() ? std::string("no certificate") : kind) +
         "; a certificate is dtg-certificate/1");
  }
  const nlohmann::json& result = j.value("result", nlohmann::json::object());
  const std::string gyro = result.value("gyro_id", std::string());
  if (gyro != c.gyro().id) fail("certifies gyro '" + gyro + "', not '" + c.gyro().id + "'");
  // Every value the certificate shows must be the result's (the same stored doubles).
  auto same = [](double a, double b) {
    return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
  };
  for (const nlohmann::json& p : j.value("parameters", nlohmann::json::array())) {
    const std::string name = p.value("name", std::string());
    const Estimate* e = c.gyro().parameters.Find(name);
    if (!e || !p.contains("value") || !p["value"].is_number()) continue;
    if (!same(e->value, p["value"].get<double>()))
      fail("certifies " + name + " = " + FormatDouble(p["value"].get<double>()) +
           ", the result has " + FormatDouble(e->value) +
           ": it is the certificate of another "
           "result");
  }
  for (const nlohmann::json& d : j.value("drift", nlohmann::json::array())) {
    const auto it = c.gyro().drift_deg_h.find(d.value("start", std::string()));
    const std::string name = d.value("name", std::string());
    if (it == c.gyro().drift_deg_h.end() || !d.contains("value") || !d["value"].is_number())
      continue;
    for (const ParameterInfo& info : kStartDriftTable)
      if (name == info.name && !same(it->second[info.index].value, d["value"].get<double>()))
        fail("certifies " + name + "[" + it->first +
             "] = " + FormatDouble(d["value"].get<double>()) + ", the result has " +
             FormatDouble(it->second[info.index].value) +
             ": it is the certificate of another result");
  }
  v->certificate_number = j.value("certificate_number", std::string());
  v->certificate_issued_utc = j.value("issued_utc", std::string());
  v->calibration_utc = result.value("created_utc", std::string());
}

}  // namespace

void CoefficientsRequest::Validate() const {
  if (result.empty() && !result_value)
    ThrowBadField("request.result",
                  RequestField("result") + " is required: a dtg-calibration/1 result",
                  {"result", "", "", "", {}});
  if (format.empty())
    ThrowBadField("request.format",
                  RequestField("format") + " is required: c-header, yaml, json or kalibr",
                  {"format", "", "c-header, yaml, json, kalibr", "", {}});
  CheckOneOf("request.format", "format", format, {"c-header", "yaml", "json", "kalibr"});
  if (!IsCIdentifier(c_prefix))
    ThrowBadField("request.c_prefix",
                  RequestField("c_prefix") + "='" + Excerpt(c_prefix) +
                      "' is not a C identifier (letters, digits and _, not first a digit, at "
                      "most 31 characters)",
                  {"c_prefix", c_prefix, "[A-Za-z_][A-Za-z0-9_]*", "", {}});
  if (format == "kalibr" && allan.empty())
    ThrowBadField("request.allan",
                  RequestField("format", "kalibr") + " needs " + RequestField("allan") +
                      ": a dtg-allan/1 analysis of the gyro's samples, whose angle random walk "
                      "is the noise density",
                  {"allan", "", "dtg-allan/1", "", {{"allan", ""}}});
  CheckNeeds("request.allan", "allan", !allan.empty(), {{"format", "kalibr"}}, format == "kalibr");
  CheckOutputPaths({{"result", result}, {"certificate", certificate}, {"allan", allan}},
                   {{"out", out}});
}

ordered_json CoefficientsDocument(const Compensator& c, const CoefficientsValidity& v) {
  ordered_json d;
  d["format"] = "dtg-coefficients/1";
  d["software"] = kSoftwareVersion;
  d["model"] =
      "w = K J + w0 + Wn n + wh nz n: the rates of case x and y from the torquer currents J (mA) "
      "and the specific force n on the case (units of the local g); J = K^-1 (w - w0 - Wn n - "
      "wh nz n)";
  d["validity"] = ValidityJson(v);
  d["covariance_source"] = ParameterCovarianceSourceName(c.covariance_source());
  d["deg_h"] = UnitSection(c, false);
  d["rad_s"] = UnitSection(c, true);
  ordered_json params = ordered_json::object();
  for (const ParameterEstimates::ConstEntry& e : c.gyro().parameters.Entries())
    params[e.info.name] = EstimateJson(e.estimate, e.info.unit);
  d["parameters"] = params;
  ordered_json drift = ordered_json::object();
  for (const auto& [start, w0] : c.gyro().drift_deg_h)
    for (const ParameterInfo& info : kStartDriftTable)
      drift[start][info.name] = EstimateJson(w0[info.index], info.unit);
  d["drift"] = drift;
  return d;
}

namespace {

std::string YamlScalar(const ordered_json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_number_integer() || j.is_number_unsigned()) return j.dump();
  if (j.is_number()) return YamlFloat(j.get<double>());
  return j.dump();  // a JSON string is a YAML double-quoted scalar
}

bool IsFlow(const ordered_json& j) {
  if (!j.is_array()) return false;
  for (const ordered_json& e : j)
    if (e.is_object() || (e.is_array() && !IsFlow(e))) return false;
  return true;
}

std::string YamlFlow(const ordered_json& j) {
  if (!j.is_array()) return YamlScalar(j);
  std::string s = "[";
  for (std::size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + YamlFlow(j[i]);
  return s + "]";
}

std::string YamlKey(const std::string& key) {
  for (char c : key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return ordered_json(key).dump();
  return key;
}

void EmitYaml(const ordered_json& j, int indent, std::string* out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  for (const auto& [key, value] : j.items()) {
    *out += pad + YamlKey(key) + ":";
    if (value.is_object() && !value.empty()) {
      *out += "\n";
      EmitYaml(value, indent + 2, out);
    } else if (value.is_object()) {
      *out += " {}\n";
    } else if (value.is_array() && !value.empty() && value[0].is_array() && IsFlow(value)) {
      *out += "\n";  // a matrix: one flow row per line
      for (const ordered_json& row : value) *out += pad + "  - " + YamlFlow(row) + "\n";
    } else if (value.is_array() && !IsFlow(value)) {
      *out += "\n";
      for (const ordered_json& e : value) {
        *out += pad + "  -\n";
        EmitYaml(e, indent + 4, out);
      }
    } else {
      *out += " " + YamlFlow(value) + "\n";
    }
  }
}

}  // namespace

std::string CoefficientsYaml(const ordered_json& document) {
  std::string out =
      "# Compensation coefficients of a DTG (dtg-coefficients/1, docs/formats.md): the same "
      "document as the json format.\n";
  EmitYaml(document, 0, &out);
  return out;
}

CoefficientsOutcome Coefficients(const CoefficientsRequest& r) {
  r.Validate();
  const CalibrationResult result = RequestResult(r.result, r.result_value, "result");
  const std::string source = r.result.empty() ? "result" : r.result;
  const Compensator c(result, source, r.gyro);
  CoefficientsValidity v = ValidityOf(result, c, source);
  if (!r.certificate.empty()) TakeCertificate(r.certificate, c, &v);
  CoefficientsOutcome out;
  out.document = CoefficientsDocument(c, v);
  if (r.format == "json")
    out.text = out.document.dump(2) + "\n";
  else if (r.format == "yaml")
    out.text = CoefficientsYaml(out.document);
  else if (r.format == "c-header")
    out.text = CoefficientsCHeader(c, v, r.c_prefix);
  else
    out.text = KalibrImuYaml(result, c, v, ReadJsonFile(r.allan, "allan"), r.allan);
  if (!r.out.empty()) WriteFileAtomically(r.out, out.text);
  return out;
}

}  // namespace dtg::app

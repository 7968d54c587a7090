#include "dtg/report/certificate_dcc.h"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <vector>

namespace dtg::report {

namespace {

using ordered_json = nlohmann::ordered_json;

// An indented XML writer: elements of the dcc: and si: namespaces, text escaped.
class Xml {
 public:
  void Open(const std::string& tag, const std::string& attributes = "") {
    out_ += Indent() + "<" + tag + (attributes.empty() ? "" : " " + attributes) + ">\n";
    open_.push_back(tag);
  }
  void Close() {
    const std::string tag = open_.back();
    open_.pop_back();
    out_ += Indent() + "</" + tag + ">\n";
  }
  void Leaf(const std::string& tag, const std::string& text) {
    out_ += Indent() + "<" + tag + ">" + XmlEscape(text) + "</" + tag + ">\n";
  }
  // dcc:textType and dcc:richContentType: the text in one dcc:content (language en).
  void Text(const std::string& tag, const std::string& text) {
    Open(tag);
    out_ += Indent() + "<dcc:content lang=\"en\">" + XmlEscape(text) + "</dcc:content>\n";
    Close();
  }
  std::string Finish() { return std::move(out_); }

 private:
  std::string Indent() const { return std::string(2 * open_.size(), ' '); }
  std::string out_;
  std::vector<std::string> open_;
};

// The text of a JSON member, "" for null or missing.
std::string Str(const ordered_json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

// A dcc:notEmptyStringType: no leading or trailing blanks (the pattern [^\s]+(\s+[^\s]+)*).
std::string Trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// The DCC's conformity of a certificate decision; nullopt for INDETERMINATE (no statement).
std::optional<std::string> Conformity(const std::string& decision) {
  if (decision == "PASS") return "pass";
  if (decision == "FAIL") return "fail";
  if (decision == "CONDITIONAL PASS") return "conditionalPass";
  if (decision == "CONDITIONAL FAIL") return "conditionalFail";
  return std::nullopt;
}

// A parameter's unit in D-SI, and the factor its printed numbers are divided by to get there
// (the local g for the g-sensitive drifts; see the header).
struct DsiUnit {
  std::string unit;
  double divide_by = 1.0;
  int g_power = 0;
};

DsiUnit DsiUnitOf(const std::string& unit, double g_mps2) {
  if (unit == "deg/h/mA") return {"\\degree\\hour\\tothe{-1}\\milli\\ampere\\tothe{-1}", 1.0, 0};
  if (unit == "deg/h") return {"\\degree\\hour\\tothe{-1}", 1.0, 0};
  if (unit == "deg/h/g")
    return {"\\degree\\hour\\tothe{-1}\\metre\\tothe{-1}\\second\\tothe{2}", g_mps2, 1};
  if (unit == "deg/h/g^2")
    return {"\\degree\\hour\\tothe{-1}\\metre\\tothe{-2}\\second\\tothe{4}", g_mps2 * g_mps2, 2};
  if (unit == "mA") return {"\\milli\\ampere", 1.0, 0};
  return {unit, 1.0, 0};  // not reached by the parameter table's units
}

// A printed decimal divided by `d`: as printed when d = 1, else with 10 significant digits (more
// than the printed number has, so nothing is lost).
std::string Scaled(const std::string& printed, double d) {
  if (d == 1.0) return printed;
  return fmt::format("{:.10g}", std::stod(printed) / d);
}

void SoftwareList(Xml& x, const std::string& tag, const std::string& version) {
  x.Open(tag);
  x.Open("dcc:software");
  x.Text("dcc:name", "dtgcal");
  x.Leaf("dcc:release", Trimmed(version.substr(version.find(' ') + 1)));
  x.Leaf("dcc:type", "application");
  x.Text(
      "dcc:description",
      "calibration of two-axis dynamically tuned gyroscopes on a two-axis stand (" + version + ")");
  x.Close();
  x.Close();
}

void CoreData(Xml& x, const ordered_json& c) {
  const ordered_json& lab = c["lab"];
  const ordered_json& d = c["dates"];
  x.Open("dcc:coreData");
  const std::string country = Str(lab, "country");
  // ZZ: the code ISO 3166-1 leaves to users for "unknown", when the lab file names no country.
  x.Leaf("dcc:countryCodeISO3166_1", country.empty() ? "ZZ" : country);
  x.Leaf("dcc:usedLangCodeISO639_1", "en");
  x.Leaf("dcc:mandatoryLangCodeISO639_1", "en");
  x.Leaf("dcc:uniqueIdentifier", Trimmed(c["certificate_number"].get<std::string>()));
  x.Open("dcc:identifications");
  x.Open("dcc:identification");
  x.Leaf("dcc:issuer", "calibrationLaboratory");
  x.Leaf("dcc:value", c["status"] == "approved" ? "approved" : "draft");
  x.Text("dcc:name", "status of the certificate");
  x.Close();
  x.Close();
  if (d["received"].is_string()) x.Leaf("dcc:receiptDate", d["received"].get<std::string>());
  x.Leaf("dcc:beginPerformanceDate", d["calibration_from"].get<std::string>());
  x.Leaf("dcc:endPerformanceDate", d["calibration_to"].get<std::string>());
  x.Leaf("dcc:performanceLocation", "laboratory");
  x.Leaf("dcc:issueDate", d["issued"].get<std::string>());
  if (c.contains("amendment") && c["amendment"].is_object()) {
    x.Open("dcc:reportAmendedSubstituted");
    x.Leaf("dcc:typeOfChange", c["amendment"]["type"].get<std::string>());
    x.Leaf("dcc:replacedUniqueIdentifier", c["amendment"]["replaces"].get<std::string>());
    x.Close();
  }
  x.Close();
}

void Items(Xml& x, const ordered_json& item) {
  x.Open("dcc:items");
  x.Open("dcc:item");
  x.Text("dcc:name", item["description"].get<std::string>());
  const std::string model = Trimmed(Str(item, "model"));
  if (!model.empty()) x.Leaf("dcc:model", model);
  x.Open("dcc:identifications");
  x.Open("dcc:identification");
  x.Leaf("dcc:issuer", "manufacturer");
  x.Leaf("dcc:value", Trimmed(item["serial"].get<std::string>()));
  x.Text("dcc:name", "serial number");
  x.Close();
  const std::string owner = Trimmed(Str(item, "owner_id"));
  if (!owner.empty()) {
    x.Open("dcc:identification");
    x.Leaf("dcc:issuer", "owner");
    x.Leaf("dcc:value", owner);
    x.Text("dcc:name", "owner's identification");
    x.Close();
  }
  x.Close();
  x.Close();
  x.Close();
}

// A dcc:contactType: the name and, as its location, the address (or "not stated").
void Contact(Xml& x, const std::string& tag, const std::string& name, const std::string& address) {
  x.Open(tag);
  x.Text("dcc:name", name);
  x.Open("dcc:location");
  x.Text("dcc:further", address.empty() ? "address not stated" : address);
  x.Close();
  x.Close();
}

void Laboratory(Xml& x, const ordered_json& c) {
  const ordered_json& lab = c["lab"];
  x.Open("dcc:calibrationLaboratory");
  if (lab.is_object())
    Contact(x, "dcc:contact", Str(lab, "name"),
            Str(lab, "address") + "\nplace of calibration: " + Str(lab, "work_location"));
  else
    Contact(x, "dcc:contact", "not stated: no lab file (not for issue)", "");
  x.Leaf("dcc:cryptElectronicSignature", c["status"] == "approved" ? "true" : "false");
  x.Close();
}

void Persons(Xml& x, const ordered_json& c) {
  const ordered_json& a = c["authorisation"];
  const std::string operator_name = Trimmed(Str(c["session"], "operator"));
  x.Open("dcc:respPersons");
  if (c["status"] == "approved") {
    x.Open("dcc:respPerson");
    x.Open("dcc:person");
    x.Text("dcc:name", Str(a, "signatory"));
    x.Close();
    x.Text("dcc:description", "authorised the certificate on " + Str(a, "signed_utc") +
                                  " UTC with the electronic signature " + Str(a, "public_key"));
    x.Leaf("dcc:role", Trimmed(Str(a, "role")));
    x.Leaf("dcc:mainSigner", "true");
    x.Leaf("dcc:cryptElectronicSignature", "true");
    x.Close();
  }
  if (!operator_name.empty() || c["status"] != "approved") {
    x.Open("dcc:respPerson");
    x.Open("dcc:person");
    x.Text("dcc:name", operator_name.empty() ? "operator not recorded" : operator_name);
    x.Close();
    x.Leaf("dcc:role", "operator of the calibration");
    x.Leaf("dcc:mainSigner", "false");
    x.Close();
  }
  x.Close();
}

void Statement(Xml& x, const std::string& name, const std::string& declaration,
               std::optional<bool> traceable = std::nullopt,
               const std::vector<std::string>& references = {},
               const std::optional<std::string>& conformity = std::nullopt) {
  x.Open("dcc:statement");
  x.Text("dcc:name", name);
  if (traceable) x.Leaf("dcc:traceable", *traceable ? "true" : "false");
  for (const std::string& r : references)
    if (!Trimmed(r).empty()) x.Leaf("dcc:reference", Trimmed(r));
  x.Text("dcc:declaration", declaration);
  if (conformity) x.Leaf("dcc:conformity", *conformity);
  x.Close();
}

void Statements(Xml& x, const ordered_json& c) {
  x.Open("dcc:statements");
  const ordered_json& a = c["authorisation"];
  Statement(x, "status",
            c["status"] == "approved"
                ? "Approved by " + Str(a, "signatory") + " (" + Str(a, "role") + ") on " +
                      Str(a, "signed_utc") + " UTC."
                : Str(a, "text"));
  for (const ordered_json& w : c["labels"]["warnings"]) Statement(x, "label", w.get<std::string>());
  if (c.contains("amendment") && c["amendment"].is_object())
    Statement(x, "amendment", Str(c["amendment"], "text"));
  const ordered_json& sp = c["specification"];
  if (sp.is_object())
    Statement(x, "statement of conformity",
              "Conformity with the specification " + Str(sp, "name") + ": " + Str(sp, "decision") +
                  ". " + Str(sp["rule"], "text"),
              std::nullopt, {"ILAC-G8:09/2019"}, Conformity(Str(sp, "decision")));
  Statement(x, "uncertainty", c["uncertainty_statement"].get<std::string>(), std::nullopt,
            {"JCGM 100:2008 (GUM)"});
  for (const ordered_json& t : c["traceability"])
    Statement(x, "traceability: " + Str(t, "quantity"),
              Str(t, "value") + " (" + Str(t, "source") + ")", true);
  for (const ordered_json& d : c["deviations"])
    Statement(x, "deviation from the procedure", d.get<std::string>());
  if (c["deviations"].empty()) Statement(x, "deviation from the procedure", "none");
  for (const ordered_json& s : c["statements"]) Statement(x, "statement", s.get<std::string>());
  if (c["status"] == "approved")
    Statement(x, "electronic signature",
              "Signed with Ed25519 by " + Str(a, "signatory") + ", public key " +
                  Str(a, "public_key") + ": the detached signature " + Str(a, "signature_file") +
                  " covers the SHA-256 of this file and of the certificate's HTML, JSON and PDF; "
                  "check any copy with dtgcal verify.");
  x.Close();
}

void Methods(Xml& x, const ordered_json& c) {
  const ordered_json& p = c["procedure"];
  x.Open("dcc:usedMethods");
  x.Open("dcc:usedMethod");
  x.Text("dcc:name", p["id"].is_string() ? Str(p, "id") + ": " + Str(p, "title")
                                         : "procedure not stated: no lab file");
  x.Text("dcc:description",
         Str(p, "method") + ": " + Str(p, "method_text") + "; test plan " + Str(p, "plan"));
  x.Leaf("dcc:norm", "IEEE Std 813-1988");
  if (p["id"].is_string()) x.Leaf("dcc:reference", Trimmed(Str(p, "id")));
  x.Close();
  x.Close();
}

void Equipment(Xml& x, const ordered_json& c) {
  std::vector<const ordered_json*> chain;
  for (const ordered_json& t : c["traceability"])
    if (t["quantity"] == "torquer current" && t["value"] != "not stated") chain.push_back(&t);
  if (chain.empty()) return;
  x.Open("dcc:measuringEquipments");
  for (const ordered_json* t : chain) {
    x.Open("dcc:measuringEquipment");
    x.Text("dcc:name", Str(*t, "value"));
    x.Text("dcc:description", "measures the torquer currents; " + Str(*t, "source"));
    x.Close();
  }
  x.Close();
}

void Conditions(Xml& x, const ordered_json& c) {
  x.Open("dcc:influenceConditions");
  for (const ordered_json& l : c["conditions"]) {
    x.Open("dcc:influenceCondition");
    x.Text("dcc:name", Str(l, "quantity"));
    x.Text("dcc:description", Str(l, "source"));
    x.Open("dcc:data");
    if (l.contains("value_c")) {
      x.Open("dcc:quantity");
      x.Open("si:real");
      x.Leaf("si:value", fmt::format("{:g}", l["value_c"].get<double>()));
      x.Leaf("si:unit", "\\degreecelsius");
      x.Close();
      x.Close();
    } else {
      x.Text("dcc:text", Str(l, "value"));
    }
    x.Close();
    x.Close();
  }
  x.Close();
}

// One result: the parameter's printed value and U as a D-SI real, and its conformity.
void ResultOf(Xml& x, const ordered_json& l, double g_mps2, double k) {
  std::string name = Str(l, "name");
  if (l.contains("start")) name += " (start " + Str(l, "start") + ")";
  const DsiUnit u = DsiUnitOf(Str(l, "unit"), g_mps2);
  x.Open("dcc:result");
  x.Text("dcc:name", name);
  std::string description = Str(l, "ieee813");
  if (l["fitted"] == false) description += "; held, not fitted";
  const std::string U_text = Str(l, "U_text");
  description += "; as printed: " + Str(l, "value_text") +
                 (U_text.empty() ? std::string() : " +- " + U_text) + " " + Str(l, "unit");
  if (u.g_power > 0)
    description += fmt::format(" (g: the local gravity, {:.7g} m/s^2, the site's)", g_mps2);
  x.Text("dcc:description", description);
  x.Open("dcc:data");
  x.Open("dcc:quantity");
  x.Open("si:real");
  x.Leaf("si:label", name);
  x.Leaf("si:value", Scaled(Str(l, "value_text"), u.divide_by));
  x.Leaf("si:unit", u.unit);
  if (!U_text.empty()) {
    x.Open("si:measurementUncertaintyUnivariate");
    x.Open("si:expandedMU");
    x.Leaf("si:valueExpandedMU", Scaled(U_text, u.divide_by));
    x.Leaf("si:coverageFactor", fmt::format("{:g}", k));
    x.Leaf("si:coverageProbability", "0.95");
    x.Leaf("si:distribution", "normal");
    x.Close();
    x.Close();
  }
  x.Close();
  if (l.contains("spec")) {
    const ordered_json& s = l["spec"];
    x.Open("dcc:measurementMetaData");
    x.Open("dcc:metaData");
    x.Text("dcc:name", "statement of conformity");
    x.Text("dcc:declaration",
           fmt::format("{} against the tolerance limits [{:g}, {:g}] {} (nominal {:g} +- {:g})",
                       Str(s, "decision"), s["low"].get<double>(), s["high"].get<double>(),
                       Str(l, "unit"), s["nominal"].get<double>(), s["tolerance"].get<double>()));
    if (const auto conformity = Conformity(Str(s, "decision")))
      x.Leaf("dcc:conformity", *conformity);
    x.Close();
    x.Close();
  }
  x.Close();
  x.Close();
  x.Close();
}

void Results(Xml& x, const ordered_json& c) {
  const ordered_json& site = c["session"]["site"];
  // The local g the g-sensitive drifts are per; 9.80665 (standard gravity) only for a result
  // stored without its site's g.
  const double g = site.is_object() && site.contains("g_mps2") && site["g_mps2"].is_number()
                       ? site["g_mps2"].get<double>()
                       : 9.80665;
  const double k = c["coverage_factor"].get<double>();
  x.Open("dcc:measurementResults");
  x.Open("dcc:measurementResult");
  x.Text("dcc:name", "Calibration of the gyro " + Str(c["item"], "serial") +
                         ": the parameters of seed eq. 2 and each start's turn-on drift");
  x.Text("dcc:description", "session " + Str(c["session"], "name") + ", result " +
                                c["result"]["id"].dump() + ", method " +
                                Str(c["procedure"], "method"));
  Methods(x, c);
  SoftwareList(x, "dcc:usedSoftware", c["software_version"].get<std::string>());
  Equipment(x, c);
  Conditions(x, c);
  x.Open("dcc:results");
  for (const ordered_json* list : {&c["parameters"], &c["drift"]})
    for (const ordered_json& l : *list) ResultOf(x, l, g, k);
  x.Close();
  x.Open("dcc:measurementMetaData");
  x.Open("dcc:metaData");
  x.Text("dcc:name", "measurements");
  x.Text("dcc:declaration",
         "SHA-256 " + Str(c["measurements"], "sha256") + ": " + Str(c["measurements"], "how"));
  x.Close();
  const ordered_json& k2 = c["consistency"];
  x.Open("dcc:metaData");
  x.Text("dcc:name", "consistency test");
  x.Text("dcc:declaration",
         fmt::format("test {}, chi2 {}, degrees of freedom {}, p-value {}", k2["test"].dump(),
                     k2["chi2"].dump(), k2["dof"].dump(), k2["p_value"].dump()));
  if (k2["consistent"].is_boolean())
    x.Leaf("dcc:valid", k2["consistent"].get<bool>() ? "true" : "false");
  x.Close();
  x.Close();
  x.Close();
  x.Close();
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(ch) >= 0x20 || ch == '\t' || ch == '\n') out += ch;
    }
  }
  return out;
}

std::string CertificateDcc(const ordered_json& c) {
  Xml x;
  x.Open("dcc:digitalCalibrationCertificate",
         fmt::format(
             "xmlns:dcc=\"{}\" xmlns:si=\"{}\" "
             "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
             "xsi:schemaLocation=\"{} https://ptb.de/dcc/v{}/dcc.xsd\" schemaVersion=\"{}\"",
             kDccNamespace, kDsiNamespace, kDccNamespace, kDccSchemaVersion, kDccSchemaVersion));
  x.Open("dcc:administrativeData");
  SoftwareList(x, "dcc:dccSoftware", c["software_version"].get<std::string>());
  CoreData(x, c);
  Items(x, c["item"]);
  Laboratory(x, c);
  Persons(x, c);
  const ordered_json& cu = c["customer"];
  if (cu.is_object())
    Contact(x, "dcc:customer", Str(cu, "name"), Str(cu, "address"));
  else
    Contact(x, "dcc:customer", "customer not stated", "");
  Statements(x, c);
  x.Close();
  Results(x, c);
  x.Close();
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + x.Finish();
}

}  // namespace dtg::report

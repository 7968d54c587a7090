#include "dtg/report/certificate_html.h"

#include <fmt/format.h>

#include "dtg/report/noise_table.h"

namespace dtg::report {

namespace {

using ordered_json = nlohmann::ordered_json;

// Rows and figures are never split across pages; each table's head repeats on the next page.
constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Arial, sans-serif; font-size: 9.5pt; color: #111; margin: 0; }
@media screen { body { margin: 8mm; max-width: 190mm; } }
h1 { font-size: 17pt; margin: 0 0 1mm 0; }
h2 { font-size: 11.5pt; margin: 4.5mm 0 1.5mm 0; border-bottom: 1px solid #888;
     break-after: avoid; page-break-after: avoid; }
table { border-collapse: collapse; width: 100%; margin-bottom: 2mm; }
thead { display: table-header-group; }
tr, .figure, .keep, .banner, .signature { break-inside: avoid; page-break-inside: avoid; }
th, td { border: 1px solid #bbb; padding: 0.8mm 1.4mm; text-align: left; vertical-align: top; }
th { background: #eef1f5; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.term { font-size: 8.5pt; }
table.meta th { width: 28%; }
table.corr td, table.corr th { font-size: 8pt; padding: 0.5mm 0.8mm; }
.banner { border: 2px solid #b00; background: #fde8e8; color: #900; font-size: 11pt;
          font-weight: bold; padding: 2mm 3mm; margin: 2mm 0; }
.banner.warn { border-color: #9a6500; background: #fff4dc; color: #6b4600; }
.labhead { font-size: 9pt; color: #333; margin-bottom: 2mm; }
.labhead b { font-size: 11pt; color: #111; }
.PASS { color: #0a6b2b; font-weight: bold; }
.CONDITIONAL-PASS { color: #4d7a00; font-weight: bold; }
.CONDITIONAL-FAIL { color: #b35a00; font-weight: bold; }
.FAIL { color: #b00; font-weight: bold; }
.INDETERMINATE { color: #9a6500; font-weight: bold; }
.figure svg { width: 100%; height: auto; }
.note { font-size: 8.5pt; color: #333; }
.signature td { height: 11mm; }
code { font-size: 7.5pt; word-break: break-all; }
.watermark { position: fixed; top: 42%; left: -15%; width: 130%; text-align: center;
             font-size: 92pt; font-weight: bold; color: rgba(190, 0, 0, 0.13);
             transform: rotate(-33deg); z-index: 10; pointer-events: none; }
)css";

std::string T(const ordered_json& j) { return HtmlText(j); }

// The print's margin boxes: the lab (or the missing-lab mark) and the number with "page x of y"
// above; the draft mark (or the approval), the simulated mark and the software below, on every
// page.
std::string PageRule(const ordered_json& c) {
  const ordered_json& lab = c["lab"];
  const std::string head =
      lab.is_object() ? lab["name"].get<std::string>() : c["not_for_issue"].get<std::string>();
  const std::string simulated =
      c["labels"]["simulated"].is_string() ? "SIMULATED: not a calibration of a real gyro" : "";
  const std::string status = c["status"] == "draft"
                                 ? std::string("DRAFT: not approved")
                                 : "APPROVED " + c["dates"]["issued"].get<std::string>();
  // The draft mark in red; the approval in the results' green.
  const char* status_colour = c["status"] == "draft" ? "#b00" : "#0a6b2b";
  return fmt::format(
      "@page {{ size: A4; margin: 17mm 12mm 15mm 12mm;\n"
      "  @top-left {{ content: \"{}\"; font-size: 8pt; color: #333; }}\n"
      "  @top-right {{ content: \"Certificate {} \\2014  page \" counter(page) \" of \" "
      "counter(pages); font-size: 8pt; }}\n"
      "  @bottom-left {{ content: \"{}\"; font-size: 8pt; color: {}; font-weight: bold; }}\n"
      "  @bottom-center {{ content: \"{}\"; font-size: 8pt; color: #b00; font-weight: bold; }}\n"
      "  @bottom-right {{ content: \"{}\"; font-size: 7pt; color: #555; }}\n}}\n",
      CssString(head), CssString(c["certificate_number"].get<std::string>()), CssString(status),
      status_colour, CssString(simulated), CssString(c["software_version"].get<std::string>()));
}

std::string Banners(const ordered_json& c) {
  std::string h;
  if (!c["banner"].is_null())
    h += "<div class=\"banner\" id=\"banner\">" + T(c["banner"]) + "</div>\n";
  if (c.contains("amendment") && c["amendment"].is_object())
    h += "<div class=\"banner warn\" id=\"amendment\">" + T(c["amendment"]["text"]) + "</div>\n";
  const ordered_json& labels = c["labels"];
  for (const ordered_json& w : labels["warnings"]) {
    const std::string text = w.get<std::string>();
    const char* id = text.rfind("SIMULATED", 0) == 0     ? "simulated"
                     : text.rfind("Ideal stand", 0) == 0 ? "ideal-stand"
                                                         : "not-for-issue";
    h += std::string("<div class=\"banner") + (std::string(id) == "ideal-stand" ? " warn" : "") +
         "\" id=\"" + id + "\">" + HtmlEscape(text) + "</div>\n";
  }
  return h;
}

std::string Multiline(const ordered_json& j) {
  std::string s = T(j), out;
  for (char ch : s) out += ch == '\n' ? std::string("<br>") : std::string(1, ch);
  return out;
}

std::string LabAndCustomer(const ordered_json& c) {
  const ordered_json& lab = c["lab"];
  const ordered_json& cu = c["customer"];
  const std::string none = "<i>not stated: no lab file</i>";
  const bool has_lab = lab.is_object();
  return "<h2>1. Laboratory and customer</h2>\n" +
         MetaTable({{"calibration laboratory", has_lab ? T(lab["name"]) : none, "lab-name"},
                    {"address", has_lab ? Multiline(lab["address"]) : none, "lab-address"},
                    {"accreditation", has_lab ? T(lab["accreditation"]) : none, "accreditation"},
                    {"place of calibration", has_lab ? Multiline(lab["work_location"]) : none,
                     "work-location"},
                    {"customer", cu.is_object() ? T(cu["name"]) : "<i>not stated</i>", "customer"},
                    {"customer's address",
                     cu.is_object() ? Multiline(cu["address"]) : "<i>not stated</i>",
                     "customer-address"}});
}

std::string ItemDatesMethod(const ordered_json& c) {
  const ordered_json& it = c["item"];
  const ordered_json& d = c["dates"];
  const ordered_json& p = c["procedure"];
  const ordered_json& s = c["session"];
  auto stated = [](const ordered_json& j) { return j.is_null() ? "<i>not stated</i>" : T(j); };
  std::string calibration = T(d["calibration_from"]);
  if (d["calibration_to"] != d["calibration_from"]) calibration += " to " + T(d["calibration_to"]);
  std::string h = "<h2>2. Item calibrated</h2>\n";
  h += MetaTable({{"description", T(it["description"]), "item-description"},
                  {"model", stated(it["model"]), "item-model"},
                  {"serial number", T(it["serial"]), "item-serial"},
                  {"owner's identification", stated(it["owner_id"]), "item-owner-id"}});
  h += "<h2>3. Dates</h2>\n";
  h += MetaTable(
      {{"receipt of the item", stated(d["received"]), "date-received"},
       {"calibration", calibration + " (measurement and evaluation, UTC)", "date-calibration"},
       {"issue of this certificate", T(d["issued"]), "date-issued"}});
  h += "<h2>4. Method and procedure</h2>\n";
  h += MetaTable(
      {{"procedure",
        p["id"].is_null() ? "<i>not stated: no lab file</i>" : T(p["id"]) + ": " + T(p["title"]),
        "procedure"},
       {"method", T(p["method"]) + ": " + T(p["method_text"]), "method"},
       {"test plan", T(p["plan"]), ""},
       {"operator", s["operator"] == "" ? std::string("<i>not recorded</i>") : T(s["operator"]),
        "operator"},
       {"session", T(s["name"]) + " (" + T(s["state"]) + ", backend " + T(s["backend"]) + ")", ""},
       {"software",
        "acquisition " + T(s["acquisition_software"]) + "; evaluation and report " +
            T(c["software_version"]),
        ""}});
  return h;
}

// A quantity / value / source table (conditions, traceability).
std::string QuantityTable(const ordered_json& lines, const std::string& id) {
  std::string h = "<table class=\"params\" id=\"" + id +
                  "\"><thead><tr><th>quantity</th><th>value</th><th>source</th></tr></thead>\n"
                  "<tbody>\n";
  for (const ordered_json& l : lines)
    h += "<tr><td>" + T(l["quantity"]) + "</td><td>" + T(l["value"]) + "</td><td>" +
         T(l["source"]) + "</td></tr>\n";
  return h + "</tbody></table>\n";
}

std::string Results(const ordered_json& c) {
  const bool with_spec = !c["specification"].is_null();
  std::string h = "<h2>6. Results</h2>\n";
  if (with_spec) {
    const ordered_json& sp = c["specification"];
    const std::string d = sp["decision"];
    h += "<p>Conformity with the specification " + T(sp["name"]) + " (" + T(sp["file"]) +
         "): <span class=\"" + DecisionClass(d) + "\" id=\"decision\">" + d +
         "</span> under the decision rule " + T(sp["rule"]["name"]) + "</p>\n";
  }
  h += "<p class=\"note\">Gyro parameters of seed eq. 2, with the standard uncertainty u and the "
       "expanded uncertainty U.</p>\n";
  h += ResultTable(c["parameters"], false, with_spec, "results");
  if (!c["drift"].empty()) {
    h += "<p class=\"note\">Turn-on drift of each start (one turn-on of the gyro each).</p>\n";
    h += ResultTable(c["drift"], true, with_spec, "drift");
  }
  h += "<p class=\"keep\" id=\"uncertainty-statement\">" + T(c["uncertainty_statement"]) + "</p>\n";
  if (with_spec)
    h += "<p class=\"keep\" id=\"decision-rule\">" + T(c["specification"]["rule"]["text"]) + " (" +
         T(c["specification"]["rule"]["source"]) + ")</p>\n";
  return h;
}

std::string Budget(const ordered_json& c) {
  const std::string table =
      BudgetTable(c["parameters"], c["drift"], c["labels"]["ideal_stand"].get<bool>());
  std::string h = "<h2>7. Uncertainty budget</h2>\n";
  h += table.empty() ? "<p>The result carries no budget lines.</p>\n" : table;
  if (c.contains("drift_walk"))
    h += "<p class=\"note\" id=\"drift-walk\">Drift random walk (the budget's drift line): " +
         T(c["drift_walk"]["text"]) + ".</p>\n";
  return h;
}

std::string DeviationsStatementsSignature(const ordered_json& c) {
  std::string h = "<h2>9. Deviations from the procedure</h2>\n<ul id=\"deviations\">\n";
  for (const ordered_json& d : c["deviations"]) h += "<li>" + T(d) + "</li>\n";
  if (c["deviations"].empty()) h += "<li>none</li>\n";
  h += "</ul>\n<h2>10. Statements</h2>\n";
  const ordered_json& st = c["statements"];
  h += "<p class=\"keep\" id=\"statement-item\"><b>" + T(st[0]) + "</b></p>\n";
  for (std::size_t k = 1; k < st.size(); ++k) h += "<p class=\"keep\">" + T(st[k]) + "</p>\n";
  const ordered_json& a = c["authorisation"];
  std::string allowed;
  for (const ordered_json& s : a["authorised_signatories"])
    allowed += (allowed.empty() ? "" : "; ") + T(s["name"]) + " (" + T(s["role"]) + ")";
  h += "<h2>11. Authorisation</h2>\n<div class=\"signature keep\" id=\"authorisation\">\n";
  h += "<p><b>" + T(a["text"]) + "</b></p>\n";
  h += MetaTable(
      {{"authorised by (name)", T(a["signatory"]) == "-" ? "" : T(a["signatory"]), "signatory"},
       {"function", T(a["role"]) == "-" ? "" : T(a["role"]), "signatory-role"},
       {"date", T(a["signed_utc"]) == "-" ? "" : T(a["signed_utc"]), "signed"},
       {"signature",
        a["status"] == "approved"
            ? "electronic signature, " + T(a["signature_algorithm"]) + ", key <code>" +
                  T(a["public_key"]) + "</code>; the signature is " + T(a["signature_file"]) +
                  " (check any copy with dtgcal verify)"
            : std::string(),
        "signature"}},
      "signature-block");
  h += "<p class=\"note\">Authorised signatories of the laboratory: " +
       (allowed.empty() ? std::string("<i>none: no lab file</i>") : allowed) + ".</p>\n</div>\n";
  return h;
}

std::string Annex(const ordered_json& c, const ReportFigures& figures) {
  const ordered_json& k = c["consistency"];
  std::string h;
  const std::string corr = CorrelationTable(c["covariance"]);
  if (!corr.empty()) h += "<h2>Annex A. Correlations of the parameters</h2>\n" + corr;
  h += "<h2>Annex B. Consistency test</h2>\n";
  h += MetaTable({{"test", T(k["test"]), ""},
                  {"chi2", T(k["chi2"]), ""},
                  {"degrees of freedom", T(k["dof"]), ""},
                  {"p-value", T(k["p_value"]), ""},
                  {"consistent", T(k["consistent"]), ""}});
  h += "<h2>Annex C. Measurements</h2>\n";
  h += MetaTable({{"measurements SHA-256",
                   "<code id=\"sha256\">" + T(c["measurements"]["sha256"]) + "</code><br>" +
                       T(c["measurements"]["rows"]) + " rows; " + T(c["measurements"]["how"]),
                   ""},
                  {"result",
                   T(c["result"]["id"]) + ", stored " + T(c["result"]["created_utc"]) +
                       " UTC, passport " + T(c["result"]["passport"]),
                   ""}});
  h += HistorySection(c["history"], figures.history_svg);
  h += "<h2>Annex E. Residuals per position</h2>\n<div class=\"figure\" id=\"residuals\">" +
       figures.residuals_svg + "</div>\n";
  h += "<h2>Annex F. Allan deviation of the session's samples</h2>\n";
  h += figures.allan_svg.empty()
           ? "<p>No series long enough for an Allan curve.</p>\n"
           : "<div class=\"figure\" id=\"allan\">" + figures.allan_svg + "</div>\n";
  h += NoiseTableHtml(c.value("allan_noise", nlohmann::ordered_json::array()));
  return h;
}

}  // namespace

std::string CssString(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '\\' || ch == '"')
      out += std::string("\\") + ch;
    else if (ch == '\n' || ch == '\r')
      out += ' ';
    else if (ch == '<')
      out += "\\3C ";  // "</style>" in a name must not end the style element
    else
      out += ch;
  }
  return out;
}

std::string CertificateHtml(const ordered_json& c, const ReportFigures& figures) {
  const ordered_json& lab = c["lab"];
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += "<title>" + T(c["title"]) + " " + T(c["certificate_number"]) + "</title>\n";
  h += "<style>" + PageRule(c) + kStyle + "</style></head><body>\n";
  if (c["labels"]["simulated"].is_string())
    h += "<div class=\"watermark\" id=\"watermark\" aria-hidden=\"true\">SIMULATED</div>\n";
  if (lab.is_object())
    h += "<div class=\"labhead\"><b>" + T(lab["name"]) + "</b><br>" + Multiline(lab["address"]) +
         (lab["accreditation"].is_string() ? "<br>Accreditation: " + T(lab["accreditation"]) : "") +
         "</div>\n";
  h += "<h1 id=\"title\">" + T(c["title"]) + (c["status"] == "draft" ? " (DRAFT)" : "") + "</h1>\n";
  h += "<p>Certificate number <b id=\"certificate-number\">" + T(c["certificate_number"]) +
       "</b>, issued " + T(c["dates"]["issued"]) + " by " + T(c["software_version"]) + "</p>\n";
  h += Banners(c);
  h += LabAndCustomer(c);
  h += ItemDatesMethod(c);
  h += "<h2>5. Measurement conditions</h2>\n" + QuantityTable(c["conditions"], "conditions");
  h += Results(c);
  h += Budget(c);
  h += "<h2>8. Traceability</h2>\n<p class=\"note\">The input quantities of the model and the "
       "references they are traceable to.</p>\n" +
       QuantityTable(c["traceability"], "traceability");
  h += DeviationsStatementsSignature(c);
  h += Annex(c, figures);
  h += "</body></html>\n";
  return h;
}

}  // namespace dtg::report

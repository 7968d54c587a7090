#include "dtg/report/certificate_html.h"

#include <fmt/format.h>

#include <cmath>

namespace dtg::report {

namespace {

using ordered_json = nlohmann::ordered_json;

constexpr const char* kStyle = R"css(
@page { size: A4; margin: 14mm 12mm; }
body { font-family: "DejaVu Sans", Arial, sans-serif; font-size: 10pt; color: #111; margin: 0; }
@media screen { body { margin: 8mm; max-width: 200mm; } }
h1 { font-size: 17pt; margin: 0 0 2mm 0; }
h2 { font-size: 12pt; margin: 5mm 0 2mm 0; border-bottom: 1px solid #888; break-after: avoid; }
table { border-collapse: collapse; width: 100%; margin-bottom: 2mm; }
th, td { border: 1px solid #bbb; padding: 1mm 1.5mm; text-align: left; vertical-align: top; }
th { background: #eef1f5; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.meta th { width: 30%; }
.banner { border: 3px solid #b00; background: #fde8e8; color: #900; font-size: 16pt;
          font-weight: bold; text-align: center; padding: 4mm; margin: 3mm 0; }
.PASS { color: #0a6b2b; font-weight: bold; }
.FAIL { color: #b00; font-weight: bold; }
.INDETERMINATE { color: #9a6500; font-weight: bold; }
.budget { font-size: 8.5pt; color: #333; }
.figure svg { width: 100%; height: auto; }
.figure { page-break-inside: avoid; }
.note { font-size: 8.5pt; color: #333; }
code { font-size: 8pt; }
)css";

std::string Text(const ordered_json& j) {
  if (j.is_null()) return "-";
  if (j.is_string()) return HtmlEscape(j.get<std::string>());
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  if (j.is_number()) return fmt::format("{:.6g}", j.get<double>());
  return HtmlEscape(j.dump());
}

// A standard uncertainty for reading: two significant digits (the JSON keeps every digit).
std::string Uncertainty(const ordered_json& u) {
  return u.is_number() ? fmt::format("{:.2g}", u.get<double>()) : "-";
}

std::string MetaRow(const std::string& label, const std::string& html) {
  return "<tr><th>" + HtmlEscape(label) + "</th><td>" + html + "</td></tr>\n";
}

std::string ParameterRows(const ordered_json& lines, bool with_start, bool with_spec) {
  std::string out;
  for (const ordered_json& l : lines) {
    out += "<tr>";
    if (with_start) out += "<td>" + Text(l["start"]) + "</td>";
    out += "<td><b>" + Text(l["name"]) + "</b></td><td>" + Text(l["ieee813"]) + "</td>";
    out += "<td class=\"num\">" + Text(l["value_text"]) + "</td>";
    out += "<td class=\"num\">" + Uncertainty(l["u"]) + "</td>";
    out += "<td class=\"num\">" + (l["U_text"].is_null() ? std::string("-") : Text(l["U_text"])) +
           "</td>";
    out += "<td>" + Text(l["unit"]) + (l["fitted"] == false ? " (held, not fitted)" : "") + "</td>";
    std::string budget;
    if (l.contains("budget"))
      for (const ordered_json& b : l["budget"])
        budget += (budget.empty() ? "" : "<br>") + Text(b["source"]) + ": u " +
                  Uncertainty(b["u"]) + ", U " + Text(b["U_text"]);
    out += "<td class=\"budget\">" + (budget.empty() ? std::string("-") : budget) + "</td>";
    if (with_spec) {
      if (l.contains("spec")) {
        const ordered_json& s = l["spec"];
        const std::string d = s["decision"];
        out += fmt::format("<td class=\"num\">{} &plusmn; {}</td><td class=\"{}\">{}</td>",
                           Text(s["nominal"]), Text(s["tolerance"]), d, d);
      } else {
        out += "<td>-</td><td>-</td>";
      }
    }
    out += "</tr>\n";
  }
  return out;
}

std::string ParameterTable(const ordered_json& lines, bool with_start, bool with_spec) {
  std::string head = "<table class=\"params\"><tr>";
  if (with_start) head += "<th>start</th>";
  head +=
      "<th>parameter</th><th>IEEE Std 813 name</th><th>value</th><th>u</th><th>U (k = 2)</th>"
      "<th>unit</th><th>budget (standard u, expanded U)</th>";
  if (with_spec) head += "<th>specification</th><th>decision</th>";
  return head + "</tr>\n" + ParameterRows(lines, with_start, with_spec) + "</table>\n";
}

std::string SiteText(const ordered_json& site) {
  if (!site.is_object()) return "-";
  return fmt::format("latitude {} deg, height {} m, g {} m/s^2 ({})", Text(site["latitude_deg"]),
                     Text(site.value("height_m", ordered_json())),
                     Text(site.value("g_mps2", ordered_json())),
                     Text(site.value("g_source", ordered_json())));
}

// The covariance of the parameters as correlation coefficients (the sigmas are in the tables
// above): what couples them, two decimals.
std::string CorrelationSection(const ordered_json& cov) {
  if (!cov.is_object() || !cov.contains("matrix")) return "";
  const ordered_json& m = cov["matrix"];
  const ordered_json& labels = cov["labels"];
  std::string h = "<h2>Correlations of the parameters</h2>\n";
  h += "<p class=\"note\">From the result's covariance (in the JSON twin with its units): "
       "r = C<sub>ij</sub> / (u<sub>i</sub> u<sub>j</sub>).</p>\n";
  h += "<table class=\"params budget\" id=\"correlation\"><tr><th></th>";
  for (const auto& l : labels) h += "<th>" + Text(l) + "</th>";
  h += "</tr>\n";
  for (std::size_t i = 0; i < m.size(); ++i) {
    h += "<tr><th>" + Text(labels[i]) + "</th>";
    for (std::size_t j = 0; j < m.size(); ++j) {
      const double d = std::sqrt(m[i][i].get<double>() * m[j][j].get<double>());
      h += "<td class=\"num\">" +
           (d > 0 ? fmt::format("{:.2f}", m[i][j].get<double>() / d) : std::string("-")) + "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</table>\n";
}

std::string SpreadRow(const std::string& label, const ordered_json& l) {
  return "<tr><td>" + HtmlEscape(label) + "</td><td class=\"num\">" + Text(l["n"]) +
         "</td><td class=\"num\">" + fmt::format("{:.4f}", l["mean"].get<double>()) +
         "</td><td class=\"num\">" + Uncertainty(l["sd"]) + "</td><td>" + Text(l["unit"]) +
         "</td></tr>\n";
}

// The gyro's history: the figure, then the turn-on to turn-on repeatability (Table 2's "mean, std
// over starts").
std::string HistorySection(const ordered_json& history, const std::string& svg) {
  if (!history.is_object()) return "";
  std::string h = "<h2>History of the gyro</h2>\n";
  h += "<p>" + Text(ordered_json(history["results"].size())) +
       " result(s) of this gyro in the archive, oldest first; this result (" +
       Text(history["this_result"]) + ") in red; bars &plusmn;U.</p>\n";
  if (!svg.empty()) h += "<div class=\"figure\" id=\"history\">" + svg + "</div>\n";
  const ordered_json& r = history["repeatability"];
  h += "<table class=\"params\" id=\"repeatability\"><tr><th>turn-on to turn-on</th><th>n</th>"
       "<th>mean</th><th>standard deviation</th><th>unit</th></tr>\n";
  for (const auto& [name, l] : r["turn_on"].items()) h += SpreadRow(name + ", every start", l);
  for (const auto& [start, lines] : r["by_start"].items())
    for (const auto& [name, l] : lines.items()) h += SpreadRow(name + ", start " + start, l);
  for (const auto& [name, l] : r["parameters"].items()) h += SpreadRow(name + ", per result", l);
  return h + "</table>\n";
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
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
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string CertificateHtml(const ordered_json& c, const ReportFigures& figures) {
  const ordered_json& s = c["session"];
  const ordered_json& r = c["result"];
  const ordered_json& k = c["consistency"];
  const bool with_spec = !c["specification"].is_null();
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += "<title>Calibration certificate " + Text(c["certificate_number"]) + "</title>\n";
  h += std::string("<style>") + kStyle + "</style></head><body>\n";
  h += "<h1>Calibration certificate</h1>\n";
  h += "<p>Certificate number <b id=\"certificate-number\">" + Text(c["certificate_number"]) +
       "</b>, issued " + Text(c["issued_utc"]) + " UTC by " + Text(c["software_version"]) +
       "</p>\n";
  if (!c["banner"].is_null())
    h += "<div class=\"banner\" id=\"banner\">" + Text(c["banner"]) + "</div>\n";
  if (with_spec) {
    const ordered_json& sp = c["specification"];
    const std::string d = sp["decision"];
    h += "<p>Conformity with the specification " + Text(sp["name"]) + " (" + Text(sp["file"]) +
         "): <span class=\"" + d + "\" id=\"decision\">" + d + "</span></p>\n";
  }
  h += "<h2>Item, stand and conditions</h2>\n<table class=\"meta\">\n";
  h += MetaRow("gyro", Text(s["gyro"]) + " (result gyro id " + Text(r["gyro_id"]) + ")");
  h += MetaRow("stand", Text(s["stand"]));
  h += MetaRow("stand passport used", Text(r["passport"]));
  h += MetaRow("site", SiteText(s["site"]));
  h += MetaRow("test plan", Text(s["plan"]));
  h += MetaRow("method", Text(r["method"]));
  h += MetaRow("operator", Text(s["operator"]));
  h += MetaRow("session", Text(s["name"]) + " in " + Text(s["archive"]) + " (" + Text(s["state"]) +
                              ", backend " + Text(s["backend"]) + ")");
  h += MetaRow("session created (UTC)", Text(s["created_utc"]));
  h += MetaRow("result stored (UTC)", Text(r["created_utc"]) + ", result " + Text(r["id"]));
  h += MetaRow("software", "acquisition " + Text(s["acquisition_software"]) + "; report " +
                               Text(c["software_version"]));
  h += MetaRow("measurements SHA-256", "<code id=\"sha256\">" + Text(c["measurements"]["sha256"]) +
                                           "</code><br>" + Text(c["measurements"]["rows"]) +
                                           " rows; " + Text(c["measurements"]["how"]));
  h += "</table>\n";
  h += "<h2>Gyro parameters</h2>\n" + ParameterTable(c["parameters"], false, with_spec);
  if (!c["drift"].empty())
    h += "<h2>Turn-on drift per start</h2>\n" + ParameterTable(c["drift"], true, with_spec);
  h += "<p class=\"note\">u: standard uncertainty. U = k u with coverage factor k = " +
       Text(c["coverage_factor"]) +
       " (about 95 % for a normal distribution), rounded to two significant digits; each value "
       "is rounded to the last digit of its U. Decision (ILAC-G8): PASS when value &plusmn; U "
       "lies within nominal &plusmn; tolerance, FAIL when it lies wholly outside, INDETERMINATE "
       "when it straddles a limit or has no uncertainty.</p>\n";
  if (c.contains("drift_walk"))
    h += "<p class=\"note\" id=\"drift-walk\">Drift random walk (the budget's drift line): " +
         Text(c["drift_walk"]["text"]) + ".</p>\n";
  h += CorrelationSection(c["covariance"]);
  h += "<h2>Consistency test</h2>\n<table class=\"meta\">\n";
  h += MetaRow("test", Text(k["test"]));
  h += MetaRow("chi2", Text(k["chi2"]));
  h += MetaRow("degrees of freedom", Text(k["dof"]));
  h += MetaRow("p-value", Text(k["p_value"]));
  h += MetaRow("consistent", Text(k["consistent"]));
  h += "</table>\n";
  h += HistorySection(c["history"], figures.history_svg);
  h += "<h2>Residuals per position</h2>\n<div class=\"figure\" id=\"residuals\">" +
       figures.residuals_svg + "</div>\n";
  h += "<h2>Allan deviation of the session's samples</h2>\n";
  h += figures.allan_svg.empty()
           ? "<p>No series long enough for an Allan curve.</p>\n"
           : "<div class=\"figure\" id=\"allan\">" + figures.allan_svg + "</div>\n";
  h += "</body></html>\n";
  return h;
}

}  // namespace dtg::report

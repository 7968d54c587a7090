#include "dtg/report/certificate_tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "dtg/report/expanded_uncertainty.h"

namespace dtg::report {

namespace {

using ordered_json = nlohmann::ordered_json;

std::string Cell(const ordered_json& j, const char* cls = nullptr) {
  return std::string(cls ? "<td class=\"" + std::string(cls) + "\">" : "<td>") + HtmlText(j) +
         "</td>";
}

std::string ResultRow(const ordered_json& l, bool with_start, bool with_spec) {
  std::string out = "<tr>";
  if (with_start) out += Cell(l["start"]);
  out += "<td><b>" + HtmlText(l["name"]) + "</b></td>" + Cell(l["ieee813"], "term");
  out += Cell(l["value_text"], "num");
  out += Cell(l.value("u_text", ordered_json()), "num");
  out += Cell(l["U_text"], "num");
  out +=
      "<td>" + HtmlText(l["unit"]) + (l["fitted"] == false ? " (held, not fitted)" : "") + "</td>";
  if (with_spec) {
    if (l.contains("spec")) {
      const ordered_json& s = l["spec"];
      const std::string d = s["decision"];
      out += fmt::format("<td class=\"num\">{} &plusmn; {}</td><td class=\"{}\">{}</td>",
                         HtmlText(s["nominal"]), HtmlText(s["tolerance"]), DecisionClass(d), d);
    } else {
      out += "<td>-</td><td>-</td>";
    }
  }
  return out + "</tr>\n";
}

// The sources of the budget lines, in the certificate's order, that any line has.
std::vector<std::string> BudgetSources(const ordered_json& parameters, const ordered_json& drift) {
  std::vector<std::string> sources;
  for (const char* source : {"noise", "stand", "lock", "drift", "measurement"})
    for (const ordered_json* list : {&parameters, &drift})
      for (const ordered_json& l : *list)
        if (l.contains("budget"))
          for (const ordered_json& b : l["budget"])
            if (b["source"] == source &&
                std::find(sources.begin(), sources.end(), source) == sources.end())
              sources.push_back(source);
  return sources;
}

std::string BudgetRow(const ordered_json& l, const std::vector<std::string>& sources) {
  const std::string name = l.contains("start") ? l["name"].get<std::string>() + " (" +
                                                     l["start"].get<std::string>() + ")"
                                               : l["name"].get<std::string>();
  std::string out = "<tr><td><b>" + HtmlEscape(name) + "</b></td>" + Cell(l["unit"]);
  for (const std::string& source : sources) {
    ordered_json text;
    for (const ordered_json& b : l["budget"])
      if (b["source"] == source) text = b.value("u_text", ordered_json());
    out += Cell(text, "num");
  }
  return out + Cell(l.value("budget_u_text", ordered_json()), "num") + "</tr>\n";
}

std::string SpreadRow(const std::string& label, const ordered_json& l) {
  return "<tr><td>" + HtmlEscape(label) + "</td><td class=\"num\">" + HtmlText(l["n"]) +
         "</td><td class=\"num\">" + fmt::format("{:.4f}", l["mean"].get<double>()) +
         "</td><td class=\"num\">" +
         (l["sd"].is_number() ? SignificantText(l["sd"].get<double>()) : std::string("-")) +
         "</td><td>" + HtmlText(l["unit"]) + "</td></tr>\n";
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

std::string HtmlText(const ordered_json& j) {
  if (j.is_null()) return "-";
  if (j.is_string()) return HtmlEscape(j.get<std::string>());
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  if (j.is_number()) return fmt::format("{:.6g}", j.get<double>());
  return HtmlEscape(j.dump());
}

std::string TwoDecimals(double x) {
  std::string s = fmt::format("{:.2f}", x);
  return s == "-0.00" ? "0.00" : s;
}

std::string MetaTable(const std::vector<std::array<std::string, 3>>& rows, const std::string& id) {
  std::string h = "<table class=\"meta\"" + (id.empty() ? "" : " id=\"" + id + "\"") + ">\n";
  for (const auto& [label, html, cell_id] : rows)
    h += "<tr><th>" + HtmlEscape(label) + "</th><td" +
         (cell_id.empty() ? "" : " id=\"" + cell_id + "\"") + ">" + html + "</td></tr>\n";
  return h + "</table>\n";
}

std::string ResultTable(const ordered_json& lines, bool with_start, bool with_spec,
                        const std::string& id) {
  std::string h = "<table class=\"params\" id=\"" + id + "\"><thead><tr>";
  if (with_start) h += "<th>start</th>";
  h += "<th>parameter</th><th>IEEE Std 813 term</th><th>value</th><th>u</th><th>U (k = 2)</th>"
       "<th>unit</th>";
  if (with_spec) h += "<th>specification</th><th>decision</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const ordered_json& l : lines) h += ResultRow(l, with_start, with_spec);
  return h + "</tbody></table>\n";
}

std::string BudgetTable(const ordered_json& parameters, const ordered_json& drift,
                        bool ideal_stand) {
  const std::vector<std::string> sources = BudgetSources(parameters, drift);
  if (sources.empty()) return "";
  std::string h =
      "<table class=\"params\" id=\"budget\"><thead><tr><th>parameter</th>"
      "<th>unit</th>";
  for (const std::string& s : sources)
    h += "<th>" + s + (s == "stand" && ideal_stand ? " *" : "") + "</th>";
  h += "<th>combined u</th></tr></thead>\n<tbody>\n";
  for (const ordered_json* list : {&parameters, &drift})
    for (const ordered_json& l : *list)
      if (l.contains("budget")) h += BudgetRow(l, sources);
  h += "</tbody></table>\n";
  h += "<p class=\"note\">Standard uncertainties by source, each with two significant digits; "
       "they add in quadrature to the combined u. noise: the torquer-current noise of the "
       "samples; stand: the stand passport's uncertainty; lock: the stand's lock repeatability; "
       "drift: the drift's random walk within a start.";
  if (ideal_stand)
    h += " <b id=\"ideal-stand-note\">* The stand was taken as ideal: its line is 0 because its "
         "uncertainty is not included, not because it is negligible.</b>";
  return h + "</p>\n";
}

std::string CorrelationTable(const ordered_json& cov) {
  if (!cov.is_object() || !cov.contains("matrix")) return "";
  const ordered_json& m = cov["matrix"];
  const ordered_json& labels = cov["labels"];
  // Columns: the gyro parameters (a turn-on drift's label names its start, "w0x[s1]"); with many
  // starts the drifts' correlations among themselves would make the table wider than the page.
  std::vector<std::size_t> columns;
  for (std::size_t j = 0; j < labels.size(); ++j)
    if (labels.size() <= 13 || labels[j].get<std::string>().find('[') == std::string::npos)
      columns.push_back(j);
  std::string h =
      "<p class=\"note\">From the result's covariance (in the JSON twin with its "
      "units): r = C<sub>ij</sub> / (u<sub>i</sub> u<sub>j</sub>)" +
      std::string(columns.size() < labels.size()
                      ? "; the turn-on drifts' correlations among themselves are in "
                        "the JSON twin"
                      : "") +
      ".</p>\n";
  h += "<table class=\"params corr\" id=\"correlation\"><thead><tr><th></th>";
  for (std::size_t j : columns) h += "<th>" + HtmlText(labels[j]) + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (std::size_t i = 0; i < m.size(); ++i) {
    h += "<tr><th>" + HtmlText(labels[i]) + "</th>";
    for (std::size_t j : columns) {
      const double d = std::sqrt(m[i][i].get<double>() * m[j][j].get<double>());
      h += "<td class=\"num\">" +
           (d > 0 ? TwoDecimals(m[i][j].get<double>() / d) : std::string("-")) + "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</tbody></table>\n";
}

std::string HistorySection(const ordered_json& history, const std::string& svg) {
  if (!history.is_object()) return "";
  std::string h = "<h2>Annex D. History of the gyro</h2>\n";
  h += "<p id=\"history-scope\">" + HtmlText(ordered_json(history["results"].size())) +
       " comparable result(s), oldest first: " +
       (history.contains("scope") ? HtmlText(history["scope"]["text"]) : std::string("-")) +
       ". This result (" + HtmlText(history["this_result"]) +
       ") ringed in red; bars &plusmn;U; dashed lines: the specification's limits.</p>\n";
  if (!svg.empty()) h += "<div class=\"figure\" id=\"history\">" + svg + "</div>\n";
  const ordered_json& r = history["repeatability"];
  h += "<table class=\"params\" id=\"repeatability\"><thead><tr><th>turn-on to turn-on</th>"
       "<th>n</th><th>mean</th><th>standard deviation</th><th>unit</th></tr></thead>\n<tbody>\n";
  for (const auto& [name, l] : r["turn_on"].items()) h += SpreadRow(name + ", every start", l);
  for (const auto& [start, lines] : r["by_start"].items())
    for (const auto& [name, l] : lines.items()) h += SpreadRow(name + ", start " + start, l);
  for (const auto& [name, l] : r["parameters"].items()) h += SpreadRow(name + ", per result", l);
  return h + "</tbody></table>\n";
}

std::string DecisionClass(const std::string& decision) {
  std::string out = decision;
  for (char& ch : out)
    if (ch == ' ') ch = '-';
  return out;
}

}  // namespace dtg::report

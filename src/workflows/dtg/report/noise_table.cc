#include "dtg/report/noise_table.h"

#include <fmt/format.h>

#include "dtg/allan/allan_json.h"
#include "dtg/allan/pooled_series.h"
#include "dtg/report/certificate_tables.h"

namespace dtg::report {

namespace {

using ordered_json = nlohmann::ordered_json;

// One datasheet value with its 68.3 % interval, 3 significant digits.
std::string ValueCell(const ordered_json& v) {
  if (!v.is_object()) return "<td>-</td>";
  const bool bound = !v.value("resolved", false);
  return fmt::format("<td class=\"num\">{}{:.3g} [{:.3g}, {:.3g}]</td>", bound ? "&le; " : "",
                     v["value"].get<double>(), v["ci68"][0].get<double>(),
                     v["ci68"][1].get<double>());
}

}  // namespace

ordered_json CertificateNoiseJson(const std::vector<allan::AllanSeries>& series) {
  return allan::PooledJson(allan::PoolSeries(series));
}

std::string NoiseTableHtml(const ordered_json& pools) {
  std::string rows;
  for (const ordered_json& p : pools) {
    if (!p.is_object() || !p["datasheet"].is_object()) continue;
    const ordered_json& d = p["datasheet"];
    const ordered_json& h = p["homogeneity"];
    rows += "<tr><td><b>" + HtmlText(p["axis"]) + "</b></td><td class=\"num\">" +
            HtmlText(p["series"].size()) + "</td>" + ValueCell(d["angle_random_walk_deg_rth"]) +
            ValueCell(d["angle_random_walk_rad_s_rthz"]) + ValueCell(d["bias_instability_deg_h"]) +
            ValueCell(d["rate_random_walk_deg_h_rth"]) +
            ValueCell(d["rate_random_walk_rad_s2_rthz"]) + "<td class=\"num\">" +
            HtmlText(h["bartlett_p"]) + "</td></tr>\n";
  }
  if (rows.empty()) return "";
  return "<table id=\"noise\"><thead><tr><th>axis</th><th>series</th>"
         "<th>angle random walk, deg/&radic;h</th><th>angle random walk, rad/s/&radic;Hz</th>"
         "<th>bias instability, deg/h</th><th>rate random walk, deg/h/&radic;h</th>"
         "<th>rate random walk, rad/s&sup2;/&radic;Hz</th><th>one process: Bartlett p</th>"
         "</tr></thead>\n<tbody>\n" +
         rows +
         "</tbody></table>\n<p class=\"note\">IEEE Std 952 noise terms of the pooled Allan curve "
         "of each axis (every series of the axis), value [68.3 % interval]; &le;: another term "
         "dominates the curve, an upper bound. Bartlett p: that the series are one process, "
         "tested where the angle random walk is read.</p>\n";
}

}  // namespace dtg::report

#include "dtg/report/history_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <vector>

#include "dtg/error.h"
#include "dtg/parameters.h"
#include "dtg/report/expanded_uncertainty.h"
#include "dtg/render_dir.h"
#include "dtg/report/report_plots.h"
#include "dtg/text_number.h"

namespace dtg::report {

namespace {

// Colours of the starts (and of the results where there are no starts).
constexpr const char* kColours[] = {"#1f5fa8", "#2e8b57", "#8e44ad", "#d35400",
                                    "#16a085", "#7f8c8d", "#b7950b", "#5d6d7e"};

struct Series {
  std::string label, data;  // data: epoch s, value, U (0: no bar)
};

struct Panel {
  std::string name, unit, marked;  // marked: the marked result's points
  std::vector<Series> series;
  Series& Of(const std::string& label) {
    for (Series& s : series)
      if (s.label == label) return s;
    series.push_back({label, ""});
    return series.back();
  }
  bool empty() const {
    for (const Series& s : series)
      if (!s.data.empty()) return false;
    return true;
  }
};

void AddPoint(Panel* p, const std::string& label, long long t, const nlohmann::ordered_json& e,
              bool marked) {
  if (!e.is_object() || !e.contains("value") || !e["value"].is_number()) return;
  if (e.value("fitted", true) == false) return;  // held, not measured
  const double U = e.contains("sigma") && e["sigma"].is_number()
                       ? kCoverageFactor * e["sigma"].get<double>()
                       : 0.0;
  const std::string line =
      fmt::format("{} {} {}\n", t, FormatDouble(e["value"].get<double>()), FormatDouble(U));
  p->Of(label).data += line;
  if (marked) p->marked += line;
}

// A start's id without the turn-on suffix of a resume (s1.2 is the plan's start s1 again).
std::string PlanStart(const std::string& turn_on) { return turn_on.substr(0, turn_on.find('.')); }

std::vector<Panel> Panels(const nlohmann::ordered_json& results,
                          std::optional<std::int64_t> marked_result, long long* t_min,
                          long long* t_max) {
  std::vector<Panel> panels;
  for (const ParameterInfo& p : kGyroParameterTable) panels.push_back({p.name, p.unit, "", {}});
  for (const ParameterInfo& p : kStartDriftTable) panels.push_back({p.name, p.unit, "", {}});
  for (const auto& r : results) {
    const long long t = EpochSeconds(r.value("created_utc", std::string()));
    *t_min = *t_min == 0 ? t : std::min(*t_min, t);
    *t_max = std::max(*t_max, t);
    const bool marked = marked_result && r["result"].get<std::int64_t>() == *marked_result;
    for (std::size_t k = 0; k < kGyroParameterTable.size(); ++k)
      AddPoint(&panels[k], "results", t,
               r["parameters"].value(kGyroParameterTable[k].name, nlohmann::ordered_json()),
               marked);
    if (r.contains("drift") && r["drift"].is_object())
      for (const auto& [start, terms] : r["drift"].items())
        for (const ParameterInfo& p : kStartDriftTable)
          AddPoint(&panels[kGyroParameterTable.size() + p.index], "start " + PlanStart(start), t,
                   terms.value(p.name, nlohmann::ordered_json()), marked);
  }
  std::vector<Panel> drawn;
  for (Panel& p : panels)
    if (!p.empty()) drawn.push_back(std::move(p));
  return drawn;
}

// One panel's plot command; its data files written into `dir`.
std::string PanelPlot(const RenderDir& dir, std::size_t k, const Panel& panel,
                      const LimitLines& limits) {
  std::string plot,
      key = panel.series.size() > 1 ? "set key outside right top font ',8'\n" : "set key off\n";
  for (std::size_t s = 0; s < panel.series.size(); ++s) {
    if (panel.series[s].data.empty()) continue;
    const std::string file = fmt::format("p{}_{}.dat", k, s);
    std::ofstream(dir.path() / file) << panel.series[s].data;
    plot +=
        fmt::format("{}'{}' using 1:2:3 with yerrorbars pt 7 ps 0.5 lc rgb '{}' title '{}'",
                    plot.empty() ? "" : ", ", file, kColours[s % 8],
                    panel.series[s].label.rfind("start ", 0) == 0 ? panel.series[s].label.substr(6)
                                                                  : panel.series[s].label);
  }
  if (!panel.marked.empty()) {
    const std::string file = fmt::format("p{}_m.dat", k);
    std::ofstream(dir.path() / file) << panel.marked;
    plot +=
        fmt::format(", '{}' using 1:2 with points pt 6 ps 1.6 lw 2 lc rgb '#c0392b' notitle", file);
  }
  if (const auto it = limits.find(panel.name); it != limits.end())
    plot += fmt::format(
        ", {0} with lines dt 2 lw 1.5 lc rgb '#b00000' notitle, {1} with lines dt 2 lw 1.5 lc "
        "rgb '#b00000' notitle",
        FormatDouble(it->second.first), FormatDouble(it->second.second));
  return key + fmt::format("set title '{} ({}), bars +-U'\n", panel.name, panel.unit) + "plot " +
         plot + "\n";
}

}  // namespace

long long EpochSeconds(const std::string& utc) {
  std::tm tm{};
  if (std::sscanf(utc.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec) != 6)
    return 0;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return static_cast<long long>(timegm(&tm));
}

std::string HistorySvg(const nlohmann::ordered_json& history, const std::string& title,
                       std::optional<std::int64_t> marked_result, const LimitLines& limits) {
  long long t_min = 0, t_max = 0;
  const std::vector<Panel> drawn = Panels(history["results"], marked_result, &t_min, &t_max);
  const RenderDir dir("dtgcal-history", "report.plot");
  // The gyro parameters four panels a row, the turn-on drifts below them two a row (their legend
  // names every start): the figure fits on a page below other content (a figure is never split).
  std::size_t gyro_panels = 0;
  for (const Panel& p : drawn)
    for (const ParameterInfo& g : kGyroParameterTable) gyro_panels += p.name == g.name;
  const int gyro_rows = static_cast<int>((gyro_panels + 3) / 4);
  const int rows = gyro_rows + (drawn.size() > gyro_panels ? 1 : 0);
  std::string gp = "# gnuplot script written by dtgcal\n";
  gp += fmt::format("set terminal svg size 1000,{} noenhanced font 'sans,9'\n", 60 + 215 * rows);
  gp += "set output 'history.svg'\n";
  std::string quoted = title;  // goes into a single-quoted gnuplot string
  for (char& ch : quoted)
    if (ch == '\'') ch = '"';
  gp += fmt::format("set multiplot title '{}'\n", quoted);
  // Against the date the result was stored: a span of days reads as dates, a shorter one (the
  // same day's certifications) as hours.
  const long long span = t_max - t_min;
  const long long pad = std::max(span / 12, 3600LL);
  gp += "set xdata time\nset timefmt '%s'\n";
  gp += fmt::format("set format x '{}'\n", span > 3 * 86400 ? "%Y-%m-%d" : "%m-%d %H:%M");
  // Four tics across the range, so that the dates do not run into each other.
  gp += fmt::format("set xrange [{}:{}]\nset xtics {} rotate by -30 font ',8'\n", t_min - pad,
                    t_max + pad, std::max((span + 2 * pad) / 4, 1LL));
  gp +=
      "set grid ytics\nset xlabel 'result stored (UTC)'\nset offsets 0, 0, graph 0.1, graph 0.1\n";
  const double top = 1.0 - 40.0 / (60 + 215 * rows), row_height = top / std::max(rows, 1);
  for (std::size_t k = 0; k < drawn.size(); ++k) {
    const bool drift = k >= gyro_panels;
    const std::size_t at = drift ? k - gyro_panels : k;
    const int row = drift ? gyro_rows : static_cast<int>(at / 4);
    const double width = drift ? 0.5 : 0.25;
    gp += fmt::format(
        "set origin {},{}\nset size {},{}\n", FormatDouble(width * (at % (drift ? 2 : 4))),
        FormatDouble(top - (row + 1) * row_height), FormatDouble(width), FormatDouble(row_height));
    gp += PanelPlot(dir, k, drawn[k], limits);
  }
  gp += "unset multiplot\nset output\n";
  return RunGnuplot(dir, "history", gp, "history.svg");
}

}  // namespace dtg::report

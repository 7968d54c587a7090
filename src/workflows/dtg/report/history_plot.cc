#include "dtg/report/history_plot.h"

#include <fmt/format.h>

#include <fstream>
#include <vector>

#include "dtg/error.h"
#include "dtg/parameters.h"
#include "dtg/report/expanded_uncertainty.h"
#include "dtg/report/render_dir.h"
#include "dtg/report/report_plots.h"
#include "dtg/text_number.h"

namespace dtg::report {

namespace {

struct Panel {
  std::string name, unit, data;  // data: x, value, U (0: no bar), marked (0/1)
};

void AddPoint(Panel* p, int x, const nlohmann::ordered_json& e, bool marked) {
  if (!e.is_object() || !e.contains("value") || !e["value"].is_number()) return;
  if (e.value("fitted", true) == false) return;  // held, not measured
  const double U = e.contains("sigma") && e["sigma"].is_number()
                       ? kCoverageFactor * e["sigma"].get<double>()
                       : 0.0;
  p->data += fmt::format("{} {} {} {}\n", x, FormatDouble(e["value"].get<double>()),
                         FormatDouble(U), marked ? 1 : 0);
}

}  // namespace

std::string HistorySvg(const nlohmann::ordered_json& history, const std::string& title,
                       std::optional<std::int64_t> marked_result) {
  const nlohmann::ordered_json& results = history["results"];
  std::vector<Panel> panels;
  for (const ParameterInfo& p : kGyroParameterTable) panels.push_back({p.name, p.unit, ""});
  for (const ParameterInfo& p : kStartDriftTable)
    panels.push_back({std::string(p.name) + " (every start)", p.unit, ""});
  std::string tics;
  int x = 0;
  for (const auto& r : results) {
    ++x;
    const bool marked = marked_result && r["result"].get<std::int64_t>() == *marked_result;
    tics += fmt::format("{}'{}' {}", tics.empty() ? "" : ", ", r["result"].get<std::int64_t>(), x);
    for (std::size_t k = 0; k < kGyroParameterTable.size(); ++k)
      AddPoint(&panels[k], x,
               r["parameters"].value(kGyroParameterTable[k].name, nlohmann::ordered_json()),
               marked);
    if (r.contains("drift") && r["drift"].is_object())
      for (const auto& [start, terms] : r["drift"].items())
        for (const ParameterInfo& p : kStartDriftTable)
          AddPoint(&panels[kGyroParameterTable.size() + p.index], x,
                   terms.value(p.name, nlohmann::ordered_json()), marked);
  }
  std::vector<Panel> drawn;
  for (Panel& p : panels)
    if (!p.data.empty()) drawn.push_back(std::move(p));
  const RenderDir dir("dtgcal-history", "report.plot");
  const int columns = 3, rows = (static_cast<int>(drawn.size()) + columns - 1) / columns;
  std::string gp = "# gnuplot script written by dtgcal\n";
  gp += fmt::format("set terminal svg size 960,{} noenhanced font 'sans,10'\n", 60 + 220 * rows);
  gp += "set output 'history.svg'\n";
  std::string quoted = title;  // goes into a single-quoted gnuplot string
  for (char& ch : quoted)
    if (ch == '\'') ch = '"';
  gp += fmt::format("set multiplot layout {},{} title '{}'\n", rows, columns, quoted);
  gp += fmt::format("set xrange [0.5:{}.5]\nset grid ytics\nset key off\n", x);
  if (!tics.empty()) gp += "set xtics (" + tics + ")\n";
  gp += "set xlabel 'result'\nset offsets 0, 0, graph 0.1, graph 0.1\n";
  for (std::size_t k = 0; k < drawn.size(); ++k) {
    const std::string file = fmt::format("p{}.dat", k);
    std::ofstream(dir.path() / file) << drawn[k].data;
    gp += fmt::format("set title '{} ({}), bars +-U'\n", drawn[k].name, drawn[k].unit);
    // Every result in blue; the marked one drawn again on top in red.
    gp += fmt::format(
        "plot '{0}' using 1:2:3 with yerrorbars pt 7 ps 0.5 lc rgb '#1f5fa8', "
        "'{0}' using 1:($4 > 0 ? $2 : 1/0):3 with yerrorbars pt 7 ps 0.9 lc rgb '#c0392b'\n",
        file);
  }
  gp += "unset multiplot\nset output\n";
  return RunGnuplot(dir, "history", gp, "history.svg");
}

}  // namespace dtg::report

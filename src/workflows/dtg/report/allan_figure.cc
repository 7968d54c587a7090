#include "dtg/report/allan_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>

#include "dtg/render_dir.h"
#include "dtg/report/report_plots.h"
#include "dtg/text_number.h"

namespace dtg::report {

namespace {

constexpr const char* kColours[] = {"#1f5fa8", "#c0392b", "#2e8b57", "#8e44ad",
                                    "#d35400", "#16a085", "#7f8c8d", "#b7950b"};
constexpr std::size_t kColourCount = sizeof kColours / sizeof kColours[0];

// The series of one start on one axis.
struct Group {
  std::string start;
  std::vector<const allan::AllanSeries*> series;
};

// Groups by start in the order the starts first appear; more starts than colours are grouped by
// the plan's start (s1.2, a resumed s1, with s1).
std::vector<Group> GroupsOf(const std::vector<allan::AllanSeries>& all, const std::string& axis) {
  std::vector<std::string> starts;
  for (const allan::AllanSeries& s : all)
    if (std::find(starts.begin(), starts.end(), s.start) == starts.end()) starts.push_back(s.start);
  const bool by_plan_start = starts.size() > kColourCount;
  auto key = [&](const std::string& start) {
    return by_plan_start ? start.substr(0, start.find('.')) : start;
  };
  std::vector<Group> groups;
  for (const allan::AllanSeries& s : all) {
    if (s.axis != axis) continue;
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const Group& g) { return g.start == key(s.start); });
    if (it == groups.end()) it = groups.insert(groups.end(), Group{key(s.start), {}});
    it->series.push_back(&s);
  }
  return groups;
}

// The band: per tau, the lowest and highest end of the group's 68.3 % intervals.
std::string BandData(const Group& g) {
  std::map<double, std::pair<double, double>> band;
  for (const allan::AllanSeries* s : g.series)
    for (const allan::AllanPoint& p : s->points) {
      auto [it, fresh] = band.try_emplace(p.tau_s, p.ci68[0], p.ci68[1]);
      if (!fresh) {
        it->second.first = std::min(it->second.first, p.ci68[0]);
        it->second.second = std::max(it->second.second, p.ci68[1]);
      }
    }
  std::string out;
  for (const auto& [tau, lohi] : band)
    out +=
        FormatDouble(tau) + " " + FormatDouble(lohi.first) + " " + FormatDouble(lohi.second) + "\n";
  return out;
}

// The group's curves, one block each (a blank line between blocks breaks the line).
std::string LineData(const Group& g) {
  std::string out;
  for (const allan::AllanSeries* s : g.series) {
    for (const allan::AllanPoint& p : s->points)
      out += FormatDouble(p.tau_s) + " " + FormatDouble(p.adev) + "\n";
    out += "\n";
  }
  return out;
}

std::string AxisPlot(const RenderDir& dir, const std::string& axis,
                     const std::vector<allan::AllanSeries>& all) {
  const std::vector<Group> groups = GroupsOf(all, axis);
  std::string plot;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const std::string band = fmt::format("band_{}_{}.dat", axis, k);
    const std::string lines = fmt::format("lines_{}_{}.dat", axis, k);
    std::ofstream(dir.path() / band) << BandData(groups[k]);
    std::ofstream(dir.path() / lines) << LineData(groups[k]);
    const char* colour = kColours[k % kColourCount];
    plot += fmt::format(
        "{}'{}' using 1:2:3 with filledcurves fc rgb '{}' fs transparent solid 0.18 noborder "
        "title 'start {}: {} series', '{}' using 1:2 with lines lw 1 lc rgb '{}' notitle",
        plot.empty() ? "" : ", ", band, colour, groups[k].start, groups[k].series.size(), lines,
        colour);
  }
  if (plot.empty()) return "";
  return fmt::format("set title 'axis {}'\n", axis) + "plot " + plot + "\n";
}

}  // namespace

std::string CertificateAllanSvg(const std::vector<allan::AllanSeries>& series,
                                const std::string& title) {
  const RenderDir dir("dtgcal-allan", "report.plot");
  const std::string unit = series.empty() ? "" : series.front().unit;
  std::string quoted = title;
  for (char& ch : quoted)
    if (ch == '\'') ch = '"';
  std::string gp = "# gnuplot script of the certificate's Allan figure (dtgcal)\n";
  gp += "set terminal svg size 960,470 noenhanced font 'sans,10'\nset output 'allan.svg'\n";
  gp += "set multiplot layout 1,2 title '" + quoted +
        " (lines: each position; bands: their 68.3 % intervals)'\n";
  gp +=
      "set logscale xy\nset grid xtics ytics mxtics mytics\nset format x '%g'\n"
      "set format y '%g'\n";
  gp += "set key outside below center horizontal font ',9'\n";
  gp += fmt::format("set xlabel 'tau (s)'\nset ylabel 'Allan deviation ({})'\n", unit);
  double tau_min = 0, tau_max = 0;
  for (const allan::AllanSeries& s : series)
    for (const allan::AllanPoint& p : s.points) {
      if (tau_min == 0 || p.tau_s < tau_min) tau_min = p.tau_s;
      tau_max = std::max(tau_max, p.tau_s);
    }
  if (tau_max > 0)
    gp += fmt::format("set xrange [{}:{}]\n", FormatDouble(tau_min / 1.5),
                      FormatDouble(tau_max * 1.5));
  for (const char* axis : {"x", "y"}) gp += AxisPlot(dir, axis, series);
  gp += "unset multiplot\nset output\n";
  return RunGnuplot(dir, "allan", gp, "allan.svg");
}

}  // namespace dtg::report

#include "dtg/allan/allan_plot.h"

#include <fmt/format.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dtg/error.h"
#include "dtg/render_dir.h"
#include "dtg/text_number.h"

namespace dtg::allan {

namespace {

// The gnuplot expression of a term's line C g(x) (noise_terms.h), x = tau in s.
std::string TermExpression(const NoiseTerm& t) {
  const std::string c = FormatDouble(t.value);
  switch (t.info.kind) {
    case TermKind::kQuantization:
      return c + "*sqrt(3)/x";
    case TermKind::kAngleRandomWalk:
      return c + "/sqrt(x)";
    case TermKind::kBiasInstability:
      return c + "*sqrt(2*log(2)/pi)";
    case TermKind::kRateRandomWalk:
      return c + "*sqrt(x/3)";
    case TermKind::kRateRamp:
      return c + "*x/sqrt(2)";
  }
  return c;
}

}  // namespace

PlotImages RenderAllanPlot(const std::vector<AllanSeries>& series, const std::string& title) {
  const RenderDir dir("dtgcal-allan", "allan.plot");
  std::string dat;
  for (const AllanSeries& s : series) {
    dat += "# " + s.Label() + "\n";
    for (const AllanPoint& p : s.points)
      dat += FormatDouble(p.tau_s) + " " + FormatDouble(p.adev) + " " + FormatDouble(p.ci68[0]) +
             " " + FormatDouble(p.ci68[1]) + "\n";
    dat += "\n\n";
  }
  std::ofstream(dir.path() / "allan.dat") << dat;
  const std::string unit = series.empty() ? "" : series.front().unit;
  std::string body = "plot ";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const AllanSeries& s = series[k];
    body += fmt::format(
        "{}'allan.dat' index {} using 1:2:3:4 with yerrorbars lc {} pt 7 ps 0.5 title '{}', "
        "'' index {} using 1:2 with lines lc {} notitle",
        k ? ", " : "", k, k + 1, s.Label(), k, k + 1);
    for (const NoiseTerm& t : s.terms)
      if (t.resolved)
        body += fmt::format(", {} with lines dt 2 lc {} title '{} {} ({:+g})'", TermExpression(t),
                            k + 1, s.Label(), t.info.name, t.info.slope);
  }
  body += "\n";
  std::string gp = "# gnuplot script of the Allan figure (dtgcal)\n";
  gp +=
      "set logscale xy\nset grid xtics ytics mxtics mytics\nset key outside right top font ',8'\n";
  gp += "set format x '%g'\nset format y '%g'\n";
  gp += fmt::format("set xlabel 'tau (s)'\nset ylabel 'Allan deviation ({})'\n", unit);
  gp += "set title '" + title + " (bars: 68.3 % interval; dashed: IEEE 952 terms)'\n";
  double tau_min = 0, tau_max = 0;
  for (const AllanSeries& s : series)
    for (const AllanPoint& p : s.points) {
      if (tau_min == 0 || p.tau_s < tau_min) tau_min = p.tau_s;
      if (p.tau_s > tau_max) tau_max = p.tau_s;
    }
  if (tau_max > 0)
    gp += fmt::format("set xrange [{}:{}]\n", FormatDouble(tau_min / 1.5),
                      FormatDouble(tau_max * 1.5));
  // noenhanced: labels such as s1/1A/x and angle_random_walk are printed as written.
  gp += "set terminal svg size 1100,640 dynamic noenhanced\nset output 'allan.svg'\n" + body;
  gp +=
      "set output\nset terminal pngcairo size 1100,640 noenhanced\nset output 'allan.png'\n" + body;
  gp += "set output\n";
  std::ofstream(dir.path() / "allan.gp") << gp;
  const std::string cmd = "cd '" + dir.path().string() + "' && gnuplot allan.gp > allan.log 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    ThrowBadInput("allan.plot", fmt::format("gnuplot failed (exit {}): {}", WEXITSTATUS(rc),
                                            dir.Read("allan.log").substr(0, 400)));
  PlotImages images;
  images.svg = dir.Read("allan.svg");
  images.png = dir.Read("allan.png");
  images.script = gp;
  if (images.svg.empty() || images.png.empty())
    ThrowBadInput("allan.plot", "gnuplot wrote no image");
  return images;
}

}  // namespace dtg::allan

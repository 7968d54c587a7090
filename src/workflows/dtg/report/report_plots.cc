#include "dtg/report/report_plots.h"

#include <fmt/format.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "dtg/error.h"
#include "dtg/report/allan_figure.h"
#include "dtg/report/history_plot.h"
#include "dtg/render_dir.h"
#include "dtg/text_number.h"

namespace dtg::report {

namespace {

// Labels go into gnuplot single-quoted strings: a quote would end them.
std::string Quoted(std::string s) {
  for (char& ch : s)
    if (ch == '\'') ch = '"';
  return "'" + s + "'";
}

std::string ResidualSvg(const nlohmann::ordered_json& rows, const std::string& title) {
  const RenderDir dir("dtgcal-report", "report.plot");
  // Columns: row index, residual x, sigma x, residual y, sigma y (sigma 0: no bar).
  std::string dat, tics;
  int k = 0;
  for (const auto& r : rows) {
    ++k;
    const auto& res = r["residual_mA"];
    if (!res.is_array() || res.size() != 2) continue;
    const auto& sig = r["sigma_J_mA"];
    const double sx = sig.is_array() ? sig[0].get<double>() : 0.0;
    const double sy = sig.is_array() ? sig[1].get<double>() : 0.0;
    dat += fmt::format("{} {} {} {} {}\n", k, FormatDouble(res[0].get<double>()), FormatDouble(sx),
                       FormatDouble(res[1].get<double>()), FormatDouble(sy));
    tics += fmt::format(
        "{}{} {}", tics.empty() ? "" : ", ",
        Quoted(r["start"].get<std::string>() + "/" + r["position"].get<std::string>()), k);
  }
  std::ofstream(dir.path() / "res.dat") << dat;
  std::string gp = "# gnuplot script of the certificate's figures (dtgcal)\n";
  gp += "set terminal svg size 900,420 noenhanced font 'sans,11'\nset output 'res.svg'\n";
  gp += "set title " + Quoted(title) + "\n";
  gp += "set xlabel 'start/position'\nset ylabel 'residual, measured - predicted (mA)'\n";
  // The legend above the plot, under its title: never over a residual.
  gp += "set grid ytics\nset key tmargin center horizontal\nset xzeroaxis lt -1\n";
  gp += fmt::format("set xrange [0.3:{}.7]\n", k);
  if (!tics.empty()) gp += "set xtics rotate by -45 (" + tics + ")\n";
  gp +=
      "plot 'res.dat' using ($1-0.12):2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#1f5fa8' "
      "title 'Jx (bars: sigma of the mean)', "
      "'' using ($1+0.12):4:5 with yerrorbars pt 5 ps 0.6 lc rgb '#c0392b' title 'Jy'\n";
  gp += "set output\n";
  return RunGnuplot(dir, "res", gp, "res.svg");
}

}  // namespace

std::string RunGnuplot(const RenderDir& dir, const std::string& name, const std::string& script,
                       const std::string& svg_name) {
  std::ofstream(dir.path() / (name + ".gp")) << script;
  const std::string cmd =
      "cd '" + dir.path().string() + "' && gnuplot " + name + ".gp > " + name + ".log 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    ThrowBadInput("report.plot", fmt::format("gnuplot failed (exit {}): {}", WEXITSTATUS(rc),
                                             dir.Read(name + ".log").substr(0, 400)));
  const std::string svg = dir.Read(svg_name);
  if (svg.find("<svg") == std::string::npos) ThrowBadInput("report.plot", "gnuplot wrote no SVG");
  return svg;
}

std::string InlineSvg(const std::string& document) {
  const std::size_t at = document.find("<svg");
  return at == std::string::npos ? std::string() : document.substr(at);
}

ReportFigures RenderReportFigures(const nlohmann::ordered_json& residuals,
                                  const std::vector<allan::AllanSeries>& allan,
                                  const std::string& title, const nlohmann::ordered_json& history,
                                  const LimitLines& limits) {
  ReportFigures f;
  if (history.is_object() && history.contains("results"))
    f.history_svg = InlineSvg(HistorySvg(
        history, "History of the gyro, " + title + ": this result ringed in red",
        history.contains("this_result") ? std::optional<std::int64_t>(history["this_result"])
                                        : std::nullopt,
        limits));
  f.residuals_svg = InlineSvg(ResidualSvg(residuals, "Residuals per position, " + title));
  if (!allan.empty()) {
    f.allan_svg = InlineSvg(CertificateAllanSvg(allan, "Allan deviation, " + title));
  }
  return f;
}

}  // namespace dtg::report

#include "dtg/study/study_plots.h"

#include <fmt/format.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "dtg/calibration.h"
#include "dtg/error.h"
#include "dtg/render_dir.h"
#include "dtg/text_number.h"

namespace dtg::study {

std::string AxisUnit(const std::string& axis) {
  static const std::map<std::string, std::string> units = {
      {"_deg", "deg"},       {"_mA", "mA"}, {"_deg_h", "deg/h"},
      {"_arcsec", "arcsec"}, {"_s", "s"},   {"_rth", "deg/h/sqrt(h)"}};
  for (const auto& [suffix, unit] : units)
    if (axis.size() > suffix.size() &&
        axis.compare(axis.size() - suffix.size(), suffix.size(), suffix) == 0)
      return unit;
  return "";
}

namespace {

std::string Label(const std::string& axis) {
  const std::string unit = AxisUnit(axis);
  return unit.empty() ? axis : axis + " (" + unit + ")";
}

bool MethodMetric(const std::string& metric) {
  return metric == "failure_rate" || metric == "convergence_rate" ||
         metric == "predicted_convergence_rate" || metric == "mean_iterations" ||
         metric == "mean_spectral_radius";
}

std::string MetricLabel(const std::string& metric, const std::string& parameter) {
  if (metric == "failure_rate") return "failure rate";
  if (metric == "convergence_rate") return "probability of convergence";
  if (metric == "predicted_convergence_rate") return "P(rho(T) < 1)";
  if (metric == "mean_iterations") return "mean iterations";
  if (metric == "mean_spectral_radius") return "mean spectral radius rho(T)";
  if (metric == "z2") return "mean (error/sigma)^2 of " + parameter;
  return metric + " error of " + parameter + " (" + UnitOfParameter(parameter) + ")";
}

struct Panel {
  std::string metric, parameter;  // parameter empty for method metrics
};

// gnuplot run on the script and its data in a private directory, before anything is committed:
// the figure joins the set (DIR/plot.svg, DIR/plot.png), so that it is renamed with the study's
// other files or not at all, and a signal or a failure never leaves a half-written image.
PlotStatus RenderInto(const std::string& dir, const std::string& dat, const std::string& gp,
                      OutputSet& files) {
  const RenderDir scratch("dtgcal-study", "study.plot");
  std::ofstream(scratch.path() / "plot.dat") << dat;
  std::ofstream(scratch.path() / "plot.gp") << gp;
  const std::string cmd = "cd '" + scratch.path().string() + "' && gnuplot plot.gp > plot.log 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    return {false, fmt::format("gnuplot failed (exit {}): {}", WEXITSTATUS(rc),
                               Excerpt(scratch.Read("plot.log")))};
  const std::string svg = scratch.Read("plot.svg"), png = scratch.Read("plot.png");
  if (svg.find("<svg") == std::string::npos || png.empty())
    return {false, "gnuplot wrote no image"};
  files.Add(dir + "/plot.svg", svg);
  files.Add(dir + "/plot.png", png);
  return {true, ""};
}

}  // namespace

PlotStatus StageStudyPlot(const std::string& dir, const StudySpec& spec,
                          const nlohmann::json& summary, OutputSet& files) {
  if (spec.plot_x.empty()) return {false, "no varied axis to plot against"};
  std::vector<Panel> panels;
  for (const std::string& metric : spec.plot_metrics) {
    if (MethodMetric(metric)) {
      panels.push_back({metric, ""});
    } else {
      for (const std::string& p : spec.plot_parameters) panels.push_back({metric, p});
    }
  }
  // Series: method x values of the other axes; data blocks separated by two blank lines; one
  // column per panel.
  std::map<std::string, std::vector<std::string>> series;
  std::vector<bool> positive(panels.size(), true);
  for (const auto& point : summary["points"]) {
    std::string others;
    for (const std::string& a : spec.axes)
      if (a != spec.plot_x)
        others += fmt::format(", {}={}", a, FormatDouble(point["values"][a].get<double>()));
    for (const auto& [method, m] : point["methods"].items()) {
      std::string line = FormatDouble(point["values"][spec.plot_x].get<double>());
      for (size_t k = 0; k < panels.size(); ++k) {
        const Panel& pan = panels[k];
        double y = NAN;
        if (pan.parameter.empty()) {
          y = m[pan.metric].get<double>();
        } else if (m["parameters"].contains(pan.parameter) &&
                   m["parameters"][pan.parameter].contains(pan.metric)) {
          y = m["parameters"][pan.parameter][pan.metric].get<double>();
        }
        if (!(y > 0) || pan.metric == "bias" || pan.parameter.empty()) positive[k] = false;
        line += " " + (std::isnan(y) ? std::string("NaN") : FormatDouble(y));
      }
      series[method + others].push_back(line);
    }
  }
  std::string dat;
  std::vector<std::string> names;
  for (const auto& [name, lines] : series) {
    names.push_back(name);
    dat += "# " + name + "\n";
    for (const std::string& l : lines) dat += l + "\n";
    dat += "\n\n";
  }
  files.Add(dir + "/plot.dat", dat);
  const int cols = panels.size() > 1 ? 2 : 1;
  const int rows = static_cast<int>((panels.size() + cols - 1) / cols);
  std::string body;
  for (size_t k = 0; k < panels.size(); ++k) {
    const Panel& pan = panels[k];
    body += fmt::format("set title '{}'\nset xlabel '{}'\nset ylabel '{}'\n",
                        pan.parameter.empty() ? pan.metric : pan.parameter, Label(spec.plot_x),
                        MetricLabel(pan.metric, pan.parameter));
    body += positive[k] ? "set logscale y\n" : "unset logscale y\n";
    body += spec.plot_log_x ? "set logscale x\n" : "unset logscale x\n";
    body += "plot ";
    for (size_t s = 0; s < names.size(); ++s)
      body += fmt::format("{}'plot.dat' index {} using 1:{} with linespoints title '{}'",
                          s ? ", " : "", s, k + 2, names[s]);
    const auto ref = spec.reference.find(pan.parameter);
    if (ref != spec.reference.end() && (pan.metric == "scatter" || pan.metric == "rms"))
      body += fmt::format(", {} with lines dashtype 2 lw 2 title '{}'", FormatDouble(ref->second),
                          spec.reference_title);
    body += "\n";
  }
  std::string title =
      spec.name + ": " + std::to_string(spec.trials_per_point) + " trials per point";
  std::string gp = "# gnuplot script written by dtgcal study; run in this directory\n";
  gp += "set key left top font ',8'\nset grid\n";
  for (const auto& [term, file] :
       {std::pair<std::string, std::string>{
            fmt::format("svg size {},{} dynamic noenhanced", 640 * cols, 420 * rows), "plot.svg"},
        {fmt::format("pngcairo size {},{} noenhanced", 640 * cols, 420 * rows), "plot.png"}}) {
    gp += fmt::format("set terminal {}\nset output '{}'\nset multiplot layout {},{} title '{}'\n",
                      term, file, rows, cols, title);
    gp += body + "unset multiplot\nset output\n";
  }
  files.Add(dir + "/plot.gp", gp);
  return RenderInto(dir, dat, gp, files);
}

void RemoveStaleStudyFigure(const std::string& dir) {
  for (const char* name : {"/plot.svg", "/plot.png", "/plot.log"}) {
    std::error_code ec;  // absent is the usual case
    std::filesystem::remove(dir + name, ec);
  }
}

}  // namespace dtg::study

// The figure of a study: one panel per plotted parameter, the summary's metric against the
// plot's x axis, one line per method (and per value of every other varied axis), rendered by
// gnuplot (a subprocess) to plot.svg and plot.png with labelled axes and units.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dtg/output_set.h"
#include "dtg/study/study_output.h"

namespace dtg::study {

// The unit of an axis from its name's suffix ("misalignment_deg" -> "deg").
std::string AxisUnit(const std::string& axis);

// Stages the figure in `files`, with the study's other files: its data and gnuplot script
// (DIR/plot.dat, DIR/plot.gp) and, rendered by gnuplot in a private temporary directory now,
// DIR/plot.svg and DIR/plot.png. {true, ""} when all four are staged; else {false, why}: nothing
// to plot (no data or script staged), or gnuplot failed (its log's excerpt; data and script
// staged, so that the user can run gnuplot there). Throws dtg::Error (bad input, study.plot) when
// no temporary directory can be made.
PlotStatus StageStudyPlot(const std::string& dir, const StudySpec& spec,
                          const nlohmann::json& summary, OutputSet& files);

// After a commit without a figure: the figure of an earlier run in DIR (plot.svg, plot.png and
// the plot.log that earlier versions wrote) removed, so that no figure stands beside data it was
// not drawn from.
void RemoveStaleStudyFigure(const std::string& dir);

}  // namespace dtg::study

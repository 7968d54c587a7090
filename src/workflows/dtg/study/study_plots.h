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

// Stages the figure's data and gnuplot script (DIR/plot.dat, DIR/plot.gp) in `files`, with the
// study's other files; {true, ""} when staged, else {false, why there is nothing to plot}.
PlotStatus StageStudyPlot(const std::string& dir, const StudySpec& spec,
                          const nlohmann::json& summary, OutputSet& files);

// Once the set is committed: gnuplot renders DIR/plot.gp to plot.svg and plot.png.
PlotStatus RunStudyGnuplot(const std::string& dir);

}  // namespace dtg::study

// The figure of a study: one panel per plotted parameter, the summary's metric against the
// plot's x axis, one line per method (and per value of every other varied axis), rendered by
// gnuplot (a subprocess) to plot.svg and plot.png with labelled axes and units.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dtg/study/study_output.h"

namespace dtg::study {

// The unit of an axis from its name's suffix ("misalignment_deg" -> "deg").
std::string AxisUnit(const std::string& axis);

PlotStatus RenderStudyPlot(const std::string& dir, const StudySpec& spec,
                           const nlohmann::json& summary);

}  // namespace dtg::study

// The certificate's figures as inline SVG, drawn by gnuplot's svg terminal (a subprocess, as
// the study and Allan figures are): the residual of every row per position with the sigma of
// its measured mean as bars (the legend above the plot), the session's Allan curves per axis
// (allan_figure.h) and the history of comparable results (history_plot.h). The
// XML prolog and DOCTYPE gnuplot writes are removed, so the <svg> element goes straight into the
// HTML (no file, no network).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dtg/allan/allan_series.h"
#include "dtg/report/history_plot.h"
#include "dtg/render_dir.h"

namespace dtg::report {

struct ReportFigures {
  std::string residuals_svg, allan_svg;  // "<svg ...>...</svg>"; allan empty without series
  std::string history_svg;               // the gyro's history (history_plot.h); empty without
};

// `residuals` is the certificate's `residuals` array, `history` its `history` (dtg-gyro-history/1
// with `this_result`; null: no history figure), `limits` the specification's limits drawn in the
// history. Throws dtg::Error (bad input, `report.plot`) when gnuplot fails or is missing.
ReportFigures RenderReportFigures(const nlohmann::ordered_json& residuals,
                                  const std::vector<allan::AllanSeries>& allan,
                                  const std::string& title,
                                  const nlohmann::ordered_json& history = nullptr,
                                  const LimitLines& limits = {});

// Runs gnuplot on `script` (written into `dir` as NAME.gp, its log NAME.log) and returns the SVG
// file `svg` it wrote in `dir`. Throws dtg::Error (bad input, `report.plot`) when gnuplot fails,
// is missing or wrote no SVG.
std::string RunGnuplot(const RenderDir& dir, const std::string& name, const std::string& script,
                       const std::string& svg);

// The <svg> element of an SVG document (from "<svg" on).
std::string InlineSvg(const std::string& document);

}  // namespace dtg::report

// The certificate's Allan figure: one panel per axis (x, y), each start in one colour with one
// legend entry ("start s1: 8 series"), its series as thin lines and the band its positions' 68.3 %
// intervals span (the envelope), so that a plan of 8 or 32 positions reads the same and colours
// never repeat within a panel. The legend sits below the panels, off the data. (`dtgcal allan
// --plot` keeps its own figure: one entry per series, for one session's close look.)
#pragma once

#include <string>
#include <vector>

#include "dtg/allan/allan_series.h"

namespace dtg::report {

// The SVG document. Throws dtg::Error (bad input, `report.plot`) when gnuplot fails.
std::string CertificateAllanSvg(const std::vector<allan::AllanSeries>& series,
                                const std::string& title);

}  // namespace dtg::report

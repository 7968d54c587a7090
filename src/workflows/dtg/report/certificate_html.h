// The certificate as one self-contained HTML page: inline CSS, the figures as inline <svg>, no
// script, no link to any other file or host, laid out for A4 printing (the PDF is Chromium's
// print of this page). Everything shown comes from the dtg-certificate/1 document.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dtg/report/report_plots.h"

namespace dtg::report {

std::string CertificateHtml(const nlohmann::ordered_json& certificate,
                            const ReportFigures& figures);

// `text` with & < > " ' replaced by entities.
std::string HtmlEscape(const std::string& text);

}  // namespace dtg::report

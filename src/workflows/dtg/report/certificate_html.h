// The certificate as one self-contained HTML page: inline CSS, the figures as inline <svg>, no
// script, no link to any other file or host, laid out for A4 printing (the PDF is Chromium's
// print of this page). Every page of the print carries the certificate number and "page x of y"
// (CSS paged media: @page margin boxes, which Chromium prints), the lab's name, the draft mark
// and, for a simulated session, the SIMULATED watermark and footer. Everything shown comes from
// the dtg-certificate/1 document.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dtg/report/certificate_tables.h"
#include "dtg/report/report_plots.h"

namespace dtg::report {

std::string CertificateHtml(const nlohmann::ordered_json& certificate,
                            const ReportFigures& figures);

// `text` as the body of a CSS string literal ("..."): backslash, quote and line breaks escaped.
std::string CssString(const std::string& text);

}  // namespace dtg::report

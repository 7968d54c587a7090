// The PDF of the certificate: Chromium's own print of the HTML page (headless, A4 from the
// page's @page rule, no header or footer), so the PDF and the page a browser shows are one
// layout. Chromium runs as a subprocess with a private profile directory, sandbox off (it runs
// as root in CI containers) and a time limit.
#pragma once

#include <optional>
#include <string>

namespace dtg::report {

// $DTGCAL_CHROMIUM when set, else the first of chromium, chromium-browser, google-chrome on
// PATH; nullopt when none is found.
std::optional<std::string> FindChromium();

// The PDF bytes of `html`. Throws dtg::Error (bad input): `report.chromium` when no Chromium is
// found, `report.pdf` when it fails, times out (120 s) or writes no PDF.
std::string PrintPdf(const std::string& html);

}  // namespace dtg::report

#include "dtg/report/pdf_print.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "dtg/error.h"
#include "dtg/render_dir.h"

namespace dtg::report {

namespace {

bool Executable(const std::filesystem::path& p) {
  return std::filesystem::is_regular_file(p) && access(p.c_str(), X_OK) == 0;
}

// One word for the shell: 'text', with each ' written '\''.
std::string ShellQuoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::optional<std::string> FindChromium() {
  if (const char* env = std::getenv("DTGCAL_CHROMIUM"); env && *env)
    return Executable(env) ? std::optional<std::string>(env) : std::nullopt;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
      if (!dir.empty() && Executable(std::filesystem::path(dir) / name))
        return (std::filesystem::path(dir) / name).string();
  return std::nullopt;
}

std::string PrintPdf(const std::string& html) {
  const std::optional<std::string> chromium = FindChromium();
  if (!chromium)
    ThrowBadField("report.chromium",
                  "no Chromium to print the PDF (install the Debian package chromium, set "
                  "DTGCAL_CHROMIUM, or " +
                      RequestField("pdf", "false") + " for HTML and JSON only)",
                  {"pdf", "true", "", "", {{"pdf", "false"}}});
  const RenderDir dir("dtgcal-pdf", "report.pdf");
  std::ofstream(dir.path() / "certificate.html", std::ios::binary) << html;
  // Chromium's own command line (its switches, not dtgcal's options), one argument each, run
  // under a time limit. --no-pdf-header-footer is today's name of the switch,
  // --print-to-pdf-no-header the one older Chromium reads; each ignores the other.
  const std::vector<std::string> chromium_args = {
      "--headless",
      "--disable-gpu",
      "--no-sandbox",
      "--no-first-run",
      "--disable-extensions",
      "--disable-dev-shm-usage",
      "--user-data-dir=" + (dir.path() / "profile").string(),
      "--no-pdf-header-footer",
      "--print-to-pdf-no-header",
      "--print-to-pdf=" + (dir.path() / "certificate.pdf").string(),
      "file://" + (dir.path() / "certificate.html").string()};
  std::string cmd = "timeout 120 " + ShellQuoted(*chromium);
  for (const std::string& a : chromium_args) cmd += " " + ShellQuoted(a);
  cmd += " > " + ShellQuoted((dir.path() / "chromium.log").string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string pdf = dir.Read("certificate.pdf");
  if (rc != 0 || pdf.compare(0, 5, "%PDF-") != 0)
    ThrowBadInput("report.pdf", *chromium + " did not print the PDF (exit " +
                                    std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1) +
                                    "): " + dir.Read("chromium.log").substr(0, 400));
  return pdf;
}

}  // namespace dtg::report

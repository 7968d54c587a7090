#include "dtg/report/report_writer.h"

#include <filesystem>
#include <vector>

#include "dtg/app/gyro_spec.h"
#include "dtg/app/output_paths.h"
#include "dtg/error.h"
#include "dtg/report/certificate_dcc.h"
#include "dtg/report/certificate_html.h"
#include "dtg/report/certificate_lab.h"
#include "dtg/report/lab_file.h"
#include "dtg/report/pdf_print.h"
#include "dtg/report/report_plots.h"

namespace dtg::report {

std::string CertificatePath(const std::string& out_dir, const std::string& extension) {
  return (std::filesystem::path(out_dir) / ("certificate." + extension)).string();
}

namespace {

std::vector<std::string> Targets(const ReportRequest& rq) {
  return {CertificatePath(rq.out_dir, "html"), CertificatePath(rq.out_dir, "json"),
          CertificatePath(rq.out_dir, "dcc.xml"),
          rq.pdf ? CertificatePath(rq.out_dir, "pdf") : std::string()};
}

}  // namespace

void ReportRequest::Validate() const {
  // The session is BuildCertificate's to check: certify knows it only once the run has named it.
  app::RequireField("archive", !certificate.archive.empty());
  app::RequireField("out_dir", !out_dir.empty());
  app::RefuseStandardOutput("out_dir", out_dir, "a directory");
  const std::vector<std::string> targets = Targets(*this);
  app::CheckOutputPaths({{"archive", certificate.archive},
                         {"spec_file", certificate.spec_file},
                         {"lab_file", certificate.lab_file}},
                        {{"out_dir", targets[0], true},
                         {"out_dir", targets[1], true},
                         {"out_dir", targets[2], true},
                         {"out_dir", targets[3], true}});
}

void CheckReportTargets(const ReportRequest& rq) {
  rq.Validate();
  for (const std::string& p : Targets(rq)) {
    std::error_code ec;
    if (!p.empty() && std::filesystem::exists(std::filesystem::symlink_status(p, ec)))
      ThrowBadField("report.exists",
                    p + " exists: a certificate is never overwritten (choose another " +
                        RequestField("out_dir") + ")",
                    {"out_dir", rq.out_dir, "", "", {{"out_dir", ""}}});
  }
  // A bad specification or lab file is refused before the work (certify: before the run), not
  // after it; so are the details the operator gave.
  if (!rq.certificate.spec_file.empty()) app::ReadGyroSpecWithLimits(rq.certificate.spec_file);
  if (!rq.certificate.lab_file.empty())
    RequireChain(ReadLabFile(rq.certificate.lab_file), rq.certificate.archive);
  rq.certificate.details.Validate();
  if (rq.pdf && !FindChromium())
    ThrowBadField("report.chromium",
                  "no Chromium to print the PDF (install the Debian package chromium, set "
                  "DTGCAL_CHROMIUM, or " +
                      RequestField("pdf", "false") + " for HTML and JSON only); nothing written",
                  {"pdf", "true", "", "", {{"pdf", "false"}}});
}

RenderedCertificate RenderCertificate(const Certificate& c, bool pdf) {
  LimitLines limits;  // the specification's, drawn in the history
  for (const auto* list : {&c.json["parameters"], &c.json["drift"]})
    for (const auto& line : *list)
      if (line.contains("spec"))
        limits[line["name"]] = {line["spec"]["low"].get<double>(),
                                line["spec"]["high"].get<double>()};
  const ReportFigures figures =
      RenderReportFigures(c.json["residuals"], c.allan,
                          c.json["certificate_number"].get<std::string>() + " (" +
                              c.json["session"]["gyro"].get<std::string>() + ")",
                          c.json["history"], limits);
  RenderedCertificate out;
  out.html = CertificateHtml(c.json, figures);
  out.json = c.json.dump(2) + "\n";
  out.dcc = CertificateDcc(c.json);
  if (pdf) out.pdf = PrintPdf(out.html);
  return out;
}

ReportFiles WriteReport(const ReportRequest& rq, OutputSet* outputs) {
  CheckReportTargets(rq);
  ReportFiles files;
  files.html = CertificatePath(rq.out_dir, "html");
  files.json = CertificatePath(rq.out_dir, "json");
  files.dcc = CertificatePath(rq.out_dir, "dcc.xml");
  if (rq.pdf) files.pdf = CertificatePath(rq.out_dir, "pdf");
  const Certificate c = BuildCertificate(rq.certificate);
  const RenderedCertificate r = RenderCertificate(c, rq.pdf);

  std::error_code ec;
  std::filesystem::create_directories(rq.out_dir, ec);
  if (ec) ThrowBadInput("report.out", "cannot create " + rq.out_dir + ": " + ec.message());
  OutputSet own_files;
  OutputSet& staged = outputs ? *outputs : own_files;
  staged.Add(files.json, r.json);
  staged.Add(files.html, r.html);
  staged.Add(files.dcc, r.dcc);
  if (rq.pdf) staged.Add(files.pdf, r.pdf);
  if (!outputs) staged.Commit();
  FillReportFiles(c, r, &files);
  return files;
}

void FillReportFiles(const Certificate& c, const RenderedCertificate& r, ReportFiles* files) {
  files->certificate_number = c.json["certificate_number"].get<std::string>();
  files->valid_calibration = c.json["valid_calibration"].get<bool>();
  if (!c.json["specification"].is_null())
    files->decision = c.json["specification"]["decision"].get<std::string>();
  files->pdf_bytes = r.pdf.size();
}

}  // namespace dtg::report

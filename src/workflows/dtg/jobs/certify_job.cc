#include "dtg/jobs/certify_job.h"

#include <vector>

#include "dtg/app/output_paths.h"
#include "dtg/output_set.h"
#include "dtg/report/certificate_lab.h"
#include "dtg/report/lab_file.h"
#include "dtg/request_checks.h"

namespace dtg::jobs {

namespace {

// The certificate's request; the session is known once the run has named it.
report::ReportRequest ReportOf(const CertifyJobRequest& r, const std::string& session) {
  report::ReportRequest rq;
  rq.certificate.archive = r.certify.run.archive;
  rq.certificate.session = session;
  rq.certificate.spec_file = r.certify.spec_file;
  rq.certificate.lab_file = r.lab_file;
  rq.certificate.details = r.details;
  rq.out_dir = r.out_dir;
  rq.pdf = r.pdf;
  return rq;
}

}  // namespace

void CertifyJobRequest::Validate() const {
  // Certify writes its csv and json after the run: over the specification the certificate reads
  // next, or over a certificate file, they would spoil the certificate after an hour's session.
  // Checked first: a clash is the better message than certify's own "no such directory" for a
  // file meant for the report's directory.
  app::RefuseStandardOutput("out_dir", out_dir, "a directory");
  std::vector<app::NamedPath> outputs = {{"csv", certify.csv_file}, {"json", certify.json_file}};
  if (!out_dir.empty())
    for (const char* extension : {"html", "json", "pdf"})
      if (pdf || std::string(extension) != "pdf")
        outputs.push_back({"out_dir", report::CertificatePath(out_dir, extension), true});
  app::CheckOutputPaths(
      {{"spec_file", out_dir.empty() ? "" : certify.spec_file}, {"lab_file", lab_file}}, outputs);
  certify.Validate();
  details.Validate();
  if (!out_dir.empty()) ReportOf(*this, "").Validate();
}

CertifyJobOutcome Certify(const CertifyJobRequest& r, const CertifyJobHooks& hooks) {
  r.Validate();
  if (!r.out_dir.empty()) report::CheckReportTargets(ReportOf(r, ""));
  // A bad lab file costs no stand time: read before the run (CheckReportTargets read it too).
  std::optional<report::LabFile> lab;
  if (!r.lab_file.empty()) lab = report::ReadLabFile(r.lab_file);
  // The run checks the register's due dates under the given lab's policy (else the kept lab's).
  app::CertifyRequest certify = r.certify;
  if (lab) certify.run.past_due_policy = lab->past_due;
  CertifyJobOutcome out;
  // Certify's csv and json and the certificate's files are one set, renamed together at the end:
  // a certificate that fails (or a signal) leaves none of them.
  OutputSet files;
  out.certify = app::Certify(certify, hooks.certify, &files);
  if (out.certify.run.outcome == app::RunOutcome::kInterrupted) return out;
  if (hooks.certified) hooks.certified(out.certify);
  if (!r.out_dir.empty())
    out.report = report::WriteReport(ReportOf(r, out.certify.session_name), &files);
  else if (lab)
    report::KeepLab(r.certify.run.archive, *lab);
  files.Commit();
  return out;
}

}  // namespace dtg::jobs

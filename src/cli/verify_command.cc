// dtgcal verify FILE (--lab LAB.yaml | --archive A.db) [--signature SIG]
// Is FILE (a certificate's HTML, JSON, DCC, PDF or its certificate.sig) a copy of a certificate
// that a signatory of the lab signed (dtg/report/verify.h)? Exit 0 valid, 3 invalid or unsigned.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/report/verify.h"

namespace dtg::cli {

namespace {

int RunVerify(const report::VerifyRequest& r) {
  const report::VerifyOutcome out = report::Verify(r);
  if (!out.valid) {
    TextOut() << "INVALID: " << r.file << "\n  " << out.reason << "\n";
    if (!out.signature_source.empty()) TextOut() << "  signature: " << out.signature_source << "\n";
    return 3;  // the contract's "the data cannot answer": not a signed copy
  }
  TextOut() << "VALID: " << r.file << "\n  certificate " << out.certificate_number << " (version "
            << out.version << "), " << out.reason << "\n  signature: " << out.signature_source
            << "\n";
  for (const std::string& f : out.checked) TextOut() << "  SHA-256 as signed: " << f << "\n";
  return 0;
}

}  // namespace

void RegisterVerify(CLI::App& app, Action* action);
const CommandRegistration kRegistration("verify", &RegisterVerify);

void RegisterVerify(CLI::App& app, Action* action) {
  auto r = std::make_shared<report::VerifyRequest>();
  CLI::App* sub = app.add_subcommand(
      "verify",
      "Check a copy of an approved certificate (its HTML, JSON, DCC or PDF, or its "
      "certificate.sig) against the lab file's signatories' keys: exit 0 when it is the file a "
      "signatory signed, 3 when it is unsigned or any byte of it or of its signature changed.");
  sub->add_option("file", r->file, "the certificate file or certificate.sig")->required();
  sub->add_option("--signature", r->signature_file,
                  "the signature file (default: FILE itself when it is one, else certificate.sig "
                  "beside FILE, else the archive's approvals)");
  sub->add_option("--lab", r->lab_file,
                  "lab file (dtg-lab/1) whose signatories' public keys are trusted (default: the "
                  "archive's)");
  sub->add_option("--archive", r->archive,
                  "session archive: its lab file when --lab is not given, and its approved "
                  "certificates, where a copy without its certificate.sig is looked up");
  sub->callback([r, action] { *action = [r] { return RunVerify(*r); }; });
}

}  // namespace dtg::cli

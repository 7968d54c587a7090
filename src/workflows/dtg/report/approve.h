// The `approve` workflow: a certificate approved and signed by one of the lab's signatories. The
// certificate of the session's latest result is built as `report` builds it (the same number as
// its draft), marked approved (no longer a DRAFT: the authorisation block names the signatory,
// role and date, and the key that signed), and its files (certificate.html, .json, .dcc.xml and,
// unless pdf is false, .pdf) are hashed (SHA-256) into a manifest that the signatory's Ed25519
// key signs: certificate.sig (signature.h). The approved files, the manifest and the signature are
// stored append-only in the archive (table approvals) before the files are written.
//
// An approved certificate is never approved again: a second approval of the same certificate is
// refused unless it is an amendment (amendment_reason given), which is a new certificate, number
// NUMBER-A1, -A2 ..., version 2, 3 ..., that says what it substitutes and why (ISO/IEC 17025:2017
// 7.8.8; the DCC's reportAmendedSubstituted).
#pragma once

#include <string>

#include "dtg/report/report_writer.h"

namespace dtg::report {

// Request fields (dtg/error.h): the report's (archive, session, gyro, spec_file, lab_file, the
// details', out_dir, pdf), signatory, key_file, amendment_reason.
struct ApproveRequest {
  ReportRequest report;
  std::string signatory;         // as the lab file lists the signatory
  std::string key_file;          // the signatory's dtg-signing-key/1 file (dtgcal keygen)
  std::string amendment_reason;  // given: an amendment of the approved certificate, and why
  // Throws dtg::Error (bad input, request.<field>): the report's, signatory and key_file given,
  // an amendment reason of more than one line, and no output (the certificate's files and
  // certificate.sig) an input.
  void Validate() const;
};

struct ApproveOutcome {
  ReportFiles files;
  std::string signature_file;  // DIR/certificate.sig
  std::string certificate_number;
  int version = 1;
  std::string amends;  // the number this one substitutes; empty for version 1
  std::string public_key;
};

// DIR/certificate.sig.
std::string SignaturePath(const std::string& out_dir);

// The workflow's entry. Throws dtg::Error (bad input) as Validate, CheckReportTargets and
// BuildCertificate do; `report.exists` for an existing certificate.sig; `key.*` for the key file;
// `approve.no-lab` (no lab file given nor kept: no signatories), `request.signatory` (not one of
// the lab file's signatories), `approve.no-public-key` (the signatory has no public_key in the lab
// file), `approve.key-mismatch` (the key file's public key is not the lab file's for the
// signatory), `approve.approved` (approved already; its remedy: amendment_reason),
// `request.amendment_reason` (an amendment of a certificate never approved).
ApproveOutcome Approve(const ApproveRequest& request);

}  // namespace dtg::report

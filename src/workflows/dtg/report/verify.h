// The `verify` workflow: is a copy of an approved certificate the one a signatory of the lab
// signed? FILE is one of the certificate's files (certificate.html, .json, .dcc.xml, .pdf, under
// any name) or its certificate.sig. The signature (signature.h) is the one given, else FILE
// itself when it is a signature file, else certificate.sig beside FILE, else, with an archive,
// the archive's approval whose manifest lists FILE's SHA-256. Valid when:
//   - the signature verifies (Ed25519) over its manifest with the manifest's public key;
//   - that key is the lab file's public key of the signatory the manifest names (the lab file
//     given, else the archive's);
//   - FILE's SHA-256 is the manifest's for FILE's name (any of the manifest's entries for a file
//     renamed); for a signature file, every file it lists that lies beside it matches, and at
//     least one does.
// Any byte changed in FILE, in the manifest or in the signature makes it invalid.
#pragma once

#include <string>
#include <vector>

namespace dtg::report {

// Request fields (dtg/error.h): file, signature_file, lab_file, archive.
struct VerifyRequest {
  std::string file;
  std::string signature_file;  // empty: found as above
  std::string lab_file;        // the signatories' public keys; empty: the archive's lab
  std::string archive;         // empty: none (no kept lab, no approvals to look FILE up in)
  // Throws dtg::Error (bad input, request.<field>): file not given; neither lab_file nor archive.
  void Validate() const;
};

struct VerifyOutcome {
  bool valid = false;
  std::string reason;  // why not valid (or what was checked when valid)
  std::string certificate_number, signatory, role, signed_utc, public_key;
  int version = 0;
  std::string signature_source;      // the signature file, or ARCHIVE: approval N
  std::vector<std::string> checked;  // the files whose SHA-256 matched the manifest
};

// The workflow's entry: an unsigned or tampered file is an outcome (valid false), not an error.
// Throws dtg::Error (bad input) as Validate does, `verify.read` when FILE (or the signature file
// given) cannot be read, `lab.*` for the lab file, and as hw::Archive does.
VerifyOutcome Verify(const VerifyRequest& request);

}  // namespace dtg::report

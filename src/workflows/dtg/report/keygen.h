// The `keygen` workflow: a signatory's Ed25519 key pair (signature.h) in a key file that only its
// owner may read (mode 0600, never overwritten), and the public key to list in the lab file
// (`signatories: - {name, role, public_key}`), which approve signs with and verify checks.
#pragma once

#include <string>

namespace dtg::report {

// Request fields (dtg/error.h): signatory, out, lab_file, lab_out.
struct KeygenRequest {
  std::string signatory;  // the name, as the lab file lists it
  std::string out;        // the key file to write
  // Both or neither: a copy of lab_file written to lab_out with the signatory's public_key added
  // (lab_key.h), the lab file to give to approve and verify from then on.
  std::string lab_file;
  std::string lab_out;
  // Throws dtg::Error (bad input, request.<field>): signatory and out given, the name one line,
  // lab_file and lab_out both or neither, no output an input or the other output.
  void Validate() const;
};

struct KeygenOutcome {
  std::string key_file;
  std::string public_key;  // "ed25519:<base64>"
  std::string lab_out;     // written when lab_file was given
};

// Throws dtg::Error (bad input) as Validate does, `keygen.exists` when `out` or `lab_out` exists
// (a key is never replaced: the certificates it signed stay verifiable only with its public key;
// a lab file is a controlled document), `keygen.write` when one cannot be written, and what
// LabTextWithKey throws for the lab file. Nothing is written unless everything is: the lab file's
// copy is made in memory before the key file is created, and the key file is removed again when
// the copy cannot be written.
KeygenOutcome Keygen(const KeygenRequest& request);

}  // namespace dtg::report

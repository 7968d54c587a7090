// The `keygen` workflow: a signatory's Ed25519 key pair (signature.h) in a key file that only its
// owner may read (mode 0600, never overwritten), and the public key to list in the lab file
// (`signatories: - {name, role, public_key}`), which approve signs with and verify checks.
#pragma once

#include <string>

namespace dtg::report {

// Request fields (dtg/error.h): signatory, out.
struct KeygenRequest {
  std::string signatory;  // the name, as the lab file lists it
  std::string out;        // the key file to write
  // Throws dtg::Error (bad input, request.<field>): both given, the name one line.
  void Validate() const;
};

struct KeygenOutcome {
  std::string key_file;
  std::string public_key;  // "ed25519:<base64>"
};

// Throws dtg::Error (bad input) as Validate does, `keygen.exists` when `out` exists (a key is
// never replaced: the certificates it signed stay verifiable only with its public key),
// `keygen.write` when it cannot be written.
KeygenOutcome Keygen(const KeygenRequest& request);

}  // namespace dtg::report

// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex: the fingerprint of the exported
// measurements a certificate names, so that a reader can check that the file they hold
// (`dtgcal export ... --csv F`, then `sha256sum F`) is the one that was certified. Written here
// (one compression function, ~60 lines) rather than linking libcrypto: the certificate needs one
// digest, and every installed library becomes a dependency of the .deb and of the consumers of
// the exported CMake package.
#pragma once

#include <string>

namespace dtg::report {

std::string Sha256Hex(const std::string& bytes);

}  // namespace dtg::report

// Ed25519 signatures of approved certificates (RFC 8032, through libsodium's crypto_sign): a
// signatory's key pair, its key file, and the signature manifest that approve writes and verify
// reads.
//
// Key file (`dtg-signing-key/1`, written by `dtgcal keygen`, mode 0600; the secret stays with the
// signatory, the lab file lists the public key):
//   format: dtg-signing-key/1
//   signatory: A. N. Example
//   public_key: ed25519:<32 bytes, base64>
//   secret_seed: <the 32-byte seed of RFC 8032 5.1.5, base64>
//
// Signature file (`certificate.sig`, `dtg-signature/1`): the manifest, one `key value` per line,
// then the signature of the manifest's bytes (every line before `signature`):
//   dtg-signature/1
//   certificate EX-2026-0001
//   version 1
//   signatory A. N. Example
//   role Head of laboratory
//   signed 2026-12-15T09:00:00Z
//   public-key ed25519:<base64>
//   sha256 certificate.html <64 hex digits>
//   sha256 certificate.json <...>
//   sha256 certificate.dcc.xml <...>
//   sha256 certificate.pdf <...>          (when printed)
//   signature ed25519:<64 bytes, base64>
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dtg::report {

using PublicKey = std::array<std::uint8_t, 32>;
using SecretSeed = std::array<std::uint8_t, 32>;
using SignatureBytes = std::array<std::uint8_t, 64>;

struct SigningKey {
  std::string signatory;
  PublicKey public_key{};
  SecretSeed seed{};
};

// A new key pair from the system's random source.
SigningKey GenerateSigningKey(const std::string& signatory);

// "ed25519:<base64>" and back. ParsePublicKey throws dtg::Error (bad input, `id`) naming `what`.
std::string PublicKeyText(const PublicKey& key);
PublicKey ParsePublicKey(const std::string& text, const std::string& id, const std::string& what);

std::string KeyFileText(const SigningKey& key);
// Throws dtg::Error (bad input): `key.read` (unreadable), `key.format` (not dtg-signing-key/1, a
// line missing, a key that does not decode, a seed whose public key is not the file's).
SigningKey ReadKeyFile(const std::string& path);

SignatureBytes Sign(const SecretSeed& seed, const std::string& message);
bool VerifySignature(const PublicKey& key, const std::string& message,
                     const SignatureBytes& signature);

struct SignatureManifest {
  std::string certificate_number;
  int version = 1;
  std::string signatory, role, signed_utc;
  PublicKey public_key{};
  std::vector<std::pair<std::string, std::string>> files;  // (file name, SHA-256 hex)
  // The bytes that are signed: the manifest's lines, each ending in '\n'.
  std::string Text() const;
};

// The manifest and its signature as the signature file holds them.
std::string SignatureFileText(const SignatureManifest& manifest, const SignatureBytes& signature);

struct SignatureFile {
  SignatureManifest manifest;
  std::string signed_text;  // the bytes the signature is of, as read
  SignatureBytes signature{};
};

// Throws dtg::Error (bad input, `verify.format`): not dtg-signature/1, a line out of place, a key
// or signature that does not decode.
SignatureFile ParseSignatureFile(const std::string& text, const std::string& source);

}  // namespace dtg::report

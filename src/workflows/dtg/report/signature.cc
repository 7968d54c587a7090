#include "dtg/report/signature.h"

#include <sodium.h>

#include <sstream>

#include "dtg/error.h"
#include "dtg/input_file.h"

namespace dtg::report {

namespace {

constexpr InputKind kKeyInput{"key", "signing key file", 64 * 1024};

void InitSodium() {
  // sodium_init is idempotent and thread-safe; it fails only without a random source.
  if (sodium_init() < 0) ThrowBadInput("key.random", "libsodium could not be initialised");
}

std::string Base64(const std::uint8_t* data, std::size_t n) {
  std::string out(sodium_base64_ENCODED_LEN(n, sodium_base64_VARIANT_ORIGINAL), '\0');
  sodium_bin2base64(out.data(), out.size(), data, n, sodium_base64_VARIANT_ORIGINAL);
  out.resize(out.find('\0'));
  return out;
}

// Decodes exactly N bytes of base64; false when the text is not that.
template <std::size_t N>
bool FromBase64(const std::string& text, std::array<std::uint8_t, N>* out) {
  std::size_t n = 0;
  const char* end = nullptr;
  if (sodium_base642bin(out->data(), N, text.data(), text.size(), nullptr, &n, &end,
                        sodium_base64_VARIANT_ORIGINAL) != 0)
    return false;
  return n == N && end == text.data() + text.size();
}

void KeyPair(const SecretSeed& seed, PublicKey* pk, std::array<std::uint8_t, 64>* sk) {
  InitSodium();
  crypto_sign_seed_keypair(pk->data(), sk->data(), seed.data());
}

// "KEY VALUE" of one manifest line (the value may hold blanks).
bool SplitLine(const std::string& line, std::string* key, std::string* value) {
  const std::size_t sp = line.find(' ');
  if (sp == std::string::npos || sp == 0) return false;
  *key = line.substr(0, sp);
  *value = line.substr(sp + 1);
  return !value->empty();
}

}  // namespace

SigningKey GenerateSigningKey(const std::string& signatory) {
  InitSodium();
  SigningKey k;
  k.signatory = signatory;
  randombytes_buf(k.seed.data(), k.seed.size());
  std::array<std::uint8_t, 64> sk{};
  KeyPair(k.seed, &k.public_key, &sk);
  sodium_memzero(sk.data(), sk.size());
  return k;
}

std::string PublicKeyText(const PublicKey& key) {
  return "ed25519:" + Base64(key.data(), key.size());
}

PublicKey ParsePublicKey(const std::string& text, const std::string& id, const std::string& what) {
  PublicKey k{};
  if (text.rfind("ed25519:", 0) != 0 || !FromBase64(text.substr(8), &k))
    ThrowBadInput(id, what + " '" + Excerpt(text) +
                          "' is not an Ed25519 public key (ed25519: and 32 bytes in base64)");
  return k;
}

std::string KeyFileText(const SigningKey& key) {
  return "format: dtg-signing-key/1\nsignatory: " + key.signatory +
         "\npublic_key: " + PublicKeyText(key.public_key) +
         "\nsecret_seed: " + Base64(key.seed.data(), key.seed.size()) + "\n";
}

SigningKey ReadKeyFile(const std::string& path) {
  const std::string text = ReadInputFile(path, kKeyInput);
  std::istringstream in(text);
  std::string line, format, pk_text, seed_text;
  SigningKey k;
  while (std::getline(in, line)) {
    const std::size_t colon = line.find(": ");
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon), value = line.substr(colon + 2);
    if (key == "format") format = value;
    if (key == "signatory") k.signatory = value;
    if (key == "public_key") pk_text = value;
    if (key == "secret_seed") seed_text = value;
  }
  if (format != "dtg-signing-key/1")
    ThrowBadInput("key.format",
                  path + ": not a signing key file (expected 'format: dtg-signing-key/1')");
  if (k.signatory.empty() || pk_text.empty() || seed_text.empty())
    ThrowBadInput("key.format", path + ": needs signatory, public_key and secret_seed");
  k.public_key = ParsePublicKey(pk_text, "key.format", path + ": public_key");
  if (!FromBase64(seed_text, &k.seed))
    ThrowBadInput("key.format", path + ": secret_seed is not 32 bytes in base64");
  PublicKey derived{};
  std::array<std::uint8_t, 64> sk{};
  KeyPair(k.seed, &derived, &sk);
  sodium_memzero(sk.data(), sk.size());
  if (derived != k.public_key)
    ThrowBadInput("key.format", path + ": the secret seed does not belong to its public_key");
  return k;
}

SignatureBytes Sign(const SecretSeed& seed, const std::string& message) {
  PublicKey pk{};
  std::array<std::uint8_t, 64> sk{};
  KeyPair(seed, &pk, &sk);
  SignatureBytes sig{};
  crypto_sign_detached(sig.data(), nullptr, reinterpret_cast<const unsigned char*>(message.data()),
                       message.size(), sk.data());
  sodium_memzero(sk.data(), sk.size());
  return sig;
}

bool VerifySignature(const PublicKey& key, const std::string& message,
                     const SignatureBytes& signature) {
  InitSodium();
  return crypto_sign_verify_detached(signature.data(),
                                     reinterpret_cast<const unsigned char*>(message.data()),
                                     message.size(), key.data()) == 0;
}

std::string SignatureManifest::Text() const {
  std::string t = "dtg-signature/1\n";
  t += "certificate " + certificate_number + "\n";
  t += "version " + std::to_string(version) + "\n";
  t += "signatory " + signatory + "\n";
  t += "role " + role + "\n";
  t += "signed " + signed_utc + "\n";
  t += "public-key " + PublicKeyText(public_key) + "\n";
  for (const auto& [name, sha] : files) t += "sha256 " + name + " " + sha + "\n";
  return t;
}

std::string SignatureFileText(const SignatureManifest& m, const SignatureBytes& signature) {
  return m.Text() + "signature ed25519:" + Base64(signature.data(), signature.size()) + "\n";
}

SignatureFile ParseSignatureFile(const std::string& text, const std::string& source) {
  auto bad = [&](const std::string& what) {
    ThrowBadInput("verify.format", source + ": not a dtgcal signature file (" + what + ")");
  };
  SignatureFile f;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != "dtg-signature/1") bad("expected dtg-signature/1");
  f.signed_text = line + "\n";
  const char* const order[] = {"certificate", "version", "signatory",
                               "role",        "signed",  "public-key"};
  std::string key, value;
  for (const char* expected : order) {
    if (!std::getline(in, line) || !SplitLine(line, &key, &value) || key != expected)
      bad(std::string("expected the line '") + expected + " ...'");
    f.signed_text += line + "\n";
    if (key == "certificate") f.manifest.certificate_number = value;
    if (key == "version") {
      try {
        f.manifest.version = std::stoi(value);
      } catch (const std::exception&) {
        bad("version is not a number");
      }
    }
    if (key == "signatory") f.manifest.signatory = value;
    if (key == "role") f.manifest.role = value;
    if (key == "signed") f.manifest.signed_utc = value;
    if (key == "public-key")
      f.manifest.public_key = ParsePublicKey(value, "verify.format", source + ": public-key");
  }
  bool signed_line = false;
  while (std::getline(in, line)) {
    if (!SplitLine(line, &key, &value)) bad("a line without a value");
    if (key == "sha256") {
      const std::size_t sp = value.rfind(' ');
      if (sp == std::string::npos || value.size() - sp - 1 != 64) bad("a sha256 line");
      f.manifest.files.emplace_back(value.substr(0, sp), value.substr(sp + 1));
      f.signed_text += line + "\n";
    } else if (key == "signature") {
      if (value.rfind("ed25519:", 0) != 0 || !FromBase64(value.substr(8), &f.signature))
        bad("the signature is not 64 bytes of Ed25519 in base64");
      signed_line = true;
      break;
    } else {
      bad("unknown line '" + Excerpt(key) + "'");
    }
  }
  if (!signed_line) bad("no signature line");
  if (std::getline(in, line) && !line.empty()) bad("text after the signature");
  return f;
}

}  // namespace dtg::report

// Ed25519 through signature.h against RFC 8032's own test vector (section 7.1, TEST 1: the seed,
// its public key and the signature of the empty message), and the signature file read back as
// written, any changed byte of it refused.
#include "dtg/report/signature.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "dtg/error.h"

namespace dtg::report {
namespace {

template <std::size_t N>
std::array<std::uint8_t, N> FromHex(const std::string& hex) {
  std::array<std::uint8_t, N> out{};
  for (std::size_t k = 0; k < N; ++k) out[k] = std::stoi(hex.substr(2 * k, 2), nullptr, 16);
  return out;
}

const SecretSeed kSeed =
    FromHex<32>("9d61b19deffd5a60ba844af492ec2cc44449c5697b326919703bac031cae7f60");
const PublicKey kPublic =
    FromHex<32>("d75a980182b10ab7d54bfed3c964073a0ee172f3daa62325af021a68f707511a");
const SignatureBytes kEmptySignature = FromHex<64>(
    "e5564300c360ac729086e2cc806e828a84877f1eb8e5d974d873e065224901555fb8821590a33bacc61e39701cf9"
    "b46bd25bf5f0595bbe24655141438e7a100b");

TEST(Signature, Rfc8032TestVectorOne) {
  EXPECT_EQ(Sign(kSeed, ""), kEmptySignature);
  EXPECT_TRUE(VerifySignature(kPublic, "", kEmptySignature));
  SignatureBytes flipped = kEmptySignature;
  flipped[10] ^= 1;
  EXPECT_FALSE(VerifySignature(kPublic, "", flipped));
  EXPECT_FALSE(VerifySignature(kPublic, "x", kEmptySignature));
}

TEST(Signature, PublicKeyTextRoundTripsAndRefusesOtherText) {
  const std::string text = PublicKeyText(kPublic);
  EXPECT_EQ(text.rfind("ed25519:", 0), 0u);
  EXPECT_EQ(ParsePublicKey(text, "t.id", "key"), kPublic);
  EXPECT_THROW(ParsePublicKey("rsa:" + text.substr(8), "t.id", "key"), Error);
  EXPECT_THROW(ParsePublicKey(text.substr(0, text.size() - 4), "t.id", "key"), Error);
}

TEST(Signature, SignatureFileReadsAsWrittenAndAnyChangeFails) {
  SignatureManifest m;
  m.certificate_number = "EX-1";
  m.version = 2;
  m.signatory = "A. N. Example";
  m.role = "Head";
  m.signed_utc = "2026-01-01T00:00:00Z";
  m.public_key = kPublic;
  m.files = {{"certificate.html", std::string(64, 'a')}};
  const std::string text = SignatureFileText(m, Sign(kSeed, m.Text()));
  const SignatureFile f = ParseSignatureFile(text, "t.sig");
  EXPECT_EQ(f.signed_text, m.Text());
  EXPECT_EQ(f.manifest.version, 2);
  EXPECT_EQ(f.manifest.signatory, "A. N. Example");
  ASSERT_EQ(f.manifest.files.size(), 1u);
  EXPECT_TRUE(VerifySignature(f.manifest.public_key, f.signed_text, f.signature));
  // One byte changed in the manifest (a hash digit): it reads, the signature no longer holds.
  std::string changed = text;
  changed[changed.find(std::string(64, 'a'))] = 'b';
  const SignatureFile g = ParseSignatureFile(changed, "t.sig");
  EXPECT_FALSE(VerifySignature(g.manifest.public_key, g.signed_text, g.signature));
  EXPECT_THROW(ParseSignatureFile("dtg-signature/2\n", "t.sig"), Error);
  EXPECT_THROW(ParseSignatureFile(text.substr(0, text.rfind("signature ")), "t.sig"), Error);
}

TEST(Signature, KeyFileReadsBackAndItsSeedMustMatchItsKey) {
  const SigningKey k = GenerateSigningKey("B. Sample");
  const std::string path = ::testing::TempDir() + "/sign_test.key";
  std::FILE* f = std::fopen(path.c_str(), "w");
  const std::string text = KeyFileText(k);
  std::fputs(text.c_str(), f);
  std::fclose(f);
  const SigningKey back = ReadKeyFile(path);
  EXPECT_EQ(back.signatory, "B. Sample");
  EXPECT_EQ(back.public_key, k.public_key);
  EXPECT_TRUE(VerifySignature(back.public_key, "m", Sign(back.seed, "m")));
  // Another key's public key with this seed: refused.
  std::string other = text;
  const std::size_t at = other.find("public_key: ") + 12;
  other.replace(at, other.find('\n', at) - at, PublicKeyText(kPublic));
  f = std::fopen(path.c_str(), "w");
  std::fputs(other.c_str(), f);
  std::fclose(f);
  try {
    ReadKeyFile(path);
    ADD_FAILURE() << "accepted a seed of another key";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "key.format");
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace dtg::report

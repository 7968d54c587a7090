#include "dtg/report/verify.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "dtg/app/output_paths.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/report/lab_file.h"
#include "dtg/report/sha256.h"
#include "dtg/report/signature.h"

namespace dtg::report {

namespace {

namespace fs = std::filesystem;

// A certificate's PDF with its figures is a few MiB; nothing larger is a certificate.
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{256} << 20;

// The bytes of `path` (binary: a PDF), or nullopt when it does not exist.
std::optional<std::string> ReadBytes(const std::string& path, bool must_exist) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    if (!must_exist) return std::nullopt;
    ThrowBadInput("verify.read", path + ": no such file");
  }
  if (fs::file_size(path, ec) > kMaxFileBytes)
    ThrowBadInput("verify.read", path + ": larger than any certificate (256 MiB)");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in.good() && !in.eof()) ThrowBadInput("verify.read", path + ": cannot be read");
  return bytes.str();
}

bool LooksLikeSignature(const std::string& bytes) {
  return bytes.rfind("dtg-signature/1\n", 0) == 0;
}

LabFile LabOf(const VerifyRequest& rq) {
  if (!rq.lab_file.empty()) return ReadLabFile(rq.lab_file);
  hw::Archive a(rq.archive, hw::OpenMode::kReadOnly);
  const std::optional<hw::LabRecord> kept = a.CurrentLab();
  if (!kept)
    ThrowBadField("verify.no-lab",
                  rq.archive + ": no lab file is kept, so no signatory's key is known (give " +
                      RequestField("lab_file") + ")",
                  {"lab_file", "", "", "", {{"lab_file", ""}}});
  return ParseLabFile(kept->yaml, rq.archive + ": lab v" + std::to_string(kept->version));
}

VerifyOutcome Invalid(VerifyOutcome out, const std::string& reason) {
  out.valid = false;
  out.reason = reason;
  return out;
}

// The signature text for FILE and where it came from; nullopt: unsigned.
std::optional<std::pair<std::string, std::string>> FindSignature(const VerifyRequest& rq,
                                                                 const std::string& bytes) {
  if (!rq.signature_file.empty())
    return std::make_pair(*ReadBytes(rq.signature_file, true), rq.signature_file);
  if (LooksLikeSignature(bytes)) return std::make_pair(bytes, rq.file);
  const std::string beside = (fs::path(rq.file).parent_path() / "certificate.sig").string();
  if (const auto sig = ReadBytes(beside, false)) return std::make_pair(*sig, beside);
  if (rq.archive.empty()) return std::nullopt;
  const std::string sha = Sha256Hex(bytes);
  hw::Archive a(rq.archive, hw::OpenMode::kReadOnly);
  for (const hw::ApprovalRecord& r : a.Approvals())
    if (r.manifest.find(" " + sha + "\n") != std::string::npos)
      return std::make_pair(r.manifest + "signature " + r.signature + "\n",
                            rq.archive + ": approval of " + r.number);
  return std::nullopt;
}

}  // namespace

void VerifyRequest::Validate() const {
  app::RequireField("file", !file.empty());
  if (lab_file.empty() && archive.empty())
    ThrowBadField("request.lab_file",
                  RequestField("lab_file") + " or " + RequestField("archive") +
                      " is needed: the lab file's signatories hold the keys a signature is "
                      "checked against",
                  {"lab_file", "", "", "", {{"lab_file", ""}, {"archive", ""}}});
}

VerifyOutcome Verify(const VerifyRequest& rq) {
  rq.Validate();
  const LabFile lab = LabOf(rq);
  const std::string bytes = *ReadBytes(rq.file, true);
  VerifyOutcome out;
  const auto found = FindSignature(rq, bytes);
  if (!found)
    return Invalid(out, "unsigned: no certificate.sig beside " + rq.file +
                            (rq.archive.empty()
                                 ? std::string(" (and no archive to look it up in)")
                                 : ", and no approval in " + rq.archive + " lists its SHA-256"));
  out.signature_source = found->second;
  SignatureFile sig;
  try {
    sig = ParseSignatureFile(found->first, found->second);
  } catch (const Error& e) {
    return Invalid(out, std::string("the signature file does not read: ") + e.what());
  }
  const SignatureManifest& m = sig.manifest;
  out.certificate_number = m.certificate_number;
  out.version = m.version;
  out.signatory = m.signatory;
  out.role = m.role;
  out.signed_utc = m.signed_utc;
  out.public_key = PublicKeyText(m.public_key);
  if (!VerifySignature(m.public_key, sig.signed_text, sig.signature))
    return Invalid(out,
                   "the signature does not match its manifest: the signature file was "
                   "changed, or was not made with the key it names");
  bool known = false;
  for (const LabSignatory& s : lab.signatories)
    known = known || (s.name == m.signatory && !s.public_key.empty() &&
                      ParsePublicKey(s.public_key, "lab.schema", lab.source) == m.public_key);
  if (!known)
    return Invalid(out, "the key " + out.public_key + " is not the public key of signatory '" +
                            m.signatory + "' in " + lab.source);

  if (LooksLikeSignature(bytes) && rq.signature_file.empty()) {
    // The signature file itself: every listed file beside it must match.
    const fs::path dir = fs::path(rq.file).parent_path();
    for (const auto& [name, sha] : m.files) {
      const auto file = ReadBytes((dir / name).string(), false);
      if (!file) continue;
      if (Sha256Hex(*file) != sha)
        return Invalid(out, (dir / name).string() + " was changed after signing (its SHA-256 is " +
                                Sha256Hex(*file) + ", signed " + sha + ")");
      out.checked.push_back((dir / name).string());
    }
    if (out.checked.empty())
      return Invalid(out, "none of the files the signature lists lies beside it");
  } else {
    const std::string name = fs::path(rq.file).filename().string();
    const std::string sha = Sha256Hex(bytes);
    bool listed = false, matches = false;
    for (const auto& [n, s] : m.files) {
      listed = listed || n == name;
      if (n == name) matches = s == sha;
    }
    if (!listed)  // a renamed copy: any entry
      for (const auto& [n, s] : m.files) matches = matches || s == sha;
    if (!matches)
      return Invalid(out, rq.file + " is not a file this signature covers: its SHA-256 " + sha +
                              " is not the signed one (a byte was changed, or it is another "
                              "certificate's)");
    out.checked.push_back(rq.file);
  }
  out.valid = true;
  out.reason = "signed by " + m.signatory + " (" + m.role + ") on " + m.signed_utc +
               " with the lab file's key " + out.public_key;
  return out;
}

}  // namespace dtg::report

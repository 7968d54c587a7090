#include "dtg/report/approve.h"

#include <filesystem>
#include <optional>

#include "dtg/app/output_paths.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/report/lab_file.h"
#include "dtg/report/sha256.h"
#include "dtg/report/signature.h"

namespace dtg::report {

namespace {

using ordered_json = nlohmann::ordered_json;

// The lab whose signatories may approve: the one given, else the archive's.
LabFile LabOf(const ApproveRequest& rq) {
  if (!rq.report.certificate.lab_file.empty()) return ReadLabFile(rq.report.certificate.lab_file);
  hw::Archive a(rq.report.certificate.archive, hw::OpenMode::kReadOnly);
  const std::optional<hw::LabRecord> kept = a.CurrentLab();
  if (!kept)
    ThrowBadField("approve.no-lab",
                  rq.report.certificate.archive +
                      ": no lab file, given or kept, names the signatories (give " +
                      RequestField("lab_file") + ")",
                  {"lab_file", "", "", "", {{"lab_file", ""}}});
  return ParseLabFile(kept->yaml, a.db().path() + ": lab v" + std::to_string(kept->version));
}

// The signatory of the lab file the request names, holding the key file's public key.
LabSignatory CheckSignatory(const ApproveRequest& rq, const LabFile& lab, const SigningKey& key) {
  std::string names;
  for (const LabSignatory& s : lab.signatories) {
    names += (names.empty() ? "" : ", ") + s.name;
    if (s.name != rq.signatory) continue;
    if (s.public_key.empty())
      ThrowBadInput("approve.no-public-key",
                    lab.source + ": signatory '" + s.name +
                        "' has no public_key (add the one dtgcal keygen printed for the key)");
    if (ParsePublicKey(s.public_key, "lab.schema", lab.source) != key.public_key)
      ThrowBadInput("approve.key-mismatch",
                    rq.key_file + ": its public key " + PublicKeyText(key.public_key) +
                        " is not the lab file's for '" + s.name + "' (" + s.public_key +
                        "): the key belongs to someone else, or the lab file is not current");
    return s;
  }
  ThrowBadField("request.signatory",
                RequestField("signatory") + "='" + Excerpt(rq.signatory) +
                    "' is not one of the lab file's signatories (" + names + ")",
                {"signatory", rq.signatory, names, "", {}});
}

struct Version {
  int version = 1;
  std::string base, number, amends;  // the certificate's number, this version's, the replaced
};

// The version this approval is: the first, or the next amendment of the approved certificate.
Version NextVersion(const ApproveRequest& rq, const std::string& base) {
  hw::Archive a(rq.report.certificate.archive, hw::OpenMode::kReadOnly);
  Version v;
  v.base = base;
  v.number = base;
  for (const hw::ApprovalRecord& r : a.Approvals())
    if (r.base_number == base && r.version >= v.version) {
      v.version = r.version + 1;
      v.amends = r.number;
    }
  if (v.version == 1 && !rq.amendment_reason.empty())
    ThrowBadField("request.amendment_reason",
                  "certificate " + base + " was never approved: there is nothing to amend (leave " +
                      RequestField("amendment_reason") + " out)",
                  {"amendment_reason", rq.amendment_reason, "", "", {}});
  if (v.version > 1 && rq.amendment_reason.empty())
    ThrowBadField("approve.approved",
                  "certificate " + base + " is approved already (as " + v.amends +
                      "): an approved certificate is never approved again; to issue an "
                      "amendment that substitutes it, give " +
                      RequestField("amendment_reason"),
                  {"amendment_reason", "", "", "", {{"amendment_reason", ""}}});
  if (v.version > 1) v.number = base + "-A" + std::to_string(v.version - 1);
  return v;
}

// The certificate as approved: no longer a draft, the authorisation filled, issued now, and for
// an amendment what it substitutes.
void MarkApproved(const LabSignatory& s, const SigningKey& key, const Version& v,
                  const std::string& reason, const std::string& signed_utc, ordered_json* c) {
  ordered_json& j = *c;
  j["certificate_number"] = v.number;
  j["status"] = "approved";
  j["issued_utc"] = signed_utc;
  j["dates"]["issued"] = signed_utc.substr(0, 10);
  ordered_json& a = j["authorisation"];
  a["status"] = "approved";
  a["signatory"] = s.name;
  a["role"] = s.role;
  a["signed_utc"] = signed_utc;
  a["public_key"] = PublicKeyText(key.public_key);
  a["signature_algorithm"] = "Ed25519 (RFC 8032)";
  a["signature_file"] = "certificate.sig";
  a["text"] = "Approved by " + s.name + " (" + s.role + ") on " + signed_utc.substr(0, 10) +
              ", signed electronically with the key " + PublicKeyText(key.public_key) +
              ": certificate.sig holds the signature of the SHA-256 of this certificate's "
              "files; dtgcal verify checks any copy against the lab file's keys.";
  j["version"] = v.version;
  if (v.version > 1)
    j["amendment"] = {{"replaces", v.amends},
                      {"type", "substituted"},
                      {"version", v.version},
                      {"reason", reason},
                      {"text", "This certificate " + v.number + " substitutes certificate " +
                                   v.amends + ", which is withdrawn. Reason: " + reason}};
  else
    j["amendment"] = nullptr;
}

}  // namespace

std::string SignaturePath(const std::string& out_dir) {
  return (std::filesystem::path(out_dir) / "certificate.sig").string();
}

void ApproveRequest::Validate() const {
  report.Validate();
  app::RequireField("signatory", !signatory.empty());
  app::RequireField("key_file", !key_file.empty());
  if (amendment_reason.find('\n') != std::string::npos)
    ThrowBadField("request.amendment_reason",
                  RequestField("amendment_reason") + " must be one line",
                  {"amendment_reason", amendment_reason, "one line", "", {}});
  const std::string sig = SignaturePath(report.out_dir);
  app::CheckOutputPaths({{"archive", report.certificate.archive},
                         {"spec_file", report.certificate.spec_file},
                         {"lab_file", report.certificate.lab_file},
                         {"key_file", key_file}},
                        {{"out_dir", CertificatePath(report.out_dir, "html"), true},
                         {"out_dir", CertificatePath(report.out_dir, "json"), true},
                         {"out_dir", CertificatePath(report.out_dir, "dcc.xml"), true},
                         {"out_dir", CertificatePath(report.out_dir, "pdf"), true},
                         {"out_dir", sig, true}});
}

ApproveOutcome Approve(const ApproveRequest& rq) {
  rq.Validate();
  CheckReportTargets(rq.report);
  const std::string sig_path = SignaturePath(rq.report.out_dir);
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::symlink_status(sig_path, ec)))
    ThrowBadField("report.exists",
                  sig_path + " exists: a certificate is never overwritten (choose another " +
                      RequestField("out_dir") + ")",
                  {"out_dir", rq.report.out_dir, "", "", {{"out_dir", ""}}});
  const SigningKey key = ReadKeyFile(rq.key_file);
  const LabFile lab = LabOf(rq);
  const LabSignatory signatory = CheckSignatory(rq, lab, key);

  Certificate c = BuildCertificate(rq.report.certificate);
  const Version v = NextVersion(rq, c.json["certificate_number"].get<std::string>());
  MarkApproved(signatory, key, v, rq.amendment_reason, hw::UtcNow(), &c.json);
  const RenderedCertificate r = RenderCertificate(c, rq.report.pdf);

  SignatureManifest m;
  m.certificate_number = v.number;
  m.version = v.version;
  m.signatory = signatory.name;
  m.role = signatory.role;
  m.signed_utc = c.json["authorisation"]["signed_utc"].get<std::string>();
  m.public_key = key.public_key;
  m.files = {{"certificate.html", Sha256Hex(r.html)},
             {"certificate.json", Sha256Hex(r.json)},
             {"certificate.dcc.xml", Sha256Hex(r.dcc)}};
  if (rq.report.pdf) m.files.emplace_back("certificate.pdf", Sha256Hex(r.pdf));
  const SignatureBytes signature = Sign(key.seed, m.Text());
  const std::string sig_text = SignatureFileText(m, signature);

  // The archive first: an approval stored without its files written can be written again from
  // the archive; files without the stored approval could not be told from a forgery.
  hw::ApprovalRecord record;
  record.number = v.number;
  record.base_number = v.base;
  record.version = v.version;
  record.result_id = c.json["result"]["id"].get<std::int64_t>();
  record.signatory = signatory.name;
  record.public_key = PublicKeyText(key.public_key);
  record.signed_utc = m.signed_utc;
  record.amends = v.amends;
  record.reason = rq.amendment_reason;
  record.manifest = m.Text();
  record.signature = sig_text.substr(sig_text.rfind("signature ") + 10);
  record.signature.pop_back();  // the line's '\n'
  record.html = r.html;
  record.json = r.json;
  record.dcc = r.dcc;
  record.pdf = r.pdf;
  hw::Archive(rq.report.certificate.archive, hw::OpenMode::kReadWrite).AppendApproval(record);

  std::filesystem::create_directories(rq.report.out_dir, ec);
  if (ec) ThrowBadInput("report.out", "cannot create " + rq.report.out_dir + ": " + ec.message());
  ApproveOutcome out;
  out.files.html = CertificatePath(rq.report.out_dir, "html");
  out.files.json = CertificatePath(rq.report.out_dir, "json");
  out.files.dcc = CertificatePath(rq.report.out_dir, "dcc.xml");
  if (rq.report.pdf) out.files.pdf = CertificatePath(rq.report.out_dir, "pdf");
  out.signature_file = sig_path;
  OutputSet staged;
  staged.Add(out.files.json, r.json);
  staged.Add(out.files.html, r.html);
  staged.Add(out.files.dcc, r.dcc);
  if (rq.report.pdf) staged.Add(out.files.pdf, r.pdf);
  staged.Add(sig_path, sig_text);
  staged.Commit();
  FillReportFiles(c, r, &out.files);
  out.certificate_number = v.number;
  out.version = v.version;
  out.amends = v.amends;
  out.public_key = PublicKeyText(key.public_key);
  return out;
}

}  // namespace dtg::report

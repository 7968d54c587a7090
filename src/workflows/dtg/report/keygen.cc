#include "dtg/report/keygen.h"

#include <fcntl.h>
#include <unistd.h>

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "dtg/app/output_paths.h"
#include "dtg/error.h"
#include "dtg/output_set.h"
#include "dtg/report/lab_file.h"
#include "dtg/report/lab_key.h"
#include "dtg/report/signature.h"
#include "dtg/request_checks.h"

namespace dtg::report {

void KeygenRequest::Validate() const {
  app::RequireField("signatory", !signatory.empty());
  app::RequireField("out", !out.empty());
  app::RefuseStandardOutput("out", out, "a secret key file");
  if (signatory.find('\n') != std::string::npos || signatory.find('\r') != std::string::npos)
    ThrowBadField("request.signatory", RequestField("signatory") + " must be one line",
                  {"signatory", signatory, "one line", "", {}});
  CheckNeeds("request.lab_out", "lab_file", !lab_file.empty(), {{"lab_out", ""}}, !lab_out.empty());
  CheckNeeds("request.lab_file", "lab_out", !lab_out.empty(), {{"lab_file", ""}},
             !lab_file.empty());
  app::RefuseStandardOutput("lab_out", lab_out, "a lab file beside its key");
  app::CheckOutputPaths({{"lab_file", lab_file}}, {{"out", out}, {"lab_out", lab_out}});
}

namespace {

[[noreturn]] void Exists(const std::string& field, const std::string& path,
                         const std::string& why) {
  ThrowBadField("keygen.exists",
                path + " exists: " + why + " (choose another " + RequestField(field) + ")",
                {field, path, "", "", {{field, ""}}});
}

}  // namespace

KeygenOutcome Keygen(const KeygenRequest& rq) {
  rq.Validate();
  const SigningKey key = GenerateSigningKey(rq.signatory);
  const std::string text = KeyFileText(key);
  const std::string public_key = PublicKeyText(key.public_key);
  // The lab file's copy first, in memory: a lab file that cannot take the key leaves no key file.
  OutputSet lab_copy;
  if (!rq.lab_file.empty()) {
    struct stat st {};
    if (::stat(rq.lab_out.c_str(), &st) == 0)
      Exists("lab_out", rq.lab_out, "a lab file is not replaced");
    const LabFile lab = ReadLabFile(rq.lab_file);
    lab_copy.Add(rq.lab_out, LabTextWithKey(lab.text, rq.lab_file, rq.signatory, public_key));
  }
  // O_EXCL: never over an existing key; 0600 from the start: the secret is never readable by
  // others, not even for a moment (an atomic rename of a 0644 temporary would be).
  const int fd = ::open(rq.out.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    if (errno == EEXIST) Exists("out", rq.out, "a key file is never replaced");
    ThrowBadInput("keygen.write", "cannot create " + rq.out + ": " + std::strerror(errno));
  }
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                  ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  if (!ok) {
    ::unlink(rq.out.c_str());
    ThrowBadInput("keygen.write", "cannot write " + rq.out + ": " + std::strerror(saved));
  }
  if (!rq.lab_file.empty()) {
    try {
      lab_copy.Commit();
    } catch (...) {
      ::unlink(rq.out.c_str());  // both or neither
      throw;
    }
  }
  return {rq.out, public_key, rq.lab_file.empty() ? "" : rq.lab_out};
}

}  // namespace dtg::report

#include "dtg/report/keygen.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "dtg/app/output_paths.h"
#include "dtg/error.h"
#include "dtg/report/signature.h"

namespace dtg::report {

void KeygenRequest::Validate() const {
  app::RequireField("signatory", !signatory.empty());
  app::RequireField("out", !out.empty());
  app::RefuseStandardOutput("out", out, "a secret key file");
  if (signatory.find('\n') != std::string::npos || signatory.find('\r') != std::string::npos)
    ThrowBadField("request.signatory", RequestField("signatory") + " must be one line",
                  {"signatory", signatory, "one line", "", {}});
}

KeygenOutcome Keygen(const KeygenRequest& rq) {
  rq.Validate();
  const SigningKey key = GenerateSigningKey(rq.signatory);
  const std::string text = KeyFileText(key);
  // O_EXCL: never over an existing key; 0600 from the start: the secret is never readable by
  // others, not even for a moment (an atomic rename of a 0644 temporary would be).
  const int fd = ::open(rq.out.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    if (errno == EEXIST)
      ThrowBadField("keygen.exists",
                    rq.out + " exists: a key file is never replaced (choose another " +
                        RequestField("out") + ")",
                    {"out", rq.out, "", "", {{"out", ""}}});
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
  return {rq.out, PublicKeyText(key.public_key)};
}

}  // namespace dtg::report

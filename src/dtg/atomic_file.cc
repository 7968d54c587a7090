#include "dtg/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "dtg/error.h"
#include "dtg/output_target.h"

namespace dtg {

namespace {

// Writes every byte to `fd`; false with errno set on failure.
bool WriteAll(int fd, const std::string& contents) {
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<size_t>(n);
  }
  return true;
}

// A character device or a FIFO is a stream the user named: written in place, not replaced.
void WriteStream(const std::string& path, const OutputTarget& t, const std::string& contents) {
  const int fd = ::open(t.path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) ThrowBadInput("output.open", path + ": cannot write: " + std::strerror(errno));
  if (!WriteAll(fd, contents)) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    ThrowBadInput("output.write", path + ": write failed: " + why);
  }
  ::close(fd);
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  if (path.empty()) ThrowBadInput("output.path", "empty output path");
  // Symlinks followed: the link's target is replaced, the link stays.
  const OutputTarget t = ResolveOutput(path);
  if (t.kind == OutputKind::kStream) return WriteStream(path, t, contents);
  if (t.kind == OutputKind::kOther)
    ThrowBadInput("output.kind", path + ": is a " + t.kind_text +
                                     ", not a file: an output is a regular file, a character "
                                     "device or a FIFO");
  const std::string tmp = t.path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) ThrowBadInput("output.open", path + ": cannot write: " + std::strerror(errno));
  if (!WriteAll(fd, contents)) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    ::unlink(tmp.c_str());
    ThrowBadInput("output.write", path + ": write failed: " + why);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    ThrowBadInput("output.write", path + ": flush failed: " + why);
  }
  if (std::rename(tmp.c_str(), t.path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    ThrowBadInput("output.rename", path + ": cannot replace: " + why);
  }
}

}  // namespace dtg

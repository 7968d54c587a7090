#include "dtg/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "dtg/error.h"
#include "dtg/file_kind.h"

namespace dtg {

namespace {

std::string Id(const InputKind& k, const char* what) { return std::string(k.id_prefix) + what; }

[[noreturn]] void TooLarge(const std::string& path, const InputKind& k) {
  ThrowBadInput(Id(k, ".too-large"), path + ": the " + k.what + " is larger than the limit of " +
                                         std::to_string(k.max_bytes / kMiB) +
                                         " MiB (docs/formats.md, Limits)");
}

// Closes the descriptor on every path out, exceptions included.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string WhereInText(const std::string& path, const std::string& text, std::size_t offset) {
  int line = 1, col = 1;
  for (std::size_t k = 0; k < offset && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return Where(path, line, col);
}

std::size_t FirstInvalidUtf8(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    // Lengths and the ranges of the second byte that exclude overlong forms, surrogates and
    // code points above U+10FFFF (RFC 3629, section 4).
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n || s[i + 1] < lo || s[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if (s[i + k] < 0x80 || s[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string::npos;
}

std::string ReadInputFile(const std::string& path, const InputKind& kind) {
  if (path.empty())
    ThrowBadInput(Id(kind, ".open"), std::string("empty path for the ") + kind.what);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    ThrowBadInput(Id(kind, ".open"),
                  path + ": cannot open the " + kind.what + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode))
    ThrowBadInput(Id(kind, ".not-a-file"),
                  path + ": is a directory, not a " + std::string(kind.what));
  if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > kind.max_bytes)
    TooLarge(path, kind);
  // O_NONBLOCK only for the open: a FIFO without a writer would otherwise block it forever.
  Fd in{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK)};
  if (in.fd < 0)
    ThrowBadInput(Id(kind, ".open"),
                  path + ": cannot open the " + kind.what + ": " + std::strerror(errno));
  const int flags = ::fcntl(in.fd, F_GETFL);
  if (flags >= 0) ::fcntl(in.fd, F_SETFL, flags & ~O_NONBLOCK);
  std::string text;
  // A regular file's size is known: one allocation of it, instead of doubling (whose last copy
  // holds the old and the new buffer at once, up to three times the file).
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<std::size_t>(st.st_size) + 1);
  char buffer[64 * 1024];
  while (true) {
    const ssize_t n = ::read(in.fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      ThrowBadInput(Id(kind, ".open"),
                    path + ": cannot read the " + kind.what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    const std::size_t before = text.size();
    text.append(buffer, static_cast<std::size_t>(n));
    // Stop at the first NUL: a text file has none, and /dev/zero is all of them.
    const std::size_t nul = text.find('\0', before);
    if (nul != std::string::npos && SniffFileKind(text).tag == kSqliteTag)
      ThrowBadInput(Id(kind, ".binary"), path + ": this is " + SniffFileKind(text).noun + "; " +
                                             InputField(path) + " takes a " + kind.what);
    if (nul != std::string::npos)
      ThrowBadInput(Id(kind, ".binary"), WhereInText(path, text, nul) +
                                             ": NUL byte: not a text file (expected a " +
                                             kind.what + ")");
    if (text.size() > kind.max_bytes) TooLarge(path, kind);
  }
  const std::size_t bad = FirstInvalidUtf8(text);
  if (bad != std::string::npos)
    ThrowBadInput(Id(kind, ".encoding"),
                  WhereInText(path, text, bad) + ": invalid UTF-8 (text files are UTF-8)");
  return text;
}

}  // namespace dtg

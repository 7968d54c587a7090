#include "dtg/output_target.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

namespace dtg {

namespace {

namespace fs = std::filesystem;

// Linux refuses a path with more than 40 symlinks (ELOOP); so does this.
constexpr int kMaxSymlinks = 40;

std::optional<std::pair<dev_t, ino_t>> InodeOf(const std::string& path, struct stat* st) {
  if (::stat(path.c_str(), st) != 0) return std::nullopt;
  return std::make_pair(st->st_dev, st->st_ino);
}

// N for a path that names this process's descriptor N (/dev/fd/N, /proc/self/fd/N and the like),
// else -1. Such a link's text ("pipe:[123]", a file it was opened on) is no path to follow.
int DescriptorOf(const fs::path& p) {
  const std::string s = p.lexically_normal().string();
  for (const std::string& prefix :
       {std::string("/dev/fd/"), std::string("/proc/self/fd/"),
        std::string("/proc/thread-self/fd/"), "/proc/" + std::to_string(::getpid()) + "/fd/"}) {
    if (s.size() <= prefix.size() || s.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = s.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::stoi(digits);
  }
  return -1;
}

// The path with its own (final) symlinks followed; the directories' are the kernel's to follow.
// Stops at a path naming one of the process's descriptors (`*descriptor` set to it).
fs::path FollowFinalLinks(fs::path p, int* descriptor) {
  for (int i = 0; i < kMaxSymlinks; ++i) {
    *descriptor = DescriptorOf(p);
    if (*descriptor >= 0) return p;
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec)) || ec) return p;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) return p;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return p;
}

OutputTarget OfDescriptor(const std::string& path, int descriptor) {
  OutputTarget t;
  t.path = path;
  t.kind = OutputKind::kStream;
  t.descriptor = descriptor;
  struct stat st {};
  if (::fstat(descriptor, &st) == 0) t.inode = std::make_pair(st.st_dev, st.st_ino);
  return t;
}

const char* KindText(mode_t mode) {
  if (S_ISDIR(mode)) return "directory";
  if (S_ISBLK(mode)) return "block device";
  if (S_ISSOCK(mode)) return "socket";
  return "special file";
}

}  // namespace

bool OutputTarget::SameFileAs(const OutputTarget& other) const {
  if (descriptor >= 0 && descriptor == other.descriptor) return true;
  if (inode || other.inode) return inode && other.inode && *inode == *other.inode;
  if (directory || other.directory)
    return directory && other.directory && *directory == *other.directory && name == other.name;
  return normal == other.normal;
}

OutputTarget ResolveOutput(const std::string& path) {
  if (path == kStandardOutputPath) return OfDescriptor(path, STDOUT_FILENO);
  OutputTarget t;
  int descriptor = -1;
  const fs::path followed = FollowFinalLinks(fs::path(path), &descriptor);
  if (descriptor >= 0) return OfDescriptor(path, descriptor);
  // Something that is no regular file is written in place through the path as given.
  struct stat given {};
  const bool in_place = ::stat(path.c_str(), &given) == 0 && !S_ISREG(given.st_mode);
  const fs::path p = in_place ? fs::path(path) : followed;
  t.path = p.string();
  struct stat st {};
  t.inode = InodeOf(t.path, &st);
  if (t.inode) {
    if (S_ISREG(st.st_mode))
      t.kind = OutputKind::kRegular;
    else if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))
      t.kind = OutputKind::kStream;
    else {
      t.kind = OutputKind::kOther;
      t.kind_text = KindText(st.st_mode);
    }
  }
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  struct stat dst {};
  t.directory = InodeOf(dir.string(), &dst);
  t.name = p.filename().string();
  if (!t.directory) {
    std::error_code ec;
    t.normal = fs::weakly_canonical(fs::absolute(p, ec), ec).string();
  }
  t.directory_writable =
      t.directory && S_ISDIR(dst.st_mode) && ::access(dir.c_str(), W_OK | X_OK) == 0;
  return t;
}

}  // namespace dtg

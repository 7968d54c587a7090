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

// The path with its own (final) symlinks followed; the directories' are the kernel's to follow.
fs::path FollowFinalLinks(fs::path p) {
  for (int i = 0; i < kMaxSymlinks; ++i) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec)) || ec) return p;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) return p;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return p;
}

const char* KindText(mode_t mode) {
  if (S_ISDIR(mode)) return "directory";
  if (S_ISBLK(mode)) return "block device";
  if (S_ISSOCK(mode)) return "socket";
  return "special file";
}

}  // namespace

bool OutputTarget::SameFileAs(const OutputTarget& other) const {
  if (standard_output && other.standard_output) return true;
  if (inode || other.inode) return inode && other.inode && *inode == *other.inode;
  if (directory || other.directory)
    return directory && other.directory && *directory == *other.directory && name == other.name;
  return normal == other.normal;
}

OutputTarget ResolveOutput(const std::string& path) {
  OutputTarget t;
  if (path == kStandardOutputPath) {
    t.path = path;
    t.kind = OutputKind::kStream;
    t.standard_output = true;
    struct stat st {};
    if (::fstat(STDOUT_FILENO, &st) == 0) t.inode = std::make_pair(st.st_dev, st.st_ino);
    return t;
  }
  // Something that is no regular file is written in place through the path as given: the
  // kernel's own links (/dev/stdout -> /proc/self/fd/1 -> "pipe:[N]") do not read as paths.
  struct stat given {};
  const bool in_place = ::stat(path.c_str(), &given) == 0 && !S_ISREG(given.st_mode);
  const fs::path p = in_place ? fs::path(path) : FollowFinalLinks(fs::path(path));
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

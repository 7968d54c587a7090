#include "dtg/hw/archive/lock_holder.h"

#include <fcntl.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

#include "dtg/error.h"

namespace dtg::hw {

namespace {

// SQLite's lock bytes (sqlite3.c: WALINDEX_LOCK_OFFSET + WAL_WRITE_LOCK; PENDING_BYTE + 1).
constexpr off_t kWalWriteLockByte = 120;
constexpr off_t kReservedByte = 0x40000000 + 1;

std::optional<pid_t> ConflictingWriter(const std::string& path, off_t byte) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct flock lock = {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  lock.l_start = byte;
  lock.l_len = 1;
  const bool asked = fcntl(fd, F_GETLK, &lock) == 0;
  close(fd);
  // A shared lock on the byte is a reader's or a checkpointer's, not the writer's.
  if (!asked || lock.l_type != F_WRLCK || lock.l_pid <= 0) return std::nullopt;
  return lock.l_pid;
}

std::string CommandLine(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && text.back() == '\0') text.pop_back();
  // Arguments are separated by NULs; a newline or another control byte in one would break the
  // message's line.
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  return Excerpt(text);
}

}  // namespace

std::optional<LockHolder> WriteLockHolder(const std::string& db_path) {
  std::optional<pid_t> pid = ConflictingWriter(db_path + "-shm", kWalWriteLockByte);
  if (!pid) pid = ConflictingWriter(db_path, kReservedByte);
  if (!pid) return std::nullopt;
  return LockHolder{*pid, CommandLine(*pid)};
}

}  // namespace dtg::hw

// Who holds an archive's write lock: the kernel knows. SQLite's unix VFS takes POSIX advisory
// record locks (fcntl), and F_GETLK names the process (l_pid) whose lock conflicts with the one
// asked about. In WAL mode a writer holds an exclusive lock on byte 120 of the `-shm` file (the
// first of the WAL index's lock bytes: 2 copies of the 48-byte index header + the 24-byte
// checkpoint info); in rollback-journal mode it holds the RESERVED byte of the database file
// (1 GiB + 1). This only reads locks: it takes none, so it cannot disturb the holder.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace dtg::hw {

struct LockHolder {
  std::int64_t pid = 0;
  std::string command;  // /proc/PID/cmdline, arguments joined by spaces (bounded); may be empty
};

// The process of this machine that holds the write lock of the SQLite database at `db_path`,
// if another process holds one (a lock of this process is not reported: POSIX locks do not
// conflict with their own process). Empty when nobody does or it cannot be told (another host
// over a network filesystem reports no pid).
std::optional<LockHolder> WriteLockHolder(const std::string& db_path);

}  // namespace dtg::hw

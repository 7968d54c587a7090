// A writer checks an archive for damage (quick_check) once per process, not once per open:
// `run` then `certify` open the same file twice in one process, and on a 1 GB archive each
// check costs seconds (docs/reliability.md). The file is skipped only when nothing has touched it
// since this process left it: the database and its WAL have the device, inode, size and
// modification time they had when this process's connection closed. Anything else (another
// process's write, a copy over it, zeroed pages) changes one of them and the check runs again.
#pragma once

#include <string>

namespace dtg::hw {

// True when `path` (and its -wal) is as this process left it after a check that passed.
bool KnownUndamaged(const std::string& path);

// Armed once the check passed; on destruction records the file's state. Declare it before the
// connection in a class, so that it is destroyed after the connection closed (the close
// checkpoints the WAL into the file, which changes its time and size).
class UndamagedMark {
 public:
  UndamagedMark() = default;
  UndamagedMark(const UndamagedMark&) = delete;
  UndamagedMark& operator=(const UndamagedMark&) = delete;
  ~UndamagedMark();
  void Arm(const std::string& path) { path_ = path; }

 private:
  std::string path_;
};

}  // namespace dtg::hw

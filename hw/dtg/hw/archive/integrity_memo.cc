#include "dtg/hw/archive/integrity_memo.h"

#include <sys/stat.h>

#include <mutex>
#include <set>
#include <tuple>

namespace dtg::hw {

namespace {

// NOLINTNEXTLINE(google-runtime-int): timespec's fields
using FileState = std::tuple<dev_t, ino_t, off_t, long long, long long>;

// The state of a file; of no file, or an empty one, all zeros: a reader's first query creates
// an empty WAL where the last close had deleted it, without changing any data.
FileState StateOf(const std::string& path) {
  struct stat st = {};
  if (stat(path.c_str(), &st) != 0 || st.st_size == 0) return {};
  // NOLINTNEXTLINE(google-runtime-int)
  return {st.st_dev, st.st_ino, st.st_size, static_cast<long long>(st.st_mtim.tv_sec),
          static_cast<long long>(st.st_mtim.tv_nsec)};
}

struct Memo {
  std::mutex mutex;
  // The database and its WAL as this process left them, by the database's own state (its
  // device and inode name it whatever the path's spelling).
  std::set<std::pair<FileState, FileState>> left;
};

Memo& TheMemo() {
  static Memo memo;
  return memo;
}

}  // namespace

bool KnownUndamaged(const std::string& path) {
  const FileState db = StateOf(path);
  if (db == FileState{}) return false;
  Memo& memo = TheMemo();
  std::lock_guard<std::mutex> lock(memo.mutex);
  return memo.left.count({db, StateOf(path + "-wal")}) > 0;
}

UndamagedMark::~UndamagedMark() {
  if (path_.empty()) return;
  Memo& memo = TheMemo();
  std::lock_guard<std::mutex> lock(memo.mutex);
  memo.left.insert({StateOf(path_), StateOf(path_ + "-wal")});
}

}  // namespace dtg::hw

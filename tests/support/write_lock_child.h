// A child process that holds an SQLite database's write lock (BEGIN IMMEDIATE on its own
// connection) until it is killed, as another program writing the file would. Header-only: the
// tests that use it link SQLite themselves.
#pragma once

#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

namespace dtg::test {

// Forks the child and returns its pid once it holds the lock (-1 when it could not take it
// within `wait_ms`, which lets it wait for a writer's short transactions first).
inline pid_t ChildHoldingTheWriteLock(const std::string& path, int wait_ms = 5000) {
  int ready[2];
  if (pipe(ready) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    close(ready[0]);
    sqlite3* db = nullptr;
    if (sqlite3_open(path.c_str(), &db) != SQLITE_OK || sqlite3_busy_timeout(db, wait_ms) ||
        sqlite3_exec(db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) != SQLITE_OK)
      _exit(1);
    const char byte = 1;
    if (write(ready[1], &byte, 1) != 1) _exit(1);
    for (;;) pause();
  }
  close(ready[1]);
  char byte = 0;
  const bool held = read(ready[0], &byte, 1) == 1;
  close(ready[0]);
  if (!held) waitpid(pid, nullptr, 0);
  return held ? pid : -1;
}

inline void StopChild(pid_t pid) {
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

}  // namespace dtg::test

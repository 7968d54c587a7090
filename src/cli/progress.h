// Progress of long work: a bar with ETA on a terminal, plain log lines (every 10 %) otherwise
// (docs/cli.md: "shows progress on a terminal and stays quiet when its output is not a terminal").
// Thread-safe: Update may be called from worker threads.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace dtg::cli {

class Progress {
 public:
  Progress(std::string what, long total);
  void Update(long done);
  void Finish();

 private:
  std::string what_;
  long total_;
  bool tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mu_;
};

}  // namespace dtg::cli

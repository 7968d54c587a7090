#include "progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace dtg::cli {

Progress::Progress(std::string what, long total)
    : what_(std::move(what)),
      total_(total > 0 ? total : 1),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void Progress::Update(long done) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = std::chrono::steady_clock::now();
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double fraction = static_cast<double>(done) / total_;
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100) && done < total_) return;
    last_draw_ = now;
    const int width = 30, filled = static_cast<int>(fraction * width);
    const double eta_s = fraction > 0 ? elapsed_s * (1 - fraction) / fraction : 0;
    std::fprintf(stderr, "\r%s [%s%s] %ld/%ld  %.0f s elapsed, ETA %.0f s ", what_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 total_, elapsed_s, eta_s);
  } else {
    const int decile = static_cast<int>(fraction * 10);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %ld/%ld (%d%%) after %.1f s\n", what_.c_str(), done, total_,
                 decile * 10, elapsed_s);
  }
  std::fflush(stderr);
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mu_);
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace dtg::cli

#include "dtg/temp_files.h"

#include <dirent.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>

namespace dtg {

namespace {

// Enough for every output of one command (a study writes seven) in several threads at once.
constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;  // PATH_MAX on Linux, the terminating NUL included
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
constexpr int kSignalCount = sizeof kSignals / sizeof kSignals[0];

// A slot is free, claimed (its path being copied in or out: the handler skips it) or armed.
enum SlotState : int { kFree = 0, kClaimed = 1, kArmed = 2 };

static_assert(std::atomic<int>::is_always_lock_free, "the handler reads these atomics");

char g_paths[kSlots][kPathBytes];
std::atomic<int> g_state[kSlots];

// >= 0: how many SignalsDeferred exist; -1: a signal is ending the process.
std::atomic<int> g_hold{0};
std::atomic<int> g_deferred_signal{0};

// Installation, done outside the handler under a mutex.
std::mutex g_mutex;
int g_armed = 0;
bool g_installed[kSignalCount] = {};
struct sigaction g_previous[kSignalCount];

// Unlinks every armed file, then ends the process by `signal` with its default action. Called in
// the handler (the re-raised signal is delivered when it returns, the signal being blocked in its
// own handler) or by the last SignalsDeferred (delivered at once). Async-signal-safe.
void DieOf(int signal) {
  for (int k = 0; k < kSlots; ++k)
    if (g_state[k].load() == kArmed) ::unlink(g_paths[k]);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(signal, &dfl, nullptr);
  ::raise(signal);
}

// Another thread is ending the process: wait for it (the signal it raised ends this thread too).
[[noreturn]] void AwaitDeath() {
  for (;;) ::pause();
}

extern "C" void OnEndingSignal(int signal) {
  const int saved_errno = errno;
  // Stored first: a SignalsDeferred released after this store sees it and ends the process.
  g_deferred_signal.store(signal);
  int hold = g_hold.load();
  while (hold == 0 && !g_hold.compare_exchange_weak(hold, -1)) {
  }
  if (hold == 0) DieOf(signal);  // this handler won: no renames running
  errno = saved_errno;           // held (or already ending): the holder acts on the signal
}

void InstallLocked() {
  for (int k = 0; k < kSignalCount; ++k) {
    struct sigaction current {};
    if (::sigaction(kSignals[k], nullptr, &current) != 0) continue;
    const bool plain = !(current.sa_flags & SA_SIGINFO) && current.sa_handler == SIG_DFL;
    if (!plain) continue;  // ignored, or someone else's handler
    struct sigaction mine {};
    mine.sa_handler = OnEndingSignal;
    sigemptyset(&mine.sa_mask);
    for (int s : kSignals) sigaddset(&mine.sa_mask, s);  // one handler at a time
    mine.sa_flags = SA_RESTART;
    g_installed[k] = ::sigaction(kSignals[k], &mine, &g_previous[k]) == 0;
  }
}

void UninstallLocked() {
  for (int k = 0; k < kSignalCount; ++k) {
    if (!g_installed[k]) continue;
    struct sigaction current {};
    // Restored only if it is still ours: a handler installed since then stays.
    if (::sigaction(kSignals[k], nullptr, &current) == 0 && !(current.sa_flags & SA_SIGINFO) &&
        current.sa_handler == OnEndingSignal)
      ::sigaction(kSignals[k], &g_previous[k], nullptr);
    g_installed[k] = false;
  }
}

// The start time of process `pid`, clock ticks since boot (/proc/PID/stat, field 22), or -1
// when there is no such process. The name field before it may hold spaces and parentheses: the
// fields are counted after its last ')'.
long long StartTicksOf(pid_t pid) {
  FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (!f) return -1;
  char buf[1024];
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  buf[n] = '\0';
  const char* p = std::strrchr(buf, ')');
  if (!p) return -1;
  // The separators before fields 3 (state) to 22 (starttime): 20 to pass.
  for (int field = 3; field <= 22 && p; ++field) p = std::strchr(p + 1, ' ');
  return p ? std::strtoll(p + 1, nullptr, 10) : -1;
}

// A whole number of at most `max_digits` digits, or -1.
long long WholeNumber(const std::string& digits, std::size_t max_digits) {
  if (digits.empty() || digits.size() > max_digits ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return -1;
  return std::strtoll(digits.c_str(), nullptr, 10);
}

// The writer of a temporary name `prefix` + PID[-START] (START: its process's start time, which
// tells a reused PID from the writer), or pid 0 for another name; start -1 when not named.
struct TempWriter {
  pid_t pid = 0;
  long long start = -1;
};
TempWriter WriterOfTempName(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return {};
  std::string rest = name.substr(prefix.size());
  // TARGET.tmp.PID-START.old: an old target kept while a set was renamed (dtg/output_set.h).
  if (rest.size() > 4 && rest.compare(rest.size() - 4, 4, ".old") == 0)
    rest.resize(rest.size() - 4);
  const std::size_t dash = rest.find('-');
  const long long pid = WholeNumber(rest.substr(0, dash), 10);
  if (pid <= 0 || pid > 0x7fffffffLL) return {};
  TempWriter w{static_cast<pid_t>(pid), -1};
  if (dash != std::string::npos) {
    w.start = WholeNumber(rest.substr(dash + 1), 20);
    if (w.start < 0) return {};
  }
  return w;
}

}  // namespace

std::string TempNameFor(const std::string& target) {
  static const long long start = StartTicksOf(::getpid());
  const std::string pid = std::to_string(::getpid());
  return target + ".tmp." + (start < 0 ? pid : pid + "-" + std::to_string(start));
}

int RegisterTempFile(const std::string& temp) {
  if (temp.size() >= kPathBytes) return -1;
  for (int k = 0; k < kSlots; ++k) {
    int expected = kFree;
    if (!g_state[k].compare_exchange_strong(expected, kClaimed)) continue;
    std::memcpy(g_paths[k], temp.c_str(), temp.size() + 1);
    {
      std::lock_guard<std::mutex> lock(g_mutex);
      if (g_armed++ == 0) InstallLocked();
    }
    g_state[k].store(kArmed);
    return k;
  }
  return -1;
}

void ForgetTempFile(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  g_state[slot].store(kClaimed);
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (--g_armed == 0) UninstallLocked();
  }
  g_state[slot].store(kFree);
}

int SweepStaleTempFiles(const std::string& target) {
  namespace fs = std::filesystem;
  const fs::path p(target);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  const std::string prefix = p.filename().string() + ".tmp.";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return 0;
  int removed = 0;
  while (const dirent* e = ::readdir(d)) {
    const TempWriter w = WriterOfTempName(e->d_name, prefix);
    if (w.pid == 0 || w.pid == ::getpid()) continue;
    // EPERM: alive, another user's; only ESRCH says nobody has that PID. A live PID whose
    // process started at another time than the name says is a reused one: the writer is gone.
    const bool alive = ::kill(w.pid, 0) == 0 || errno != ESRCH;
    if (alive && (w.start < 0 || StartTicksOf(w.pid) == w.start)) continue;
    const std::string stale = (fs::path(dir) / e->d_name).string();
    if (::unlink(stale.c_str()) == 0) ++removed;
  }
  ::closedir(d);
  return removed;
}

SignalsDeferred::SignalsDeferred() {
  int hold = g_hold.load();
  for (;;) {
    if (hold < 0) AwaitDeath();  // a signal is already ending the process
    if (g_hold.compare_exchange_weak(hold, hold + 1)) return;
  }
}

SignalsDeferred::~SignalsDeferred() {
  if (g_hold.fetch_sub(1) != 1) return;
  const int signal = g_deferred_signal.load();
  if (signal == 0) return;
  int hold = 0;
  if (g_hold.compare_exchange_strong(hold, -1))
    DieOf(signal);
  else if (hold < 0)
    AwaitDeath();
}

}  // namespace dtg

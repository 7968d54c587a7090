// Background processes for the end-to-end tests: the emulator (whose first stdout line is
// `listening on ADDRESS`) and `dtgcal run` (to be killed with SIGKILL or SIGINT mid-session).
// Every wait is bounded; the destructor kills with SIGKILL and reaps, so no test leaves a child.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace dtg::hw::test {

// In a forked child: replaces the process with DTGCAL_EXE ARGS (exit 127 when it cannot).
[[noreturn]] void ExecDtgcal(const std::vector<std::string>& args);

class ChildProcess {
 public:
  // Runs DTGCAL_EXE with `args`; stdout goes to a pipe (read by ReadLine), stderr to `stderr_file`
  // (or /dev/null when empty).
  ChildProcess(const std::vector<std::string>& args, const std::string& stderr_file = "");
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // One line of the child's stdout, without '\n'; "" after timeout_s or at EOF.
  std::string ReadLine(double timeout_s);
  void Signal(int signal);
  // Waits for the exit; returns the exit code, 128 + signal when killed, -1 on timeout.
  int Wait(double timeout_s);
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  bool reaped_ = false;
  int status_ = -1;
  std::string pending_;
};

// Starts `dtgcal emulator ARGS` and returns its ADDRESS (127.0.0.1:PORT or /dev/pts/N).
std::string StartEmulator(ChildProcess& emulator, double timeout_s = 20.0);

}  // namespace dtg::hw::test

#include "dtg/hw/archive/process_identity.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace dtg::hw {

namespace {

std::string FirstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// Field 22 of /proc/PID/stat (starttime); -1 when the process does not exist. The command name
// (field 2) is in parentheses and may hold spaces, so fields are counted after the last ')'.
std::int64_t StartTicks(std::int64_t pid) {
  const std::string stat = FirstLine("/proc/" + std::to_string(pid) + "/stat");
  const std::size_t paren = stat.rfind(')');
  if (paren == std::string::npos) return -1;
  std::istringstream fields(stat.substr(paren + 1));
  std::string field;
  for (int i = 3; i <= 22; ++i)
    if (!(fields >> field)) return -1;
  try {
    return std::stoll(field);
  } catch (...) {
    return -1;
  }
}

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "";
  return name;
}

}  // namespace

ProcessIdentity ProcessOf(std::int64_t pid) {
  ProcessIdentity p;
  p.pid = pid;
  p.boot_id = FirstLine("/proc/sys/kernel/random/boot_id");
  p.host = HostName();
  p.start_ticks = StartTicks(pid);
  return p;
}

ProcessIdentity CurrentProcess() { return ProcessOf(static_cast<std::int64_t>(getpid())); }

Liveness Check(const ProcessIdentity& owner) {
  const ProcessIdentity self = CurrentProcess();
  if (owner.host != self.host) return Liveness::kUnknown;
  if (owner.boot_id != self.boot_id) return Liveness::kGone;  // the machine rebooted since
  if (owner.pid <= 0) return Liveness::kGone;
  const std::int64_t ticks = StartTicks(owner.pid);
  // A zombie still has its /proc entry but will never write again: killed is what it is.
  const std::string stat = FirstLine("/proc/" + std::to_string(owner.pid) + "/stat");
  const std::size_t paren = stat.rfind(')');
  const bool zombie = paren != std::string::npos && stat.find(" Z ", paren) == paren + 1;
  return ticks >= 0 && ticks == owner.start_ticks && !zombie ? Liveness::kAlive : Liveness::kGone;
}

}  // namespace dtg::hw

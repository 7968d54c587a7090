// Who owns a running session: the process that runs it, named so that another process can tell
// later whether it still exists. A pid alone is not enough: after a reboot or a long time the
// number is reused, so the identity also holds the kernel's boot id, the host name (an archive
// on a shared disk is read from other machines) and the process's start time in clock ticks
// since boot (/proc/PID/stat field 22), which a reused pid does not share.
#pragma once

#include <cstdint>
#include <string>

namespace dtg::hw {

struct ProcessIdentity {
  std::int64_t pid = 0;
  std::string boot_id;  // /proc/sys/kernel/random/boot_id
  std::string host;     // gethostname
  std::int64_t start_ticks = 0;
};

// This process.
ProcessIdentity CurrentProcess();
// Another process of this machine; start_ticks is -1 when it does not exist.
ProcessIdentity ProcessOf(std::int64_t pid);

enum class Liveness {
  kAlive,    // the same process still runs on this machine
  kGone,     // it ran on this machine and no longer exists (killed, crashed, rebooted since)
  kUnknown,  // another host: it cannot be checked from here
};

Liveness Check(const ProcessIdentity& owner);

}  // namespace dtg::hw

// The temporary files of outputs being written (dtg/output_set.h): named TARGET.tmp.PID-START
// (START: the writer's start time, clock ticks since boot, which tells a reused PID) beside
// their target, removed when SIGINT, SIGTERM or SIGHUP ends the process, and swept by the next
// writer of the same target after a kill -9 (docs/reliability.md, "Interrupted outputs").
//
// The registry is fixed storage read by the signal handler, which only unlinks, restores the
// default action and raises the signal again, so that the process still ends "killed by signal"
// (exit 128 + N in a shell) as it did before it had outputs to clean up.
#pragma once

#include <string>

namespace dtg {

// TARGET.tmp.PID-START: this process's temporary name for `target` (the path the kernel writes).
std::string TempNameFor(const std::string& target);

// Registers `temp` so that SIGINT, SIGTERM or SIGHUP unlinks it before the process dies of the
// signal; returns a slot for ForgetTempFile, or -1 when every slot is taken (or the path is too
// long for one): such a file is still swept by the next run. While any file is registered the
// handler is installed for each of these signals whose action is the default one; an ignored
// signal (a background job's SIGINT) stays ignored and another handler (a session's stop handler,
// Python's SIGINT) stays in charge.
int RegisterTempFile(const std::string& temp);
// The file was renamed or removed: no longer the handler's to unlink. -1 is ignored.
void ForgetTempFile(int slot);

// Removes the TARGET.tmp.PID[-START][.old] files beside `target` whose PID is no live process
// (kill(PID, 0) fails with ESRCH) or a process started at another time than START (the PID reused):
// the leftovers of a writer killed by SIGKILL or a power loss. A live writer's file (this process's
// included), another name and any error are left alone. Returns how many
// were removed.
int SweepStaleTempFiles(const std::string& target);

// While one exists, SIGINT, SIGTERM and SIGHUP handled by the registry are held back: a set of
// renames (OutputSet::Commit) runs to its end, and a signal that came meanwhile ends the process
// when the last one is destroyed. Any thread may receive the signal; the hold is process-wide.
class SignalsDeferred {
 public:
  SignalsDeferred();
  ~SignalsDeferred();
  SignalsDeferred(const SignalsDeferred&) = delete;
  SignalsDeferred& operator=(const SignalsDeferred&) = delete;
};

}  // namespace dtg

// Every output of one command written as a set (docs/reliability.md, "Interrupted outputs"): each
// to its temporary file TARGET.tmp.PID beside its target, flushed and fsynced, and only when all
// are written, renamed over their targets in one final step. A failure, an exception or a
// SIGINT/SIGTERM/SIGHUP before that step changes no target and leaves no temporary file (the
// signal's handler unlinks them: dtg/temp_files.h); a kill -9 leaves temporary files that the next
// writer of the same target sweeps. Signals are held back during the renames, so that a set is
// never left half renamed, and a rename that fails puts back the targets already replaced (their
// old contents, kept as hard links until the last rename), so that a set is replaced whole or
// not at all.
//
// Targets are resolved as dtg/output_target.h does: a symlink's target is replaced (the link
// kept); a character device or a FIFO is written in place, never replaced, and so is `-`, the
// process's standard output. Such a stream is spooled to an unlinked scratch file and copied out
// in the final step, before the renames (a stream that fails there leaves the files unchanged).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace dtg {

class OutputSet;

// One output being written in pieces: a large file (a raw samples CSV) is never held whole.
class OutputWriter {
 public:
  ~OutputWriter();
  OutputWriter(const OutputWriter&) = delete;
  OutputWriter& operator=(const OutputWriter&) = delete;

  // Appends `bytes` (buffered). Throws dtg::Error (bad input, output.write) when the disk refuses.
  void Write(std::string_view bytes);

 private:
  friend class OutputSet;
  struct Target;
  explicit OutputWriter(std::unique_ptr<Target> target);
  void Flush();
  void Finish();   // flushed, fsynced and closed (a stream's spool stays open)
  void CopyOut();  // a stream: its spool to the target
  void Rename();   // a file: its temporary over the target
  void Discard();  // removes the temporary file, if any
  // The rollback of a set whose renames fail part way: the old target kept as a hard link
  // (TARGET.tmp.PID-START.old) before the renames, put back over a renamed one, else dropped.
  void KeepOld();
  void PutBack();
  void DropOld();

  std::unique_ptr<Target> t_;
};

class OutputSet {
 public:
  OutputSet();
  // Not committed: every temporary file removed, no target changed.
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Stages `contents` for `path` (written to its temporary file now). Throws dtg::Error (bad
  // input): output.path (empty), output.kind (a directory, block device or socket), output.clash
  // (a target of this set already), output.open, output.write.
  void Add(const std::string& path, std::string_view contents);
  // Stages `path` to be written in pieces; the writer lives until the set is committed or
  // destroyed. Throws as Add does.
  OutputWriter& Open(const std::string& path);
  // The streams copied out, then every temporary file renamed over its target. Throws dtg::Error
  // (output.write, output.rename); called once.
  void Commit();

  bool empty() const { return writers_.empty(); }

 private:
  std::vector<std::unique_ptr<OutputWriter>> writers_;
  bool committed_ = false;
};

// True once an output of this process was staged for `-`: standard output then carries that
// output's bytes, and the command's own text (a result table) belongs on standard error.
bool StandardOutputIsData();

}  // namespace dtg

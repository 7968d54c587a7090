// Output files are written completely or not at all (docs/formats.md): write to a temporary name in
// the same directory (TARGET.tmp.PID), flush and fsync, then rename over the target. A symlink is
// followed (its target replaced, the link kept); a character device, a FIFO and `-` (standard
// output) are written in place, never replaced by a regular file; a directory, block device or
// socket is refused. One file of a command with several outputs is one entry of an OutputSet
// (dtg/output_set.h) instead, so that all are renamed together.
#pragma once

#include <string>

namespace dtg {

// Throws dtg::Error (bad input: output.open, output.write, output.rename, output.kind) when the
// target cannot be written; never leaves a partial file. A set of one (dtg/output_set.h): its
// temporary file is removed on SIGINT/SIGTERM/SIGHUP and swept by the next writer after a kill -9.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace dtg

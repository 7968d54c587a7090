// Output files are written completely or not at all (docs/formats.md): write to a temporary name in
// the same directory, flush and fsync, then rename over the target. A symlink is followed (its
// target replaced, the link kept); a character device or a FIFO is written in place, never
// replaced by a regular file; a directory, block device or socket is refused.
#pragma once

#include <string>

namespace dtg {

// Throws dtg::Error (bad input: output.open, output.write, output.rename, output.kind) when the
// target cannot be written; never leaves a partial file.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace dtg

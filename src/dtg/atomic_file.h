// Output files are written completely or not at all (docs/formats.md): write to a temporary name in
// the same directory, flush and fsync, then rename over the target.
#pragma once

#include <string>

namespace dtg {

// Throws dtg::Error (bad input) when the directory is not writable; never leaves a partial file.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace dtg

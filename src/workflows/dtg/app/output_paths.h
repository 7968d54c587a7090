// An output path that names an input (or another output, or the archive) would destroy it:
// `export a.db --session S --csv a.db` turned the archive into a CSV. Every command checks its
// paths here before reading or writing anything.
#pragma once

#include <string>
#include <vector>

namespace dtg::app {

// A path and the request field that gave it ("csv", "archive"), for the message. Empty paths
// (a field not given) are skipped.
struct NamedPath {
  std::string option;
  std::string path;
};

// Throws dtg::Error (bad input, id `request.output-clash`, naming both fields and the path) when an
// output is the same file as an input or as another output: the same st_dev and st_ino when both
// exist (hard links, symlinks, `./a` and `a`), else the same canonical path (an output that does
// not exist yet).
void CheckOutputPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

// Throws dtg::Error (bad input, id `request.<field>`: "{@field} is required") unless `given`: a
// request's path or name that has no default (an archive, a session).
void RequireField(const std::string& field, bool given);

}  // namespace dtg::app

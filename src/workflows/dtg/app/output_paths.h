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
  // The path is, or lies in, a directory the workflow creates (a study's or a report's): only the
  // clash is checked here; its kind and directory are that workflow's to check.
  bool in_made_directory = false;
};

// Throws dtg::Error (bad input, id `request.output-clash`, naming both fields and the path) when an
// output is the same file as an input or as another output, however spelled (dtg/output_target.h:
// the same st_dev and st_ino when it exists, hard links and symlinks included; else the same
// directory and name, `./a`, `sub/../a`, a symlinked directory). Two outputs onto one stream
// (/dev/null) do not clash, but `-` (standard output) carries one output only: two outputs `-`, or
// `-` and a file that standard output is redirected to, clash. Also refused before anything runs:
// `request.output-kind` for an output that is a directory, a block device or a socket;
// `output.open` for an output whose directory is missing or not writable.
void CheckOutputPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

// Throws dtg::Error (bad input, id `request.<field>`) when `path` is `-` for an output that is no
// single file (`what`: "a directory", "an archive", "two image files"): standard output can only
// carry one file's bytes.
void RefuseStandardOutput(const std::string& field, const std::string& path,
                          const std::string& what);
// `what` for an archive: a database is read back and written in place, never streamed.
inline constexpr const char* kArchiveIsNoStream =
    "an archive, an SQLite database read and written in place";

// Throws dtg::Error (bad input, id `request.<field>`: "{@field} is required") unless `given`: a
// request's path or name that has no default (an archive, a session).
void RequireField(const std::string& field, bool given);

}  // namespace dtg::app

// Where an output path really writes, resolved as the kernel would open it: symlinks of the
// directories and of the file itself followed. Two spellings of one file (`x.csv`, `./x.csv`,
// `sub/../x.csv`, a symlinked directory, an absolute path) resolve to one target; an output that
// is a device or a FIFO is written in place, never replaced by a regular file. `-` is the
// process's standard output, and a path that names one of its descriptors (/dev/stdout,
// /dev/fd/N) is that descriptor: written in place, whatever it is open on.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <utility>

namespace dtg {

enum class OutputKind {
  kAbsent,   // nothing there yet: written as a new regular file
  kRegular,  // replaced atomically (a temporary in its directory, then a rename)
  kStream,   // a character device or a FIFO: written in place (/dev/null, a pipe's reader)
  kOther,    // a directory, a block device, a socket: refused
};

struct OutputTarget {
  std::string path;  // the file the kernel would write: every symlink followed
  OutputKind kind = OutputKind::kAbsent;
  // `-` (1), /dev/stdout, /dev/fd/N, /proc/self/fd/N: the process's open descriptor N, written in
  // place at its offset (kind kStream; inode that of the descriptor, none when it is closed).
  int descriptor = -1;
  std::string kind_text;  // "directory", "block device", "socket" for kOther
  // The identity that two spellings share: the file's (st_dev, st_ino) when it exists, else its
  // directory's with the file's name.
  std::optional<std::pair<dev_t, ino_t>> inode;
  std::optional<std::pair<dev_t, ino_t>> directory;
  std::string name;
  // Neither exists (a file in a directory still to be made): the absolute path, the symlinks of
  // its existing part resolved and `.`/`..` folded.
  std::string normal;
  bool directory_writable = false;

  bool SameFileAs(const OutputTarget& other) const;
};

// The spelling of standard output as an output path.
inline constexpr const char* kStandardOutputPath = "-";

OutputTarget ResolveOutput(const std::string& path);

}  // namespace dtg

// Splits the bytes a client sends into command lines, with a bound on a line's length: a device
// has a fixed input buffer, and the emulator must not grow without bound (or echo megabytes back)
// because a client sent a 64 MB line. A line longer than the limit is answered once (the caller
// replies -223 "Too much data") and everything up to its '\n' is dropped, so memory stays below
// the limit plus one read however long the line is.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dtg::hw::protocol {

// docs/protocol.md: the longest command is far below this (DATA:FETCH? with three 20-digit
// numbers is ~75 bytes).
constexpr std::size_t kMaxCommandLine = 4096;

struct AssembledLine {
  std::string text;       // without '\n'; empty when too_long
  bool too_long = false;  // the line exceeded the limit; its bytes are being discarded
};

class LineAssembler {
 public:
  explicit LineAssembler(std::size_t max_line = kMaxCommandLine) : max_line_(max_line) {}
  // Appends received bytes; returns the complete lines (and too-long events) they finish.
  std::vector<AssembledLine> Feed(const char* data, std::size_t bytes);
  void Clear();  // drops a partial line (a link drop)
  std::size_t buffered() const { return partial_.size(); }

 private:
  std::size_t max_line_;
  std::string partial_;
  bool discarding_ = false;  // inside a too-long line, until its '\n'
};

}  // namespace dtg::hw::protocol

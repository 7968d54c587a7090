#include "dtg/hw/protocol/line_assembler.h"

#include <cstring>

namespace dtg::hw::protocol {

std::vector<AssembledLine> LineAssembler::Feed(const char* data, std::size_t bytes) {
  std::vector<AssembledLine> out;
  std::size_t at = 0;
  while (at < bytes) {
    const void* eol = std::memchr(data + at, '\n', bytes - at);
    const std::size_t end =
        eol ? static_cast<std::size_t>(static_cast<const char*>(eol) - data) : bytes;
    if (!discarding_) {
      if (partial_.size() + (end - at) > max_line_) {
        // Reported once, as soon as the limit is passed, not when (if ever) the line ends.
        partial_.clear();
        discarding_ = true;
        out.push_back({std::string(), true});
      } else {
        partial_.append(data + at, end - at);
      }
    }
    if (!eol) break;
    if (!discarding_) out.push_back({std::move(partial_), false});
    partial_.clear();
    discarding_ = false;
    at = end + 1;
  }
  return out;
}

void LineAssembler::Clear() {
  partial_.clear();
  discarding_ = false;
}

}  // namespace dtg::hw::protocol

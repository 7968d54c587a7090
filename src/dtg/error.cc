#include "dtg/error.h"

namespace dtg {

std::string Where(const std::string& file, int line, int column) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (line > 0 && column > 0) s += ":" + std::to_string(column);
  return s;
}

void ThrowBadInput(const std::string& id, const std::string& message) {
  throw Error(ErrorKind::kBadInput, id, message);
}

void ThrowUnanswerable(const std::string& id, const std::string& message, Reason reason,
                       IterationState state) {
  throw Error(ErrorKind::kUnanswerable, id, message, reason, state);
}

}  // namespace dtg

// The operator at the stand, for the steps a backend cannot do itself: on a real stand the base
// is turned about the vertical by hand (the emulator does it on STAND:BASE).
#pragma once

#include <string>

namespace dtg::hw {

class OperatorPrompt {
 public:
  virtual ~OperatorPrompt() = default;
  // Shows `instruction` and waits until the operator confirms it was done: true. False when no
  // one can answer (standard input closed or at its end), so that the run stops, resumable.
  virtual bool Confirm(const std::string& instruction) = 0;
};

}  // namespace dtg::hw

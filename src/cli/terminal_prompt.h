// The operator on the terminal: an instruction on standard error, confirmed by a line (Enter) on
// standard input. End of input (stdin closed, a pipe run dry) means nobody is there.
#pragma once

#include <string>

#include "dtg/hw/operator_prompt.h"

namespace dtg::cli {

class TerminalPrompt : public hw::OperatorPrompt {
 public:
  bool Confirm(const std::string& instruction) override;
};

}  // namespace dtg::cli

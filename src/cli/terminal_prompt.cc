#include "terminal_prompt.h"

#include <cstdio>
#include <iostream>

namespace dtg::cli {

bool TerminalPrompt::Confirm(const std::string& instruction) {
  // On its own line: the progress display may have left a half-written one.
  std::fprintf(stderr, "\ndtgcal: operator: %s, then press Enter\n", instruction.c_str());
  std::fflush(stderr);
  std::string line;
  return static_cast<bool>(std::getline(std::cin, line));
}

}  // namespace dtg::cli

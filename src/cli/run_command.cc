// dtgcal run --plan P.yaml --backend sim|serial:DEV|tcp:HOST:PORT --archive A.db --session NAME
// dtgcal run --resume NAME --archive A.db
#include <memory>

#include "hw_cli.h"

namespace dtg::cli {

void RegisterRun(CLI::App& app, Action* action);
const CommandRegistration kRegistration("run", &RegisterRun);

void RegisterRun(CLI::App& app, Action* action) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "Acquire on a stand into the session archive: per position move (the frame only with the "
      "loop open and the drive off), spin up, close the loop, wait for steady state, sample for "
      "the dwell; every chunk of samples is committed as it arrives. Ctrl-C leaves the gyro safe "
      "and the session resumable (exit 130); --resume continues it.\n"
      "Exit status: 0 complete, 2 bad input, 4 hardware or link failure (resumable), 130 "
      "interrupted.");
  o->Register(sub, false);
  sub->callback([o, action] { *action = [o] { return ExecuteRun(*o); }; });
}

}  // namespace dtg::cli

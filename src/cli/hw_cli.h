// Pieces shared by the hardware subcommands (run, certify, emulator, export, sessions): their
// options, the progress display, the Ctrl-C handling and the run's report on the terminal. The
// work itself is the application library's (dtg/app).
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <string>

#include "cli_common.h"
#include "dtg/app/output_paths.h"
#include "dtg/app/session_run.h"
#include "dtg/hw/sequencer/sequencer.h"

namespace dtg::cli {

using app::kDefaultArchive;
using app::kDefaultLatitude;

// Everything `dtgcal run` and `dtgcal certify` take: the library's options, bound to CLI11.
struct RunOptions : app::RunOptions {
  void Register(CLI::App* app, bool certify);
};

// The CLI's side of a run: progress on stderr, Ctrl-C, the operator on the terminal.
// `prompt` must outlive the run.
app::RunHooks TerminalRunHooks(hw::OperatorPrompt* prompt);

// Prints the run's report (or that the session was already complete) to stderr; returns the
// exit status: 0 when the session is complete, 130 after Ctrl-C (the session is resumable).
int ReportRun(const app::RunStatus& status, const std::string& archive);

// The input files of a run (plan, gyro, stand passport, site), for app::CheckOutputPaths.

// Runs a new session or resumes one (app::RunSession) on the terminal; returns ReportRun's
// status and throws dtg::Error otherwise.
int ExecuteRun(const RunOptions& options);

// Ctrl-C and SIGTERM set the flag during a run instead of killing the process; a third Ctrl-C
// kills.
const std::atomic<bool>* InstallStopHandler();
void RemoveStopHandler();

// Progress: on a terminal one rewritten line, otherwise a plain log line per phase.
hw::ProgressSink MakeProgressPrinter();

std::string FormatDuration(double seconds);  // "1h02m03s"

}  // namespace dtg::cli

// Pieces shared by the hardware subcommands (run, certify, emulator, export, sessions): the
// --backend spec, building a rig, the progress display and the Ctrl-C handling.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <memory>
#include <string>

#include "cli_common.h"
#include "dtg/plan.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/export.h"
#include "dtg/hw/rig.h"
#include "dtg/hw/sequencer/sequencer.h"

namespace dtg::cli {

// From the CMake project version (src/cli/CMakeLists.txt), the one place it is written.
constexpr const char* kSoftwareVersion = "dtgcal " DTG_VERSION;
constexpr const char* kDefaultArchive = "dtgcal.db";
constexpr const char* kDefaultLatitude = "55.75";  // the seed's site, Moscow
// docs/physics.md section 2: the stand locks each axis with "30 arcsec or better" repeatability.
constexpr double kStandLockRepeatability_arcsec = 30.0;

// Everything `dtgcal run` and `dtgcal certify` take.
struct RunOptions {
  std::string plan_file;
  std::string backend = "sim";  // sim | serial:DEV | tcp:HOST:PORT
  std::string archive = kDefaultArchive;
  std::string session;
  std::string default_session_prefix;  // default name PREFIX-YYYYMMDDTHHMMSSZ; empty: the plan's name
  std::string resume;
  std::string gyro_file;      // sim; default DefaultSimGyroFile("")
  std::string passport_file;  // sim: the simulated stand's orientation errors
  std::string time_scale = "max";
  std::string faults;         // sim
  std::string sim_model = "physics";  // sim: physics | first-order
  std::string operator_name;
  long seed = 1;
  double reply_timeout_s = 10.0;  // protocol: one reply
  double link_timeout_s = 30.0;   // protocol: how long to keep reconnecting
  // The stand's locking repeatability, arcsec 1-sigma per angle per lock; < 0: the default
  // (sim: the simulated gyro description's value; otherwise kStandLockRepeatability_arcsec).
  double lock_repeatability_arcsec = -1.0;
  SiteOptions site;
  void Register(CLI::App* app, bool certify);
};

// The plan file, or the shipped eight-position plan when none is given: looked up in the source
// tree next to the executable (build/dtgcal -> data/plans/), else an embedded copy of it.
std::string LoadPlanText(const std::string& plan_file, std::string* source);

// Runs a new session or resumes one. Returns 0 when the session is complete, 130 after Ctrl-C
// (the session is resumable); throws dtg::Error otherwise. `session_name` receives the name.
int ExecuteRun(const RunOptions& options, std::string* session_name);

// A file shipped in the source tree (e.g. "data/gyros/table2.yaml"), looked up next to the
// executable (build/dtgcal -> ../); "" when not found.
std::string FindShippedFile(const std::string& relative);
// The simulator's gyro: `gyro_file`, else the shipped data/gyros/table2.yaml, else "" (then the
// sim backend's built-in copy of the Table 2 gyro, hw/dtg/hw/sim_backend/sim_backend.h).
std::string DefaultSimGyroFile(const std::string& gyro_file);

// Ctrl-C sets the flag during a run instead of killing the process; a second Ctrl-C kills.
const std::atomic<bool>* InstallStopHandler();

// Progress: on a terminal one rewritten line, otherwise a plain log line per phase.
hw::ProgressSink MakeProgressPrinter();

// The site a session was created with (its SiteJson in the archive).
Site SessionSite(const hw::SessionRecord& session);
// The stand's locking repeatability recorded with a session (run --lock-repeatability-arcsec),
// else kStandLockRepeatability_arcsec for sessions recorded before it was.
double SessionLockRepeatability_arcsec(const hw::SessionRecord& session);
// The export options of a session: its site and lock repeatability (override >= 0 wins).
hw::ExportOptions SessionExportOptions(const hw::SessionRecord& session, int batches,
                                       double lock_override_arcsec);

std::string FormatDuration(double seconds);  // "1h02m03s"
std::string CompactUtc();                    // "20261213T105355Z", for default session names

}  // namespace dtg::cli

// A session run: create a session from a plan (or resume one from the archive), build its rig,
// check it, and execute the plan on it with the sequencer (dtg/hw/sequencer/sequencer.h).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dtg/app/equipment_due.h"
#include "dtg/app/output_paths.h"
#include "dtg/app/site_spec.h"
#include "dtg/hw/archive/export.h"
#include "dtg/hw/operator_prompt.h"
#include "dtg/hw/protocol/protocol_rig.h"
#include "dtg/hw/sequencer/sequencer.h"
#include "dtg/request_checks.h"

namespace dtg::app {

constexpr const char* kDefaultArchive = "dtgcal.db";
constexpr const char* kDefaultLatitude = "55.75";  // the seed's site, Moscow

// A reply or link timeout (the protocol's), and the stand's locking repeatability (the export's).
using hw::kLockRepeatabilityRange_arcsec;
using hw::kTimeoutRange_s;

// Everything a run or a certification takes. Request fields: plan, backend, archive, session,
// resume, gyro, gyro_serial, stand_passport, time_scale, faults, sim_model, operator, seed,
// reply_timeout_s, link_timeout_s, lock_repeatability_arcsec, buffer_dir and the site's (lat_deg,
// height_m, site).
struct RunOptions {
  std::string plan_file;                  // empty: the shipped eight-position plan (plan_source.h)
  std::string backend = "sim";            // sim | serial:DEV | tcp:HOST:PORT (backend.h)
  std::string archive = kDefaultArchive;  // created when missing (a new session)
  // Name of a new session; empty: PREFIX-YYYYMMDDTHHMMSSZ, with -2, -3... on a clash.
  std::string session;
  std::string default_session_prefix;  // PREFIX of the default name; empty: the plan's name
  // Resume this session instead of creating one; `latest` (session_pick.h): the archive's newest
  // session, of gyro_serial when given.
  std::string resume;
  std::string gyro_file;  // sim; default DefaultSimGyroFile("")
  // The serial of the gyro on the stand, recorded for the session (sessions, history, report and
  // the results name the gyro by it) in place of the one the controller reports (*IDN?, the
  // simulator: the description's id), which is kept beside it in the session's backend options
  // (`reported_gyro_serial`) and its events. A resume checks the controller against what it
  // reported when the session was created. Empty: the controller's.
  std::string gyro_serial;
  std::string passport_file;  // sim: the simulated stand's orientation errors
  std::string time_scale = "max";
  std::string faults;                 // sim
  std::string sim_model = "physics";  // sim: physics | first-order
  std::string operator_name;          // empty: $USER
  // sim: the seed of every random draw. Not given: a new one is drawn for each new session
  // (DrawSessionSeed), so that repeated sessions are independent; either way it is recorded with
  // the session (backend options `seed`, the events, the result's fit.sim_seed), so that the
  // session can be repeated with it.
  std::optional<std::uint64_t> seed;
  double reply_timeout_s = 10.0;  // protocol: one reply
  double link_timeout_s = 30.0;   // protocol: how long to keep reconnecting
  // The stand's locking repeatability, arcsec 1-sigma per angle per lock; < 0: the default
  // (sim: the simulated gyro description's value; otherwise kStandLockRepeatability_arcsec).
  double lock_repeatability_arcsec = -1.0;
  SiteSpec site;  // a new session's site; neither given: kDefaultLatitude, height 0 (sim only)
  // A session on a PostgreSQL archive: where its writes wait while the server cannot be reached
  // (hw/dtg/hw/archive/session_buffer.h); empty: hw::DefaultBufferDir(). A resume also uploads
  // the buffers the session's runs on this host left there.
  std::string buffer_dir;
  // What to do while an instrument of the archive's equipment register is past due
  // (equipment_due.h): the lab file's equipment_policy when the caller has one (certify's lab
  // file, jobs::Certify); nullopt: the policy of the lab the archive keeps, else warn.
  std::optional<PastDuePolicy> past_due_policy;
  // The files the run reads, by request field (plan, gyro, stand_passport, site).
  std::vector<NamedPath> Inputs() const;
  // Throws dtg::Error (bad input, request.<field>): no input file is the archive, the backend
  // spec and options (backend.h: sim model, time scale, faults, timeouts) and the lock
  // repeatability. RunSession calls it first.
  void Validate() const;
};

// What the run reports to and asks of its caller; every member may be empty.
struct RunHooks {
  hw::ProgressSink progress;  // the sequencer's progress
  // Called just before the sequencer starts; returns the flag it polls to stop (nullptr: never).
  // The CLI installs its Ctrl-C handler here, so that Ctrl-C while connecting still kills.
  std::function<const std::atomic<bool>*()> begin_sequence;
  std::function<void()> end_sequence;           // called when the sequencer has returned
  hw::OperatorPrompt* prompt = nullptr;         // asked to turn the base by hand (nullptr: nobody)
  std::function<void(const std::string&)> log;  // notes for the operator (e.g. a default site)
  // Warnings for the operator before anything is measured: an instrument of the equipment
  // register past its calibration due date under the lab's policy warn (equipment_due.h).
  std::function<void(const std::string&)> warning;
};

enum class RunOutcome {
  kAlreadyComplete,  // --resume of a complete session: nothing was run
  kComplete,         // the session is complete
  kInterrupted,      // the stop flag was set; the session is resumable
};

struct RunStatus {
  RunOutcome outcome = RunOutcome::kComplete;
  std::string session_name;
  hw::SequencerReport report;  // of this run (not kAlreadyComplete)
};

// Runs a new session or resumes one. Before the stand is touched and before a session is stored,
// the equipment register's due dates (CheckEquipmentDue: hooks.warning, or equipment.past-due
// under the policy refuse). Throws dtg::Error for bad input (exit 2) and hardware faults (exit 4,
// the session stays resumable); on a PostgreSQL archive whose server could not be reached at the
// end, archive.buffered (exit 4) naming the buffer that holds the writes.
RunStatus RunSession(const RunOptions& options, const RunHooks& hooks = {});

// A seed for a simulated session: uniform in [1, 2^53) from std::random_device, so that any JSON
// reader keeps it exactly.
std::uint64_t DrawSessionSeed();

// The serial a gyro may be recorded under: what a measurements file's gyro column can hold
// (no comma, quote or line break, not empty) of at most 64 bytes. Throws dtg::Error (bad input,
// request.<field>) otherwise.
void CheckGyroSerial(const std::string& field, const std::string& serial);

// "20261213T105355Z" (now, UTC), for default session names.
std::string CompactUtc();

}  // namespace dtg::app

// Executes a session's plan on a rig and stores everything in the archive (issue 5).
//
// Per plan start: a new turn-on of the gyro. Per position: move (the SafetyGuard opens the loop
// and switches the drive off first when the frame turns about xi, and checks the position code
// and the lock afterwards); spin up and close the loop if the gyro is not running; wait for
// steady state (from the data, bounded by `settle_timeout`); sample for the dwell, committing
// the chunks to the archive as they arrive (every chunk available at once in one transaction,
// so a host that falls behind catches up); mark the measurement complete.
//
// Resume: the archive says what is complete. Measurements left `measuring` by a killed run become
// `aborted` (their samples stay in the archive, unused). A position is measured again only when it
// has no complete measurement, or when its opposite partner (same start, phi + 180 deg) is to be
// measured in the new turn-on: the seed's analytic solution differences opposite positions to
// remove the turn-on drift w0, which only works if both were measured in the same turn-on.
//
// Any failure or a stop request leaves the gyro safe (loop open, drive off: TryMakeSafe) and the
// session resumable (state `failed` or `interrupted`).
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/session_writer.h"
#include "dtg/hw/operator_prompt.h"
#include "dtg/hw/rig.h"
#include "dtg/hw/safety_guard.h"
#include "dtg/request_checks.h"

namespace dtg::hw {

struct SequencerProgress {
  int position = 0;   // 1-based, of `positions`
  int positions = 0;  // positions to measure in this run
  std::string label;
  std::string phase;         // moving, spinning up, settling, sampling, done
  double elapsed_s = 0.0;    // device time since this run began
  double remaining_s = 0.0;  // planned device time still to go
  double fraction = 0.0;     // of the current phase, 0..1
};
using ProgressSink = std::function<void(const SequencerProgress&)>;

// The settle bound's factor on the plan's settle time: [1, 1000] (never below the settle time).
inline constexpr Range kSettleTimeoutFactorRange{1.0, 1000.0};
// The settle bound's allowance beyond it, s: [0, 1 day].
inline constexpr Range kSettleTimeoutExtraRange_s{0.0, 86400.0};
// The data of one sample_chunks row, s: (0, 1 h].
inline constexpr Range kChunkRange_s{0.0, 3600.0, true, false};

struct SequencerOptions {
  double settle_timeout_factor = 4.0;  // settle bound = factor * settle_s + settle_timeout_extra_s
  double settle_timeout_extra_s = 60.0;
  double chunk_s = 1.0;  // samples per sample_chunks row, s of data
  // When the device is ahead, up to this many chunks are fetched and committed in one
  // transaction (bounds the size of one fetch and of one transaction; kCountRange).
  std::size_t max_chunks_per_commit = 60;
  // Throws dtg::Error (bad input, request.<field>) for a field outside its range; the Sequencer
  // calls it.
  void Validate() const;
};

enum class SequencerOutcome { kComplete, kInterrupted };

struct SequencerReport {
  SequencerOutcome outcome = SequencerOutcome::kComplete;
  int measured = 0;        // positions measured in this run
  int remeasured = 0;      // of them, positions that had a complete measurement before
  int skipped = 0;         // positions already complete
  double planned_s = 0.0;  // planned device time of this run
  double actual_s = 0.0;   // device time it took
};

class Sequencer {
 public:
  // `prompt`: the operator, asked to turn the base when the rig cannot (nullptr: nobody, so such
  // a run stops with hw.no-operator). `archive`: the Archive itself, or a writer that buffers
  // locally while the archive's server cannot be reached (session_buffer.h).
  Sequencer(Rig& rig, SessionWriter& archive, std::int64_t session_id,
            SequencerOptions options = {}, ProgressSink progress = nullptr,
            const std::atomic<bool>* stop = nullptr, OperatorPrompt* prompt = nullptr);
  // Runs (or resumes) the session. Throws dtg::Error after leaving the gyro safe and recording
  // the failure; returns kInterrupted after a stop request.
  SequencerReport Run();

  void LogEvent(const std::string& kind, const std::string& message);

 private:
  void MeasurePosition(const PositionRecord& p, const std::string& turn_on, double dwell_rate_hz);
  void Settle(const PositionRecord& p);
  void TurnBase(double azimuth_deg);
  // Adds the device time since the last call to the session's actual duration in the archive.
  void AccountDuration();
  bool StopRequested() const { return stop_ && stop_->load(); }
  void Report(const std::string& phase, double fraction);

  Rig& rig_;
  SessionWriter& archive_;
  std::int64_t session_id_;
  SequencerOptions options_;
  ProgressSink progress_;
  const std::atomic<bool>* stop_;
  OperatorPrompt* prompt_;
  SafetyGuard guard_;
  std::uint64_t next_seq_ = 0;
  SequencerProgress state_;
  double run_t0_s_ = 0.0;
  double accounted_t_s_ = 0.0;  // device time up to which the session's actual duration is stored
  double remaining_planned_s_ = 0.0;
};

}  // namespace dtg::hw

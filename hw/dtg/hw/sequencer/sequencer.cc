#include "dtg/hw/sequencer/sequencer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "dtg/execution_plan.h"
#include "dtg/hw/hw_error.h"
#include "dtg/hw/sequencer/steady_state.h"

namespace dtg::hw {

namespace {

bool SameStartOpposite(const PositionRecord& a, const PositionRecord& b) {
  if (a.start_id != b.start_id || a.id == b.id) return false;
  if (std::abs(a.theta_deg - b.theta_deg) > 1e-9) return false;
  const double d = std::fmod(std::abs(a.phi_deg - b.phi_deg), 360.0);
  return std::abs(d - 180.0) < 1e-9;
}

}  // namespace

void SequencerOptions::Validate() const {
  CheckInRange("request.settle_timeout_factor", "settle_timeout_factor", settle_timeout_factor,
               kSettleTimeoutFactorRange, "");
  CheckInRange("request.settle_timeout_extra_s", "settle_timeout_extra_s", settle_timeout_extra_s,
               kSettleTimeoutExtraRange_s, "s");
  CheckInRange("request.chunk_s", "chunk_s", chunk_s, kChunkRange_s, "s");
  CheckInRange("request.max_chunks_per_commit", "max_chunks_per_commit",
               static_cast<double>(max_chunks_per_commit), kCountRange, "");
}

Sequencer::Sequencer(Rig& rig, SessionWriter& archive, std::int64_t session_id,
                     SequencerOptions options, ProgressSink progress, const std::atomic<bool>* stop,
                     OperatorPrompt* prompt)
    : rig_(rig),
      archive_(archive),
      session_id_(session_id),
      options_((options.Validate(), options)),
      progress_(std::move(progress)),
      stop_(stop),
      prompt_(prompt),
      guard_(rig.stand(), rig.gyro(), [this](const std::string& kind, const std::string& message) {
        LogEvent(kind, message);
      }) {
  rig_.SetEventSink(
      [this](const std::string& kind, const std::string& message) { LogEvent(kind, message); });
}

void Sequencer::LogEvent(const std::string& kind, const std::string& message) {
  archive_.LogEvent(session_id_, kind, message);
}

void Sequencer::Report(const std::string& phase, double fraction) {
  if (!progress_) return;
  state_.phase = phase;
  state_.fraction = std::clamp(fraction, 0.0, 1.0);
  state_.elapsed_s = rig_.DeviceTime_s() - run_t0_s_;
  state_.remaining_s = std::max(0.0, remaining_planned_s_ - state_.elapsed_s);
  progress_(state_);
}

SequencerReport Sequencer::Run() {
  SequencerReport report;
  // First of all: a session another live process is measuring must not be touched (its open
  // measurement would be aborted below).
  archive_.ClaimSession(session_id_);
  run_t0_s_ = rig_.DeviceTime_s();
  accounted_t_s_ = run_t0_s_;
  const int aborted = archive_.AbortOpenMeasurements(session_id_);
  if (aborted > 0)
    LogEvent("resume", std::to_string(aborted) +
                           " measurement(s) left open by an interrupted run marked aborted; "
                           "their positions are measured again");

  const std::vector<PositionRecord> positions = archive_.Positions(session_id_);
  std::set<std::int64_t> todo;
  std::set<std::int64_t> had_complete;
  for (const PositionRecord& p : positions) {
    if (archive_.CompleteMeasurementOf(p.id))
      had_complete.insert(p.id);
    else
      todo.insert(p.id);
  }
  // Opposite partners must share a turn-on (see the header): pull the complete partner of every
  // position still to measure into this run.
  std::set<std::int64_t> partners;
  for (const PositionRecord& p : positions)
    if (todo.count(p.id))
      for (const PositionRecord& q : positions)
        if (had_complete.count(q.id) && SameStartOpposite(p, q)) partners.insert(q.id);
  for (std::int64_t id : partners) {
    todo.insert(id);
    ++report.remeasured;
  }
  report.skipped = static_cast<int>(positions.size() - todo.size());
  if (!partners.empty())
    LogEvent("resume", std::to_string(partners.size()) +
                           " complete position(s) measured again with their opposite partner, "
                           "so that each pair shares one turn-on");

  std::vector<PositionRecord> run;
  for (const PositionRecord& p : positions)
    if (todo.count(p.id)) run.push_back(p);
  if (run.empty()) {
    archive_.SetSessionState(session_id_, "complete");
    return report;
  }

  std::vector<ExecutionStep> steps;
  for (const PositionRecord& p : run) steps.push_back(ExecutionStepAt(p, p.planned_samples));
  archive_.SetSessionState(session_id_, "running");
  LogEvent("run", "measuring " + std::to_string(run.size()) + " of " +
                      std::to_string(positions.size()) + " position(s)");
  state_.positions = static_cast<int>(run.size());

  try {
    // Whatever the rig was doing before (a killed run leaves the gyro running), every start is a
    // fresh turn-on, so begin from the safe state.
    guard_.MakeSafe();
    report.planned_s = PlannedDuration_s(steps, rig_.stand().ReadPositionCode(), rig_.Timing());
    remaining_planned_s_ = report.planned_s;
    double base_deg = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < run.size();) {
      // One plan start = one turn-on.
      const std::string start_id = run[i].start_id;
      std::string turn_on;
      for (; i < run.size() && run[i].start_id == start_id; ++i) {
        const PositionRecord& p = run[i];
        state_.position = static_cast<int>(i) + 1;
        state_.label = p.label;
        if (StopRequested()) break;
        Report("moving", 0.0);
        if (!(std::abs(p.base_azimuth_deg - base_deg) < 1e-9)) {
          // Turning the whole stand about the vertical turns the spin axis too: gyro safe first.
          guard_.MakeSafe();
          if (!turn_on.empty())
            ThrowHardware("hw.base-turn", "the base azimuth changes inside start " + start_id);
          TurnBase(p.base_azimuth_deg);
          base_deg = p.base_azimuth_deg;
          if (StopRequested()) break;  // asked while the operator turned the base
        }
        guard_.MoveTo(ExecutionStepAt(p, p.planned_samples).code);
        if (turn_on.empty()) {
          Report("spinning up", 0.0);
          guard_.SpinUp();
          guard_.CloseLoop();
          turn_on = archive_.NewTurnOn(session_id_, start_id);
          LogEvent("turn-on", "gyro started (" + turn_on + ") at " + p.label);
        }
        Settle(p);
        if (StopRequested()) break;
        MeasurePosition(p, turn_on, rig_.gyro().SampleRate_hz());
        AccountDuration();  // now, not at the end: a killed run keeps the time it spent
        if (StopRequested()) break;
        ++report.measured;
      }
      if (StopRequested()) {
        guard_.TryMakeSafe();
        archive_.AbortOpenMeasurements(session_id_);
        LogEvent("operator",
                 "stop requested: gyro left safe (loop open, drive off); the session "
                 "is resumable");
        archive_.SetSessionState(session_id_, "interrupted");
        report.outcome = SequencerOutcome::kInterrupted;
        AccountDuration();
        report.actual_s = accounted_t_s_ - run_t0_s_;
        return report;
      }
      guard_.MakeSafe();  // the turn-on ends with its start
    }
    AccountDuration();
    report.actual_s = accounted_t_s_ - run_t0_s_;
    Report("done", 1.0);
    archive_.SetSessionState(session_id_, "complete");
    LogEvent("run", "complete: planned " + std::to_string(report.planned_s) + " s, actual " +
                        std::to_string(report.actual_s) + " s of device time");
    return report;
  } catch (const dtg::Error& e) {
    // Safe first, then the record: a fault must never leave the loop closed.
    guard_.TryMakeSafe();
    // The archive was busy for the whole wait: recording the fault would wait as long again. The
    // session's owner is this process, so once it exits the session reads interrupted, and the
    // resume aborts the open measurement itself.
    // The same for a server that cannot be reached: every write would fail (or wait) too.
    if (e.id() == "archive.busy" || e.id() == "archive.unreachable") throw;
    try {
      LogEvent("fault", e.what());  // the message with its id
      archive_.AbortOpenMeasurements(session_id_);
      archive_.SetSessionState(session_id_, "failed");
    } catch (...) {
    }
    throw;
  }
}

void Sequencer::AccountDuration() {
  const double now_s = rig_.DeviceTime_s();
  archive_.AddActualDuration(session_id_, now_s - accounted_t_s_);
  accounted_t_s_ = now_s;
}

void Sequencer::TurnBase(double azimuth_deg) {
  std::ostringstream deg;
  deg << azimuth_deg;
  try {
    rig_.SetBaseAzimuth(azimuth_deg);
    LogEvent("operator", "base azimuth set to " + deg.str() + " deg");
    return;
  } catch (const dtg::Error& e) {
    if (e.id() != "hw.base-manual") throw;
  }
  // A real stand: the operator turns the base by hand; the gyro is already safe (see Run).
  const std::string instruction = "turn the stand's base to " + deg.str() + " deg azimuth";
  if (!prompt_ || !prompt_->Confirm(instruction))
    ThrowHardware("hw.no-operator", "the stand's base must be turned by hand to " + deg.str() +
                                        " deg azimuth, but no operator answered (no terminal on "
                                        "standard input); resume the session at the stand");
  LogEvent("operator", "the operator confirmed: base turned to " + deg.str() + " deg azimuth");
}

void Sequencer::Settle(const PositionRecord& p) {
  GyroElectronics& gyro = rig_.gyro();
  const double rate_hz = gyro.SampleRate_hz();
  SteadyStateOptions o;
  o.min_settle_s = p.settle_s;
  SteadyStateDetector detector(rate_hz, o);
  const double timeout_s =
      options_.settle_timeout_factor * p.settle_s + options_.settle_timeout_extra_s;
  const std::size_t chunk = std::max<std::size_t>(1, std::lround(options_.chunk_s * rate_hz));
  next_seq_ = gyro.NextSeq();
  while (!detector.Steady()) {
    if (StopRequested()) return;
    if (detector.Elapsed_s() > timeout_s)
      ThrowHardware("hw.not-settled", "the currents at " + p.label + " did not settle within " +
                                          std::to_string(timeout_s) + " s");
    const std::vector<CurrentSample> samples = gyro.Read(next_seq_, chunk, chunk);
    for (const CurrentSample& s : samples) detector.Add(s);
    next_seq_ = samples.back().seq + 1;
    const GyroStatus st = gyro.Status();
    if (st.rotor_at_stop)
      ThrowHardware("hw.rotor-at-stop", "the rotor is at its stop at " + p.label);
    if (!st.loop_closed || !st.drive_on)
      ThrowHardware("hw.loop-lost",
                    "the loop opened or the drive stopped while settling at " + p.label);
    Report("settling", detector.Elapsed_s() / std::max(p.settle_s, 1e-9));
  }
}

void Sequencer::MeasurePosition(const PositionRecord& p, const std::string& turn_on,
                                double rate_hz) {
  GyroElectronics& gyro = rig_.gyro();
  const std::int64_t measurement = archive_.BeginMeasurement(p.id, turn_on);
  const std::size_t chunk = std::max<std::size_t>(1, std::lround(options_.chunk_s * rate_hz));
  const std::size_t batch_max = chunk * std::max<std::size_t>(1, options_.max_chunks_per_commit);
  std::int64_t stored = 0;
  while (stored < p.planned_samples) {
    if (StopRequested()) return;
    const std::size_t remaining = static_cast<std::size_t>(p.planned_samples - stored);
    // At least one chunk; more when the device is ahead (the host fell behind): those are
    // stored together below, so catching up costs one commit instead of one per chunk.
    const std::size_t n = std::min(chunk, remaining);
    std::vector<CurrentSample> samples = gyro.Read(next_seq_, n, std::min(batch_max, remaining));
    if (samples.size() < n || samples.front().seq != next_seq_)
      ThrowHardware(
          "hw.samples-lost",
          "the device returned samples " +
              (samples.empty() ? std::string("none") : std::to_string(samples.front().seq)) +
              ".. when " + std::to_string(next_seq_) +
              " was due: its buffer overflowed because the host fell behind (with the "
              "simulator: a time scale faster than it can simulate and store; use " +
              RequestField("time_scale", "max") + ")");
    // Whole chunks only, except the last of the dwell; the rest is fetched again next time
    // (the device discards only samples older than the first one asked for).
    if (samples.size() > remaining) samples.resize(remaining);
    if (samples.size() < remaining) samples.resize(samples.size() / chunk * chunk);
    const GyroStatus st = gyro.Status();
    if (st.rotor_at_stop || st.loop_saturated || !st.loop_closed)
      ThrowHardware("hw.loop-lost", std::string("while sampling at ") + p.label + ": " +
                                        (st.rotor_at_stop    ? "the rotor hit its stop"
                                         : st.loop_saturated ? "the loop saturated"
                                                             : "the loop opened"));
    archive_.AppendChunks(measurement, samples, chunk);
    next_seq_ = samples.back().seq + 1;
    stored += static_cast<std::int64_t>(samples.size());
    Report("sampling", static_cast<double>(stored) / static_cast<double>(p.planned_samples));
  }
  archive_.CompleteMeasurement(measurement);
}

}  // namespace dtg::hw

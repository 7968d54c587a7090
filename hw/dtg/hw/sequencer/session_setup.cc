#include "dtg/hw/sequencer/session_setup.h"

#include "dtg/execution_plan.h"

namespace dtg::hw {

std::int64_t CreatePlannedSession(Archive& archive, SessionRecord session, const TestPlan& plan,
                                  Rig& rig, NameClash clash, std::string* name_used) {
  const RigIdentity id = rig.Identity();
  session.stand_serial = id.stand_serial;
  if (session.gyro_serial.empty()) session.gyro_serial = id.gyro_serial;
  const PositionCode from = rig.stand().ReadPositionCode();
  const std::vector<ExecutionStep> steps = OrderPlan(plan, from, 0.0);
  session.planned_duration_s = PlannedDuration_s(steps, from, rig.Timing());
  std::vector<PositionRecord> records;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    PositionRecord r;
    static_cast<StandVisit&>(r) = steps[i];
    r.seq = static_cast<int>(i);
    r.planned_samples = steps[i].planned_samples;
    records.push_back(r);
  }
  const std::int64_t session_id = archive.CreateSession(session, records, clash, name_used);
  archive.LogEvent(session_id, "session",
                   "created on " + session.backend + " (" + id.description + "), planned " +
                       std::to_string(session.planned_duration_s) + " s of device time");
  return session_id;
}

}  // namespace dtg::hw

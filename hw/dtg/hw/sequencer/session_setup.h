// A new session: the plan ordered for this rig (execution_plan.h), its positions and planned
// duration written to the archive in one transaction.
#pragma once

#include <cstdint>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/rig.h"
#include "dtg/plan.h"

namespace dtg::hw {

// `session` carries the name, plan text, site, operator, version and backend; this fills the
// stand serial and (unless the session carries one: an operator's) the gyro serial from the rig,
// the planned duration, and returns the session id. `clash` and `name_used` as in
// Archive::CreateSession.
std::int64_t CreatePlannedSession(Archive& archive, SessionRecord session, const TestPlan& plan,
                                  Rig& rig, NameClash clash = NameClash::kRefuse,
                                  std::string* name_used = nullptr);

}  // namespace dtg::hw

// The picture of a plan (issue 15, item 4): an SVG time line of what the stand does, one lane
// per start, from the one stand-time model (hw/sequencer/stand_time.h): base turns, travel
// (Geneva steps), spin-up, settling and dwell, with each dwell labelled by its position.
#pragma once

#include <string>

#include "dtg/hw/rig.h"
#include "dtg/plan.h"

namespace dtg::plan_opt {

std::string PlanTimelineSvg(const TestPlan& plan, const hw::RigTiming& timing = hw::RigTiming{});

}  // namespace dtg::plan_opt

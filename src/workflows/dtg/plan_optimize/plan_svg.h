// The picture of a plan (issue 15, item 4): an SVG time line of what the stand does, one lane
// per start, from the one stand-time model (dtg/stand_time.h): base turns, travel
// (Geneva steps), spin-up, settling and dwell, with each dwell labelled by its position.
#pragma once

#include <string>

#include "dtg/plan.h"
#include "dtg/stand_time.h"

namespace dtg::plan_opt {

std::string PlanTimelineSvg(const TestPlan& plan, const StandTiming& timing = StandTiming{});

}  // namespace dtg::plan_opt

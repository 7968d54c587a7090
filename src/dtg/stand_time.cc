#include "dtg/stand_time.h"

#include "dtg/execution_plan.h"

#include <cmath>
#include <cstdlib>

namespace dtg {

StandTimeSplit StandTimeOfSteps(const std::vector<ExecutionStep>& steps, const PositionCode& from,
                                double from_azimuth_deg, const StandTiming& timing,
                                std::vector<TimeSegment>* segments) {
  StandTimeSplit t;
  PositionCode at = from;
  double azimuth_deg = from_azimuth_deg;
  double now_s = 0.0;
  auto segment = [&](TimeSegment::Kind kind, double duration_s, std::size_t i) {
    if (segments && duration_s > 0) segments->push_back({kind, now_s, duration_s, i});
    now_s += duration_s;
  };
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const ExecutionStep& s = steps[i];
    if (std::abs(s.base_azimuth_deg - azimuth_deg) > 1e-9) {
      ++t.base_turns;
      azimuth_deg = s.base_azimuth_deg;
      segment(TimeSegment::Kind::kOperator, timing.base_turn_s, i);
    }
    const int index_steps =
        std::abs(s.code.xi_index - at.xi_index) + ZSteps(at.z_index, s.code.z_index);
    t.index_steps += index_steps;
    segment(TimeSegment::Kind::kTravel, timing.index_step_s * index_steps, i);
    if (i == 0 || s.start_id != steps[i - 1].start_id) {
      ++t.starts;
      segment(TimeSegment::Kind::kSpinUp, timing.spin_up_s, i);
    }
    t.settle_s += s.settle_s;
    t.dwell_s += s.dwell_s;
    segment(TimeSegment::Kind::kSettle, s.settle_s, i);
    segment(TimeSegment::Kind::kDwell, s.dwell_s, i);
    at = s.code;
  }
  t.travel_s = timing.index_step_s * t.index_steps;
  t.spin_up_s = timing.spin_up_s * t.starts;
  t.operator_s = timing.base_turn_s * t.base_turns;
  return t;
}

StandTimeSplit PlanStandTime(const TestPlan& plan, const StandTiming& timing) {
  const PositionCode home{};
  const double azimuth_deg = plan.starts.empty() ? 0.0 : plan.starts.front().base_azimuth_deg;
  return StandTimeOfSteps(OrderPlan(plan, home, azimuth_deg), home, azimuth_deg, timing);
}

}  // namespace dtg

#include "dtg/execution_plan.h"

#include "dtg/stand_time.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace dtg {

ExecutionStep ExecutionStepAt(const StandVisit& visit, long planned_samples) {
  ExecutionStep step;
  static_cast<StandVisit&>(step) = visit;
  step.code = {XiIndexOfTheta(visit.theta_deg), ZIndexOfPhi(visit.phi_deg)};
  step.planned_samples = planned_samples;
  return step;
}

std::vector<ExecutionStep> OrderPlan(const TestPlan& plan, const PositionCode& from,
                                     double from_base_azimuth_deg) {
  struct Group {
    const PlannedStart* start;
    int xi_index;
    bool used = false;
  };
  std::vector<Group> groups;
  for (const PlannedStart& s : plan.starts) {
    if (s.positions.empty()) continue;
    groups.push_back({&s, XiIndexOfTheta(s.positions.front().theta_deg)});
  }
  std::vector<ExecutionStep> out;
  auto step_of = [&](const PlannedStart& start, const PlannedPosition& p) {
    return ExecutionStepAt(VisitOf(start, p), std::lround(p.dwell_s * plan.sample_rate_hz));
  };
  if (plan.keep_order) {  // `order: as-written`: the plan's order is part of its design
    for (const Group& g : groups)
      for (const PlannedPosition& p : g.start->positions) out.push_back(step_of(*g.start, p));
    return out;
  }
  PositionCode at = from;
  double base_deg = from_base_azimuth_deg;
  for (std::size_t n = 0; n < groups.size(); ++n) {
    // Cost: a base turn outweighs any travel (it needs the operator), then xi steps, then the
    // plan's own order as the tie-break so that equal plans execute as written.
    Group* best = nullptr;
    double best_cost = std::numeric_limits<double>::infinity();
    for (Group& g : groups) {
      if (g.used) continue;
      const bool base_turn = std::abs(g.start->base_azimuth_deg - base_deg) > 1e-9;
      const double cost = (base_turn ? 1000.0 : 0.0) + std::abs(g.xi_index - at.xi_index);
      if (cost < best_cost) {
        best_cost = cost;
        best = &g;
      }
    }
    best->used = true;
    base_deg = best->start->base_azimuth_deg;
    at.xi_index = best->xi_index;
    std::vector<const PlannedPosition*> left;
    for (const PlannedPosition& p : best->start->positions) left.push_back(&p);
    while (!left.empty()) {
      std::size_t pick = 0;
      for (std::size_t i = 1; i < left.size(); ++i)
        if (ZSteps(at.z_index, ZIndexOfPhi(left[i]->phi_deg)) <
            ZSteps(at.z_index, ZIndexOfPhi(left[pick]->phi_deg)))
          pick = i;
      const PlannedPosition& p = *left[pick];
      left.erase(left.begin() + static_cast<long>(pick));
      const ExecutionStep step = step_of(*best->start, p);
      at.z_index = step.code.z_index;
      out.push_back(step);
    }
  }
  return out;
}

double PlannedDuration_s(const std::vector<ExecutionStep>& steps, const PositionCode& from,
                         const StandTiming& timing) {
  const double azimuth_deg = steps.empty() ? 0.0 : steps.front().base_azimuth_deg;
  return StandTimeOfSteps(steps, from, azimuth_deg, timing).Total_s();
}

}  // namespace dtg

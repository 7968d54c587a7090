#include "dtg/plan_optimize/design.h"

#include <cmath>
#include <cstdlib>

#include "dtg/error.h"
#include "dtg/request_checks.h"

namespace dtg::plan_opt {

namespace {

// The frame's travel (+-165 deg: index steps -3..3) and the platform's 8 stops, in deg.
constexpr Range kFrameStopRange_deg{45.0 * kXiIndexMin, 45.0 * kXiIndexMax};
constexpr Range kPlatformStopRange_deg{0.0, 45.0 * (kZIndexCount - 1)};

void CheckStops(const std::vector<int>& stops, const char* field, const Range& range) {
  if (stops.empty())
    ThrowBadField("request." + std::string(field),
                  RequestField(field) + " lists no stop: the search space is empty",
                  {field, "", range.Text(), "deg", {}});
  for (const int k : stops)
    CheckInRange("request." + std::string(field), field, 45.0 * k, range, "deg");
}

}  // namespace

void StandSpace::Validate() const {
  CheckStops(xi, "theta_deg", kFrameStopRange_deg);
  CheckStops(z, "phi_deg", kPlatformStopRange_deg);
  if (azimuths_deg.empty())
    ThrowBadField("request.azimuths_deg",
                  RequestField("azimuths_deg") + " lists no azimuth: the search space is empty",
                  {"azimuths_deg", "", kPlanAngleRange_deg.Text(), "deg", {}});
  for (const double a : azimuths_deg)
    CheckInRange("request.azimuths_deg", "azimuths_deg", a, kPlanAngleRange_deg, "deg");
}

void VisitRules::Validate() const {
  CheckInRange("request.settle_s", "settle_s", settle_s, kPlanSettleRange_s, "s");
  CheckInRange("request.dwell_step_s", "dwell_step_s", dwell_unit_s, kPlanDwellRange_s, "s");
  CheckInRange("request.min_dwell_units", "min_dwell_units", min_dwell_units, kCountRange, "");
  CheckInRange("request.sample_rate_hz", "sample_rate_hz", sample_rate_hz, kPlanSampleRateRange_hz,
               "Hz");
  // The plan reader's rule: at least one sample per position.
  const double samples = dwell_unit_s * min_dwell_units * sample_rate_hz;
  if (samples < 1.0)
    ThrowBadField("request.min_dwell_s",
                  "the shortest dwell (" + RequestField("min_dwell_s") + ", " +
                      ValueText(dwell_unit_s * min_dwell_units) + " s) holds " +
                      ValueText(samples) + " samples at " + RequestField("sample_rate_hz") +
                      ": it must hold at least one",
                  {"min_dwell_s",
                   ValueText(dwell_unit_s * min_dwell_units),
                   "",
                   "s",
                   {{"min_dwell_s", ""}, {"sample_rate_hz", ""}}});
}

int Design::VisitCount() const {
  int n = 0;
  for (const DesignStart& s : starts) n += static_cast<int>(s.visits.size());
  return n;
}

StandSpace FullStandSpace(std::vector<double> azimuths_deg) {
  StandSpace s;
  for (int xi = kXiIndexMin; xi <= kXiIndexMax; ++xi) s.xi.push_back(xi);
  for (int z = 0; z < kZIndexCount; ++z) s.z.push_back(z);
  s.azimuths_deg = std::move(azimuths_deg);
  return s;
}

StandStop GridStop(int xi, int z) { return {PositionLabel(xi, z), 45.0 * xi, 45.0 * z}; }

std::string PositionLabel(int xi, int z) {
  if ((xi == 0 || xi == 2) && z % 2 == 0)
    return std::string(1, xi == 0 ? '1' : '2') + static_cast<char>('A' + z / 2);
  const int theta = 45 * xi;
  return "t" + std::string(theta < 0 ? "m" : "") + std::to_string(std::abs(theta)) + "p" +
         std::to_string(45 * z);
}

TestPlan ToTestPlan(const Design& d, const StandSpace& space, const VisitRules& rules,
                    const std::string& name) {
  TestPlan plan;
  plan.name = name;
  plan.sample_rate_hz = rules.sample_rate_hz;
  plan.keep_order = true;
  for (std::size_t i = 0; i < d.starts.size(); ++i) {
    const DesignStart& s = d.starts[i];
    PlannedStart ps;
    ps.id = "s" + std::to_string(i + 1);
    ps.base_azimuth_deg = space.azimuths_deg.at(static_cast<std::size_t>(s.azimuth));
    for (const DesignVisit& v : s.visits) {
      PlannedPosition p;
      p.label = PositionLabel(s.xi, v.z);
      p.theta_deg = 45.0 * s.xi;
      p.phi_deg = 45.0 * v.z;
      p.dwell_s = rules.dwell_unit_s * v.units;
      p.settle_s = rules.settle_s;
      ps.positions.push_back(p);
    }
    plan.starts.push_back(ps);
  }
  return plan;
}

StandTimeSplit StandTime(const Design& d, const StandSpace& space, const VisitRules& rules,
                         const StandTiming& timing) {
  // The steps of ToTestPlan(d) in its written order, without building the plan's strings (the
  // search times many designs); the same StandTimeOfSteps that PlanStandTime calls.
  std::vector<ExecutionStep> steps;
  steps.reserve(static_cast<std::size_t>(d.VisitCount()));
  for (std::size_t i = 0; i < d.starts.size(); ++i)
    for (const DesignVisit& v : d.starts[i].visits) {
      ExecutionStep e;
      e.start_id = std::to_string(i);
      e.base_azimuth_deg = space.azimuths_deg.at(static_cast<std::size_t>(d.starts[i].azimuth));
      e.dwell_s = rules.dwell_unit_s * v.units;
      e.settle_s = rules.settle_s;
      e.code = {d.starts[i].xi, v.z};
      steps.push_back(e);
    }
  const double az0 = d.starts.empty() ? 0.0 : steps.empty() ? 0.0 : steps.front().base_azimuth_deg;
  return StandTimeOfSteps(steps, PositionCode{}, az0, timing);
}

}  // namespace dtg::plan_opt

// A candidate test plan of plan search (issue 15) in stand terms: starts, each at one frame stop
// (xi index: theta = 45 deg x xi) and one base azimuth, visiting platform stops (z index:
// phi = 45 deg x z) in a fixed order, each for a whole number of dwell units. ToTestPlan makes
// the dtg-test-plan/1 plan the sequencer runs as it is (`order: as-written`), and StandTime
// times it with the one stand-time model (dtg/stand_time.h).
#pragma once

#include <string>
#include <vector>

#include "dtg/plan.h"
#include "dtg/stand_time.h"

namespace dtg::plan_opt {

// The messages of plan search name the fields of the workflow's request (dtg/app/plan_optimize.h:
// theta_deg, phi_deg, azimuths_deg, settle_s, dwell_step_s, ...) where a member here means the
// same in the same unit, so that the front ends word them as their options and keywords.

// What the stand can reach and what the user allows.
struct StandSpace {
  std::vector<int> xi;               // frame stops, index steps of 45 deg (|theta| <= 165 deg)
  std::vector<int> z;                // platform stops 0..7
  std::vector<double> azimuths_deg;  // base azimuths allowed, kPlanAngleRange_deg
  // Throws dtg::Error (bad input: request.theta_deg, request.phi_deg, request.azimuths_deg) for
  // an empty list or a stop the drives cannot reach.
  void Validate() const;
};

// Every frame stop within +-165 deg (-3..3), all 8 platform stops, the given azimuths.
StandSpace FullStandSpace(std::vector<double> azimuths_deg = {0.0});

// Timing of one visit and of the plan: settle per position, dwell in units, the sample rate; each
// within a plan's limits (dtg/plan.h).
struct VisitRules {
  double settle_s = 30.0;         // kPlanSettleRange_s
  double dwell_unit_s = 10.0;     // dwell_s = units x dwell_unit_s; kPlanDwellRange_s
  int min_dwell_units = 3;        // shortest dwell of a visit, >= 1
  double sample_rate_hz = 100.0;  // kPlanSampleRateRange_hz
  // Throws dtg::Error (bad input, request.<field>; dwell_unit_s is the request's dwell_step_s)
  // for a value out of range or a shortest dwell without one sample.
  void Validate() const;
};

struct DesignVisit {
  int z = 0;
  int units = 1;
  bool operator==(const DesignVisit& o) const { return z == o.z && units == o.units; }
};

struct DesignStart {
  int xi = 0;
  int azimuth = 0;  // index into StandSpace::azimuths_deg
  std::vector<DesignVisit> visits;
};

struct Design {
  std::vector<DesignStart> starts;
  int VisitCount() const;
};

// "1A".."2D" for the seed's positions (theta 0 / 90 deg, phi 0/90/180/270 deg), else
// "t45p135" ("tm45p0" for theta = -45 deg): one label per angle pair.
std::string PositionLabel(int xi, int z);
// The grid position (xi, z) as a stop of the drives: its label, theta = 45 xi, phi = 45 z deg.
StandStop GridStop(int xi, int z);

TestPlan ToTestPlan(const Design& d, const StandSpace& space, const VisitRules& rules,
                    const std::string& name);

// The stand time of `d` as the sequencer runs ToTestPlan(d): PlanStandTime.
StandTimeSplit StandTime(const Design& d, const StandSpace& space, const VisitRules& rules,
                         const StandTiming& timing);

}  // namespace dtg::plan_opt

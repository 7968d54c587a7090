// Test plan `dtg-test-plan/1` (YAML, hand-written): which stand positions to visit, grouped into
// gyro starts, with dwell and sampling. See data/plans/eight-position.yaml for the seed's plan and
// docs/formats.md for every key.
//
// A start is one turn-on of the gyro. The GVK-6 must be switched off before any rotation about
// the frame axis xi (docs/physics.md section 13), so all positions of one start share theta: the
// reader refuses a plan that would turn the frame with the gyro running.
#pragma once

#include <string>
#include <vector>

#include "dtg/kinematic_stand.h"
#include "dtg/request_checks.h"
#include "dtg/stand_visit.h"

namespace dtg {

// Physical limits of a plan (docs/formats.md, test plan), which the reader and every request that
// makes plans (plan search's visit rules) check: a stand samples at most at 100 kHz and dwells
// at most ~11 days at one position; below 0.01 s (or one sample) a position measures nothing.
inline constexpr Range kPlanSampleRateRange_hz{0.01, 1e5};
inline constexpr Range kPlanDwellRange_s{0.01, 1e6};
inline constexpr Range kPlanSettleRange_s{0.0, 1e6};
inline constexpr Range kPlanAngleRange_deg{-360.0, 360.0};  // theta, phi and base azimuths

struct PlannedPosition {
  std::string label;  // stand position label, e.g. "1A"
  double theta_deg = 0.0;
  double phi_deg = 0.0;
  double dwell_s = 60.0;   // sampling time at the position
  double settle_s = 30.0;  // wait after the loop is closed before sampling
};

struct PlannedStart {
  std::string id;  // unique start id, used as the measurement file's `start`
  double base_azimuth_deg = 0.0;
  std::vector<PlannedPosition> positions;
};

struct TestPlan {
  std::string name;
  double sample_rate_hz = 100.0;
  std::vector<PlannedStart> starts;  // expanded over base azimuths and repeats, in order
  // `order: as-written`: a stand runs the starts and positions in this order (else the sequencer
  // orders them to save travel, dtg/execution_plan.h).
  bool keep_order = false;
  int PositionCount() const;
  // Total dwell + settle over the plan, s (transitions and spin-ups are the sequencer's).
  double MeasuringTime_s() const;
};

// A planned position of a start as the stand visits it.
StandVisit VisitOf(const PlannedStart& start, const PlannedPosition& position);
// Every visit of the plan, in the plan's order.
std::vector<StandVisit> VisitsOf(const TestPlan& plan);

// Rejects with file:line:column: bad YAML, unknown keys, missing keys, non-numbers, angles
// outside [-360, 360] deg, non-positive dwell or rate, duplicate start ids, one label with two
// different angle pairs, theta changing inside a start.
TestPlan ReadTestPlanYaml(const std::string& path);
// Each position label of the plan once, with its set angles.
std::vector<StandStop> StandStopsOf(const TestPlan& plan);
TestPlan ParseTestPlanYaml(const std::string& text, const std::string& source);

}  // namespace dtg

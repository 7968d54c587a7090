// One visit of the stand in a test plan: which start (turn-on) it belongs to, the position's
// label and angles, the base azimuth, and how long the stand settles and dwells there. The one
// value type that plans, the sequencer's execution plan, the simulators and the estimators pass
// around instead of copying the fields one by one (a measurements row's: measurement_visit.h).
#pragma once

#include <string>

namespace dtg {

struct StandVisit {
  std::string start_id;
  std::string label;
  double theta_deg = 0.0, phi_deg = 0.0, base_azimuth_deg = 0.0;
  double dwell_s = 0.0, settle_s = 0.0;
};

}  // namespace dtg

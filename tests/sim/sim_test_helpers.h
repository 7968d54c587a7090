// Helpers of the simulator tests: the shipped plan and gyro, and solving a simulation back with
// the seed's analytic solution (an estimator written independently of the simulator).
#pragma once

#include <map>
#include <string>

#include "dtg/calibration.h"
#include "dtg/estimators/seed/eight_position.h"
#include "dtg/estimators/seed/seed_solvers.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/site.h"

namespace dtg::sim::test {

inline TestPlan ShippedEightPositionPlan() {
  return ReadTestPlanYaml(std::string(DTG_SOURCE_DIR) + "/data/plans/eight-position.yaml");
}

inline GyroDescription ShippedTable2Gyro() {
  return ReadGyroDescriptionYaml(std::string(DTG_SOURCE_DIR) + "/data/gyros/table2.yaml");
}

// The Table 2 gyro with every random effect off.
inline GyroDescription NoiseFree(GyroDescription g) {
  g.noise = GyroNoise{};
  g.noise.lock_repeatability_arcsec = 0.0;
  return g;
}

inline CalibrationResult SolveAnalytic(const StaticSimulation& s, const StandPassport& passport,
                                       const Site& site) {
  return AnalyticCalibration(
      {BuildEightPositionProblem(s.measurements, s.truth.gyro.id, passport, site)});
}

// The true value of each contract parameter name of a calibration result.
inline std::map<std::string, double> TrueParameters(const GyroParameters& p) {
  return {{"Kx", p.scale_deg_h_mA[kKx]},     {"Ky", p.scale_deg_h_mA[kKy]},
          {"Kxy", p.scale_deg_h_mA[kKxy]},   {"Kyx", p.scale_deg_h_mA[kKyx]},
          {"wgx", p.gdrift_deg_h_g[kWgx]},   {"wgy", p.gdrift_deg_h_g[kWgy]},
          {"wkvx", p.gdrift_deg_h_g[kWkvx]}, {"wkvy", p.gdrift_deg_h_g[kWkvy]}};
}

}  // namespace dtg::sim::test

#include "dtg/estimators/calibrate.h"

#include <vector>

#include "dtg/error.h"
#include "dtg/estimators/noise_terms.h"
#include "dtg/estimators/seed/eight_position.h"

namespace dtg {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kAnalytic:
      return "analytic";
    case Method::kIterative:
      return "iterative";
    case Method::kJoint:
      return "joint";
  }
  return "analytic";
}

std::optional<Method> MethodFromName(std::string_view name) {
  for (Method m : {Method::kAnalytic, Method::kIterative, Method::kJoint})
    if (name == MethodName(m)) return m;
  return std::nullopt;
}

namespace {

CalibrationResult CalibrateOnce(const MeasurementSet& set, const StandPassport& passport,
                                const Site& site, const CalibrationOptions& options) {
  if (options.method == Method::kJoint) {
    std::string why;
    if (!options.joint.Validate(&why)) ThrowBadInput("cli.joint", "--method joint: " + why);
    return JointCalibration(set, passport, site, options.joint);
  }
  // The seed's methods: one 8-position problem per gyro of the set.
  std::vector<EightPositionProblem> problems;
  for (const std::string& gyro : GyroIds(set)) {
    problems.push_back(BuildEightPositionProblem(set, gyro, passport, site));
    if (!options.seed_sigmas) problems.back().has_sigmas = false;
  }
  return options.method == Method::kAnalytic ? AnalyticCalibration(problems)
                                             : IterativeCalibration(problems, options.iterative);
}

// The rows for the first fit when the lock term is still to come: a component whose samples did
// not scatter (sigma_J = 0, allowed only with a lock column) gets the smallest positive sigma of
// the set (1 mA when there is none), so that the weights stay finite; the passes after it use
// sigma_eff, positive by the lock term.
MeasurementSet FirstPassRows(const MeasurementSet& set) {
  double floor_mA = 0.0;
  for (const MeasurementRow& r : set.rows)
    for (int k = 0; k < 2; ++k)
      if (r.sigma_J_mA && (*r.sigma_J_mA)(k) > 0.0 &&
          (floor_mA == 0.0 || (*r.sigma_J_mA)(k) < floor_mA))
        floor_mA = (*r.sigma_J_mA)(k);
  if (floor_mA == 0.0) floor_mA = 1.0;
  MeasurementSet out = set;
  for (MeasurementRow& r : out.rows)
    if (r.sigma_J_mA)
      for (int k = 0; k < 2; ++k)
        if (!((*r.sigma_J_mA)(k) > 0.0)) (*r.sigma_J_mA)(k) = floor_mA;
  return out;
}

}  // namespace

CalibrationResult Calibrate(const MeasurementSet& set, const StandPassport& passport,
                            const Site& site, const CalibrationOptions& options) {
  if (!HasLockTerm(set)) return CalibrateOnce(set, passport, site, options);
  CalibrationResult result = CalibrateOnce(FirstPassRows(set), passport, site, options);
  for (int pass = 0; pass < options.noise_term_passes; ++pass) {
    std::map<std::string, GyroParameters> gyros;
    for (const GyroCalibration& g : result.gyros) gyros[g.id] = g.Values();
    const MeasurementSet effective =
        WithLockTerm(set, gyros, AnglesOfResult(result, passport), site);
    result = CalibrateOnce(effective, passport, site, options);
  }
  return result;
}

}  // namespace dtg

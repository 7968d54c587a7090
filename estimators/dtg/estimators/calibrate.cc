#include "dtg/estimators/calibrate.h"

#include <vector>

#include "dtg/error.h"
#include "dtg/estimators/seed/eight_position.h"

namespace dtg {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kAnalytic: return "analytic";
    case Method::kIterative: return "iterative";
    case Method::kJoint: return "joint";
  }
  return "analytic";
}

std::optional<Method> MethodFromName(std::string_view name) {
  for (Method m : {Method::kAnalytic, Method::kIterative, Method::kJoint})
    if (name == MethodName(m)) return m;
  return std::nullopt;
}

CalibrationResult Calibrate(const MeasurementSet& set, const StandPassport& passport,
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

}  // namespace dtg

// Calibration result `dtg-calibration/1` (docs/formats.md), the common output of every estimator.
#pragma once

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dtg/dtg_model.h"

namespace dtg {

struct Estimate {
  double value = 0.0;
  std::optional<double> sigma;  // 1-sigma standard uncertainty; nullopt: the method gives none
  bool fitted = true;           // false: held at `value`, not estimated
};

// The unit of a gyro or start-drift parameter named as in dtg/parameters.h.
const char* UnitOfParameter(const std::string& name);

struct GyroCalibration {
  std::string id = "gyro";
  std::map<std::string, Estimate> parameters;                  // names of kGyroParameterTable
  std::map<std::string, std::array<Estimate, 2>> drift_deg_h;  // start -> (w0x, w0y)

  // Point values as the model's blocks.
  GyroParameters Values() const;
  void SetValues(const GyroParameters& p);  // sets values, keeps sigmas untouched
};

// One direction of parameter space that the data do not determine.
struct UnobservableDirection {
  std::vector<std::string> parameters;   // names it mixes, e.g. "alpha[1A]", "w0y[s1]"
  std::vector<double> weights;           // components of the (scaled) null vector
  double relative_singular_value = 0.0;  // sigma_i / sigma_max of the scaled Jacobian
};

struct CalibrationResult {
  std::string method;  // analytic, iterative, joint
  std::vector<GyroCalibration> gyros;
  // Estimated angles (deg) per position; absent when the angles were held.
  std::optional<std::map<std::string, std::array<Estimate, 3>>> passport_deg;
  double residual_rms_deg_h = 0.0;
  int dof = 0;
  std::optional<double> chi2;  // only with known sigmas
  int rank = 0;
  int parameter_count = 0;
  std::vector<UnobservableDirection> unobservable;
  nlohmann::ordered_json method_details = nlohmann::ordered_json::object();  // e.g. iterations
  nlohmann::ordered_json site = nlohmann::ordered_json::object();
};

nlohmann::ordered_json ToJson(const CalibrationResult& r);
void WriteCalibrationJson(const std::string& path, const CalibrationResult& r);
// The human-readable table for standard output.
std::string FormatCalibrationTable(const CalibrationResult& r);

}  // namespace dtg

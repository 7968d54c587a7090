// Study file `dtg-study/1` (YAML): what varies, over what grid, how many trials, which methods.
// See docs/studies.md for every key and data/studies/ for the shipped studies.
//
//   format: dtg-study/1
//   name: misalignment
//   seed: 1                     # study seed: every trial's stream is derived from (seed, index)
//   trials: 500                 # per grid point
//   plan: ../plans/eight-position.yaml   # relative to the study file
//   gyro: ../gyros/table2.yaml           # simulator gyro description (dtg-gyro/1)
//   latitude_deg: 55.75
//   height_m: 150
//   methods: [analytic-ideal, analytic-passport, iterative, joint]
//   misalignment_pattern: random        # or worst: the +-m sign pattern of largest rho(T)
//   vary:                                # grid axes (Cartesian product), any of kAxisNames
//     misalignment_deg: [0, 2, 4, 6, 8, 10]
//   plot: {x: misalignment_deg, parameters: [Kx, Ky, wgx, wgy], metric: rms}
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"

namespace dtg::study {

// The axes a study may vary, with units in the names:
//   misalignment_deg           true orientation error: every angle of every position uniform in
//                              [-m, m] (pattern random) or +-m by the worst sign pattern
//   passport_error_deg         1-sigma error of the passport given to the estimators, per angle
//   base_azimuth_error_deg     the base is turned by this much more than the plan says
//   latitude_error_deg         the estimators are told a latitude off by this much
//   noise_current_sigma_mA     white noise per current sample
//   adc_bits                   ADC resolution (0: ideal)
//   turn_on_spread_deg_h       1-sigma of w0 per start
//   drift_random_walk_deg_h_per_rth
//   lock_repeatability_arcsec
//   dwell_s                    sampling time per position
//   repeats                    how many times the whole plan is run (more starts)
//   base_azimuth_deg           the base is turned by this much, and the file says so (the
//                              seed's Table 3-5 experiment: equivalent to correcting with the
//                              Table 3 passport)
extern const std::vector<std::string> kAxisNames;

enum class Method { kAnalyticIdeal, kAnalyticPassport, kIterative, kJoint, kJointPassport };
const char* MethodName(Method m);

struct GridPoint {
  std::map<std::string, double> values;  // axis -> value
};

struct StudySpec {
  std::string source;  // file path, for messages
  std::string text;    // the file's bytes: its hash identifies the study across shards
  std::string name;
  std::uint64_t seed = 1;
  int trials_per_point = 100;
  std::string plan_path, gyro_path;
  TestPlan plan;
  sim::GyroDescription gyro;
  double latitude_deg = 55.75, height_m = 0.0;
  std::vector<Method> methods;
  bool worst_pattern = false;
  std::vector<std::string> axes;                 // in file order
  std::vector<std::vector<double>> axis_values;  // per axis
  std::string plot_x;
  std::vector<std::string> plot_parameters = {"Kx", "Ky", "wgx", "wgy"};
  // Parameter metrics: rms, scatter, bias, mean_sigma, z2 (one panel per parameter and metric);
  // method metrics: failure_rate, convergence_rate, predicted_convergence_rate (rho(T) < 1),
  // mean_iterations, mean_spectral_radius (one panel each).
  std::vector<std::string> plot_metrics = {"rms"};
  bool plot_log_x = false;
  // Horizontal reference lines per parameter (e.g. the seed's Table 2 standard deviations).
  std::string reference_title;
  std::map<std::string, double> reference;

  // Grid points in lexicographic order (last axis fastest).
  std::vector<GridPoint> Grid() const;
  long TotalTrials() const;
};

// Rejects with file:line:column: bad YAML, unknown keys or axes or methods, empty grids, values
// out of range; reads the plan and gyro files relative to the study file.
StudySpec ReadStudySpec(const std::string& path);
// The same for the file's text; `path` names it in messages and anchors the relative paths.
StudySpec ParseStudySpec(const std::string& text, const std::string& path);

}  // namespace dtg::study

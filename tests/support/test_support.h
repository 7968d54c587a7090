// Helpers shared by the tests: run the built dtgcal as a user would, scratch directories, and
// noise-free synthetic measurements generated from known truth.
#pragma once

#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dtg/calibration.h"
#include "dtg/dtg_model.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/site.h"

namespace dtg::test {

// A budget line by its name in the result file ("noise", "lock", "drift", "stand",
// "measurement"); fails the test (throws) when the line is absent.
inline double BudgetLine(const UncertaintyBudget& b, const std::string& line) {
  const PackedOptional<double>* v = line == "noise"         ? &b.noise
                                    : line == "lock"        ? &b.lock
                                    : line == "drift"       ? &b.drift
                                    : line == "stand"       ? &b.stand
                                    : line == "measurement" ? &b.measurement
                                                            : nullptr;
  if (!v || !*v) throw std::out_of_range("no budget line '" + line + "'");
  return **v;
}

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs build/dtgcal with `args` (no shell: each element is one argument); captures both streams.
CommandResult RunDtgcal(const std::vector<std::string>& args, const std::string& stdin_text = "");

// A fresh empty directory under the system temp dir, removed by the destructor.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }
  void Write(const std::string& name, const std::string& contents) const;
  std::vector<std::string> Files() const;  // names in the directory, sorted

 private:
  std::string path_;
};

std::string ReadFile(const std::string& path);
bool FileExists(const std::string& path);

// The seed's Table 2 gyro (one start, means), wh = 0.
GyroParameters Table2Gyro();

// One position of a synthetic plan.
struct SyntheticPosition {
  std::string label, start;
  double theta_deg, phi_deg, base_azimuth_deg = 0.0;
};
// The seed's plan: 1A..1D (theta 0) in start s1, 2A..2D (theta 90) in start s2, phi 0/90/180/270.
std::vector<SyntheticPosition> EightPositionPlan(double base_azimuth_deg = 0.0,
                                                 const std::string& start_suffix = "");

// The seed's plan as a TestPlan (what the sequencer runs): starts s1 (theta 0) and s2 (theta 90),
// positions 1A..2D at phi 0/90/180/270, with the given sampling and times.
TestPlan EightPositionTestPlan(double sample_rate_hz, double dwell_s, double settle_s,
                               const std::string& name = "eight");

// Exact steady-state currents of `gyro` at every position (PredictCurrents_mA), with the given
// passport angles and per-start drifts w0 (deg/h, keyed by start id).
MeasurementSet SyntheticMeasurements(const std::vector<SyntheticPosition>& plan,
                                     const GyroParameters& gyro,
                                     const std::map<std::string, Eigen::Vector2d>& w0_deg_h,
                                     const StandPassport& passport, const Site& site,
                                     const std::string& gyro_id = "gyro");

// A random gyro near the Table 2 one (scale 60..90 deg/h/mA, couplings +-3, drifts +-3).
GyroParameters RandomGyro(std::mt19937_64& rng);
// Random angles uniform in [-max, max] deg on every angle of every label in `plan`.
StandPassport RandomPassport(const std::vector<SyntheticPosition>& plan, double max_deg,
                             std::mt19937_64& rng);

}  // namespace dtg::test

// The calibration of seed eq. 2 as a linear least-squares problem in rate space: with the stand's
// angles held (the passport), K J + w0 + Wn n + wh nz n = w_case is linear in K, Wn, wh and the
// per-start w0. Unweighted, one gyro at a time. It is the joint fit's starting point; it is not
// a calibration result (no sigmas).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dtg/dtg_model.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/site.h"

namespace dtg {

struct RateSpaceFit {
  std::string gyro;
  GyroParameters parameters;              // wh = 0 unless fitted
  std::vector<std::string> starts;        // in order of first appearance in the rows
  std::vector<Eigen::Vector2d> w0_deg_h;  // per start
  int rank = 0;                           // of the centred rate-space matrix
  int unknowns = 0;                       // 8, or 9 with wh
  bool Determined() const { return rank == unknowns; }
  // K is far from singular relative to its size (|det K| > 1e-12 (|Kx| + |Ky|)^2): J = K^-1 ...
  // is then meaningful.
  bool ScaleInvertible() const;
};

// One fit per gyro id, in order of first appearance.
std::vector<RateSpaceFit> FitRateSpace(const MeasurementSet& set, const StandPassport& passport,
                                       const Site& site, bool fit_wh);

}  // namespace dtg

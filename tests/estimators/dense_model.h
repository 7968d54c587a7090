// Dense references for the numerical rooms' unit tests: one row of the model of seed eq. 2
// differentiated by Ceres Jets on the templates of dtg/dtg_model.h (not the closed-form Jacobians
// of dtg/current_model.h that the rooms use), and the calibration result a test states by hand.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>

#include "dtg/calibration.h"
#include "dtg/dtg_model.h"
#include "dtg/measurements.h"
#include "dtg/rotations.h"
#include "dtg/units.h"

namespace dtg::test {

// The local columns of one row: [scale 4 | gdrift 4 | wh | w0 2 | angles 3].
enum LocalColumn { kLocScale = 0, kLocGDrift = 4, kLocWh = 8, kLocW0 = 9, kLocAngles = 11 };
constexpr int kLocalColumns = 14;

struct LinearisedRow {
  Eigen::Vector2d J_mA;                        // predicted currents
  Eigen::Matrix<double, 2, kLocalColumns> dJ;  // their derivatives, mA per unit (angles: rad)
};

inline LinearisedRow LineariseRow(const MeasurementRow& row, const GyroParameters& p,
                                  const Eigen::Vector2d& w0_deg_h,
                                  const std::array<double, 3>& angles_rad,
                                  const Eigen::Vector3d& w_g_deg_h) {
  using Jet = ceres::Jet<double, kLocalColumns>;
  Jet x[kLocalColumns];
  for (int k = 0; k < kScaleSize; ++k) x[kLocScale + k] = Jet(p.scale_deg_h_mA[k], kLocScale + k);
  for (int k = 0; k < kGDriftSize; ++k)
    x[kLocGDrift + k] = Jet(p.gdrift_deg_h_g[k], kLocGDrift + k);
  x[kLocWh] = Jet(p.wh_deg_h_g2, kLocWh);
  for (int k = 0; k < 2; ++k) x[kLocW0 + k] = Jet(w0_deg_h(k), kLocW0 + k);
  for (int k = 0; k < 3; ++k) x[kLocAngles + k] = Jet(angles_rad[k], kLocAngles + k);
  const Mat3<Jet> At = CaseFromGeo(Jet(row.theta_deg * kDegToRad), Jet(row.phi_deg * kDegToRad),
                                   Jet(row.base_azimuth_deg * kDegToRad), x[kLocAngles],
                                   x[kLocAngles + 1], x[kLocAngles + 2]);
  const CaseInputs<Jet> in = CaseInputsOf<Jet>(At, w_g_deg_h);
  const Eigen::Matrix<Jet, 2, 1> J =
      PredictCurrents_mA(x + kLocScale, x + kLocGDrift, x[kLocWh], x + kLocW0, in);
  LinearisedRow out;
  for (int a = 0; a < 2; ++a) {
    out.J_mA(a) = J(a).a;
    out.dJ.row(a) = J(a).v.transpose();
  }
  return out;
}

// Local column of a gyro parameter of the table (its block and index).
inline int LocalColumnOf(const ParameterInfo& info) {
  if (info.block == Block::kScale) return kLocScale + info.index;
  if (info.block == Block::kGDrift) return kLocGDrift + info.index;
  return kLocWh;
}

// A result as a fit would state it: every table parameter at `p`, fitted except wh unless
// `fit_wh`, sigmas absent; the starts' drifts.
inline GyroCalibration StatedGyro(const std::string& id, const GyroParameters& p, bool fit_wh,
                                  const std::map<std::string, Eigen::Vector2d>& w0_deg_h) {
  GyroCalibration g;
  g.id = id;
  for (const ParameterInfo& info : kGyroParameterTable) {
    Estimate e;
    e.value = p.Value(info);
    e.fitted = info.block != Block::kAniso || fit_wh;
    g.parameters[info.name] = e;
  }
  for (const auto& [start, w0] : w0_deg_h)
    for (int k = 0; k < 2; ++k) g.drift_deg_h[start][k].value = w0(k);
  return g;
}

}  // namespace dtg::test

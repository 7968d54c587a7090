#include "dtg/estimators/joint_linear_map.h"

#include <Eigen/Cholesky>
#include <map>
#include <string>
#include <utility>

#include "dtg/current_model.h"
#include "dtg/estimators/fitted_outputs.h"
#include "dtg/rotations.h"
#include "dtg/units.h"

namespace dtg {

std::optional<Eigen::MatrixXd> JointLinearMap(const MeasurementSet& set,
                                              const CalibrationResult& result,
                                              const StandPassport& held, const Site& site,
                                              const Eigen::MatrixXd& C_rows) {
  // Columns: per gyro its fitted parameters (table order), then each start's w0x, w0y; the order
  // of FittedOutputs.
  std::map<std::pair<std::string, std::string>, int> param_col, w0_col;
  std::map<std::string, const GyroCalibration*> gyros;
  int n_par = 0;
  for (const GyroCalibration& g : result.gyros) {
    gyros[g.id] = &g;
    for (const ParameterInfo& info : kGyroParameterTable) {
      const Estimate* e = g.parameters.Find(info);
      if (e && e->fitted) param_col[{g.id, info.name}] = n_par++;
    }
    for (const auto& [start, w0] : g.drift_deg_h) {
      w0_col[{g.id, start}] = n_par;
      n_par += kStartDriftSize;
    }
  }
  const int n_in = 2 * static_cast<int>(set.rows.size());
  if (C_rows.rows() != n_in || n_par == 0) return std::nullopt;
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n_in, n_par);
  for (size_t i = 0; i < set.rows.size(); ++i) {
    const MeasurementRow& r = set.rows[i];
    const auto g = gyros.find(r.gyro);
    const auto w = w0_col.find({r.gyro, r.start});
    if (g == gyros.end() || w == w0_col.end()) return std::nullopt;
    const GyroParameters p = g->second->Values();
    const auto& w0e = g->second->drift_deg_h.at(r.start);
    const double w0[2] = {w0e[0].value, w0e[1].value};
    const std::array<double, 3> angles = held.AnglesRad(r.position);
    const NominalRow nominal =
        NominalRowOf(SetPosition(r.theta_deg * kDegToRad, r.phi_deg * kDegToRad) *
                         R3(r.base_azimuth_deg * kDegToRad),
                     w_g);
    CurrentJacobians H;
    PredictCurrentsWithJacobians_mA(p.scale_deg_h_mA.data(), p.gdrift_deg_h_g.data(), p.wh_deg_h_g2,
                                    w0, angles.data(), nominal, &H, {1.0, 1.0}, false);
    for (const ParameterInfo& info : kGyroParameterTable) {
      const auto c = param_col.find({r.gyro, info.name});
      if (c == param_col.end()) continue;
      if (info.block == Block::kScale)
        G.block<2, 1>(2 * i, c->second) = H.scale.col(info.index);
      else if (info.block == Block::kGDrift)
        G.block<2, 1>(2 * i, c->second) = H.gdrift.col(info.index);
      else
        G.block<2, 1>(2 * i, c->second) = H.wh;
    }
    G.block<2, kStartDriftSize>(2 * i, w->second) = H.w0;
  }
  const Eigen::LDLT<Eigen::MatrixXd> C(C_rows);
  if (C.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd WG = C.solve(G);  // W G, n_in x n_par
  const Eigen::LDLT<Eigen::MatrixXd> N(G.transpose() * WG);
  if (N.info() != Eigen::Success || !(N.vectorD().minCoeff() > 0.0)) return std::nullopt;
  return N.solve(WG.transpose());  // (G^T W G)^-1 G^T W
}

}  // namespace dtg

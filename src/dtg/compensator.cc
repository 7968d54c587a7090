#include "dtg/compensator.h"

#include <cmath>
#include <utility>

#include "dtg/dtg_model.h"
#include "dtg/error.h"
#include "dtg/rotations.h"

namespace dtg {

const char* ParameterCovarianceSourceName(ParameterCovarianceSource s) {
  switch (s) {
    case ParameterCovarianceSource::kFull:
      return "full";
    case ParameterCovarianceSource::kDiagonal:
      return "diagonal (the result's sigmas; it records no correlations)";
    default:
      return "none (the result has no sigmas)";
  }
}

Eigen::Vector3d SpecificForceAtPosition_g(double theta_rad, double phi_rad,
                                          const std::array<double, 3>& angles_rad) {
  // psi = 0: R3(psi) keeps the vertical, so n does not depend on the base azimuth.
  return CaseFromGeo(theta_rad, phi_rad, 0.0, angles_rad[0], angles_rad[1], angles_rad[2]).col(2);
}

namespace {

const GyroCalibration& PickGyro(const CalibrationResult& r, const std::string& source,
                                const std::string& gyro_id) {
  std::string ids;
  for (const GyroCalibration& g : r.gyros) {
    ids += (ids.empty() ? "" : ", ") + g.id;
    if (!gyro_id.empty() && g.id == gyro_id) return g;
  }
  if (r.gyros.size() == 1 && gyro_id.empty()) return r.gyros.front();
  if (r.gyros.empty()) ThrowBadInput("calibration.gyro", source + ": the result holds no gyro");
  ThrowBadField("calibration.gyro",
                source + ": the result holds " +
                    (r.gyros.size() == 1 ? "gyro " + ids : "several gyros (" + ids + ")") +
                    (gyro_id.empty() ? "; name one with " + RequestField("gyro")
                                     : " and none is '" + gyro_id + "'"),
                {"gyro", gyro_id, ids, "", {{"gyro", ""}}});
}

// The model of dtg/dtg_model.h with no Earth rate: K J + w0 + Wn n + wh nz n.
Eigen::Vector2d ModelRate(const Eigen::Matrix2d& K, const Eigen::Matrix2d& Wn, double wh,
                          const Eigen::Vector2d& w0, const Eigen::Vector2d& J_mA,
                          const Eigen::Vector3d& n_c_g) {
  CaseInputs<double> in;
  in.w_c_deg_h.setZero();
  in.n_c_g = n_c_g;
  return RateResidual_deg_h(K, Wn, wh, w0, in, J_mA);
}

}  // namespace

Compensator::Compensator(const CalibrationResult& result, const std::string& source,
                         const std::string& gyro_id)
    : gyro_(PickGyro(result, source, gyro_id)), source_(source) {
  for (const ParameterInfo& info : kGyroParameterTable)
    if (info.block == Block::kScale && !gyro_.parameters.Find(info))
      ThrowBadInput("calibration.parameter",
                    source + ": gyro " + gyro_.id + ": parameter " + info.name + " is missing");
  values_ = gyro_.Values();
  K_ = values_.K();
  Wn_ = values_.Wn();
  if (!(std::abs(K_.determinant()) > 0))
    ThrowBadInput("calibration.parameter",
                  source + ": gyro " + gyro_.id + ": the scale-factor matrix K is singular");
  if (gyro_.drift_deg_h.empty())
    ThrowBadInput("calibration.parameter",
                  source + ": gyro " + gyro_.id + ": the result has no turn-on drift w0");
  for (const auto& [start, w0] : gyro_.drift_deg_h) {
    starts_.push_back(start);
    w0_.emplace_back(w0[kW0x].value, w0[kW0y].value);
  }
  if (w0_.size() >= 2) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& w : w0_) mean += w;
    mean /= static_cast<double>(w0_.size());
    Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
    for (const Eigen::Vector2d& w : w0_) s += (w - mean) * (w - mean).transpose();
    scatter_ = s / static_cast<double>(w0_.size() - 1);
  }

  auto start_index = [&](const std::string& start) -> int {
    for (std::size_t i = 0; i < starts_.size(); ++i)
      if (starts_[i] == start) return static_cast<int>(i);
    ThrowBadInput("calibration.parameter", source + ": gyro " + gyro_.id +
                                               ": the covariance names start '" + start +
                                               "', which has no drift");
  };
  auto column_of = [&](const std::string& label) {
    Column c;
    const std::size_t open = label.find('[');
    const std::string name = label.substr(0, open);
    if (const ParameterInfo* p = FindGyroParameter(name); p && open == std::string::npos) {
      GyroParameters unit;
      unit.Value(*p) = 1.0;
      c.K = unit.K();
      c.Wn = unit.Wn();
      c.wh = unit.wh_deg_h_g2;
      return c;
    }
    for (const ParameterInfo& info : kStartDriftTable)
      if (name == info.name && open != std::string::npos && label.back() == ']') {
        c.is_drift = true;
        c.axis = info.index;
        c.start_index = start_index(label.substr(open + 1, label.size() - open - 2));
        return c;
      }
    ThrowBadInput("calibration.parameter", source + ": gyro " + gyro_.id +
                                               ": the covariance names '" + label +
                                               "', which is no parameter of the model");
  };

  if (gyro_.covariance.size() > 0) {
    labels_ = gyro_.covariance_labels;
    covariance_ = gyro_.covariance;
    covariance_source_ = ParameterCovarianceSource::kFull;
  } else {
    // No covariance: the sigmas on the diagonal, when every fitted parameter has one.
    std::vector<double> sigmas;
    bool all = true;
    for (const ParameterEstimates::ConstEntry& e : std::as_const(gyro_.parameters).Entries()) {
      if (!e.estimate.fitted) continue;
      all = all && e.estimate.sigma.has_value();
      labels_.push_back(e.info.name);
      sigmas.push_back(e.estimate.sigma.value_or(0.0));
    }
    for (const auto& [start, w0] : gyro_.drift_deg_h)
      for (const ParameterInfo& info : kStartDriftTable) {
        all = all && w0[info.index].sigma.has_value();
        labels_.push_back(std::string(info.name) + "[" + start + "]");
        sigmas.push_back(w0[info.index].sigma.value_or(0.0));
      }
    if (all) {
      covariance_ =
          Eigen::MatrixXd::Zero(static_cast<int>(sigmas.size()), static_cast<int>(sigmas.size()));
      for (std::size_t i = 0; i < sigmas.size(); ++i)
        covariance_(static_cast<int>(i), static_cast<int>(i)) = sigmas[i] * sigmas[i];
      covariance_source_ = ParameterCovarianceSource::kDiagonal;
    } else {
      labels_.clear();
    }
  }
  for (const std::string& label : labels_) columns_.push_back(column_of(label));
}

Compensator::DriftChoice Compensator::StartDrift(const std::string& start) const {
  DriftChoice d;
  d.start = start;
  d.start_weight.assign(starts_.size(), 0.0);
  std::string names;
  for (std::size_t i = 0; i < starts_.size(); ++i) {
    names += (names.empty() ? "" : ", ") + starts_[i];
    if (starts_[i] == start) {
      d.start_weight[i] = 1.0;
      return d;
    }
  }
  ThrowBadField("apply.start",
                source_ + ": start '" + start + "' is not one of the result's starts (" + names +
                    "): its turn-on drift w0 is unknown; a new turn-on is compensated with the "
                    "turn-on mean, " +
                    RequestField("w0", "mean"),
                {"w0", "start", "start, mean", "", {{"w0", "mean"}}});
}

Compensator::DriftChoice Compensator::MeanDrift() const {
  DriftChoice d;
  d.start_weight.assign(starts_.size(), 1.0 / static_cast<double>(starts_.size()));
  return d;
}

Eigen::Vector2d Compensator::W0_deg_h(const DriftChoice& drift) const {
  Eigen::Vector2d w0 = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < w0_.size(); ++i) w0 += drift.start_weight[i] * w0_[i];
  return w0;
}

Eigen::MatrixXd Compensator::RateJacobian(const Eigen::Vector2d& J_mA, const Eigen::Vector3d& n_c_g,
                                          const DriftChoice& drift) const {
  Eigen::MatrixXd G(2, static_cast<int>(columns_.size()));
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    const Column& c = columns_[k];
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    if (c.is_drift)
      d(c.axis) = drift.start_weight[static_cast<std::size_t>(c.start_index)];
    else  // linear in each parameter: the model with it at 1 and the rest at 0 is the column
      d = ModelRate(c.K, c.Wn, c.wh, Eigen::Vector2d::Zero(), J_mA, n_c_g);
    G.col(static_cast<int>(k)) = d;
  }
  return G;
}

CompensatedRate Compensator::Rate(const Eigen::Vector2d& J_mA, const Eigen::Vector3d& n_c_g,
                                  const DriftChoice& drift) const {
  CompensatedRate r;
  r.w_deg_h = ModelRate(K_, Wn_, values_.wh_deg_h_g2, W0_deg_h(drift), J_mA, n_c_g);
  if (covariance_source_ == ParameterCovarianceSource::kNone) return r;
  const Eigen::MatrixXd G = RateJacobian(J_mA, n_c_g, drift);
  Eigen::Matrix2d cov = G * covariance_ * G.transpose();
  // A new turn-on: its w0 scatters about the mean as the result's starts did.
  if (drift.start.empty() && scatter_) cov += *scatter_;
  r.cov_deg2_h2 = 0.5 * (cov + cov.transpose());
  return r;
}

}  // namespace dtg

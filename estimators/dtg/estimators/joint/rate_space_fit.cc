#include "dtg/estimators/joint/rate_space_fit.h"

#include <Eigen/QR>
#include <cmath>
#include <map>
#include <unordered_map>

#include "dtg/units.h"

namespace dtg {

namespace {

// The unknowns, block after block: scale, gdrift, wh.
constexpr int kScaleAt = 0, kGDriftAt = kScaleAt + kScaleSize, kWhAt = kGDriftAt + kGDriftSize;
constexpr int kUnknowns = kWhAt + 1;
using Params = Eigen::Matrix<double, kUnknowns, 1>;

// The rate residual r_i = G_i p + w0_s(i) - b_i (seed eq. 2), w0 entering additively. Centring
// G and b per start removes the w0s exactly; p solves the centred rows; each w0 is the mean of
// b - G p over its start's rows. G_i comes from unit steps (exact for a linear function).
RateSpaceFit FitOneGyro(const MeasurementSet& set, const std::vector<int>& rows,
                        const StandPassport& passport, const Site& site, bool fit_wh) {
  RateSpaceFit fit;
  fit.gyro = set.rows[rows.front()].gyro;
  fit.unknowns = fit_wh ? kUnknowns : kUnknowns - 1;
  std::unordered_map<std::string, int> start_index;
  std::vector<int> start_of_row(rows.size());
  const int m = 2 * static_cast<int>(rows.size());
  Eigen::MatrixXd G(m, kUnknowns);
  Eigen::VectorXd b(m);
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  const double zero_w0[2] = {0.0, 0.0};
  for (size_t i = 0; i < rows.size(); ++i) {
    const MeasurementRow& row = set.rows[rows[i]];
    const auto [it, is_new] =
        start_index.try_emplace(row.start, static_cast<int>(fit.starts.size()));
    if (is_new) fit.starts.push_back(row.start);
    start_of_row[i] = it->second;
    const std::array<double, 3> a = passport.AnglesRad(row.position);
    const Mat3<double> At =
        CaseFromGeo(row.theta_deg * kDegToRad, row.phi_deg * kDegToRad,
                    row.base_azimuth_deg * kDegToRad, a[kAlpha], a[kBeta], a[kGamma]);
    const CaseInputs<double> in = CaseInputsOf<double>(At, w_g);
    auto residual = [&](const Params& p) {
      return RateResidual_deg_h<double, double>(p.data() + kScaleAt, p.data() + kGDriftAt, p(kWhAt),
                                                zero_w0, in, row.J_mA);
    };
    const Eigen::Vector2d r0 = residual(Params::Zero());
    b.segment<2>(2 * i) = -r0;
    for (int k = 0; k < kUnknowns; ++k) G.block<2, 1>(2 * i, k) = residual(Params::Unit(k)) - r0;
  }
  if (!fit_wh) G.col(kWhAt).setZero();
  const int n_start = static_cast<int>(fit.starts.size());
  Eigen::MatrixXd mean_G = Eigen::MatrixXd::Zero(2 * n_start, kUnknowns);
  Eigen::VectorXd mean_b = Eigen::VectorXd::Zero(2 * n_start);
  std::vector<int> count(n_start, 0);
  for (size_t i = 0; i < rows.size(); ++i) {
    const int s = start_of_row[i];
    mean_G.middleRows<2>(2 * s) += G.middleRows<2>(2 * i);
    mean_b.segment<2>(2 * s) += b.segment<2>(2 * i);
    ++count[s];
  }
  for (int s = 0; s < n_start; ++s) {
    mean_G.middleRows<2>(2 * s) /= count[s];
    mean_b.segment<2>(2 * s) /= count[s];
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    G.middleRows<2>(2 * i) -= mean_G.middleRows<2>(2 * start_of_row[i]);
    b.segment<2>(2 * i) -= mean_b.segment<2>(2 * start_of_row[i]);
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(G);
  fit.rank = static_cast<int>(cod.rank());
  const Params p = cod.solve(b);
  for (int k = 0; k < kScaleSize; ++k) fit.parameters.scale_deg_h_mA[k] = p(kScaleAt + k);
  for (int k = 0; k < kGDriftSize; ++k) fit.parameters.gdrift_deg_h_g[k] = p(kGDriftAt + k);
  fit.parameters.wh_deg_h_g2 = fit_wh ? p(kWhAt) : 0.0;
  for (int s = 0; s < n_start; ++s)
    fit.w0_deg_h.push_back(mean_b.segment<2>(2 * s) - mean_G.middleRows<2>(2 * s) * p);
  return fit;
}

}  // namespace

bool RateSpaceFit::ScaleInvertible() const {
  const Eigen::Matrix2d K = parameters.K();
  const double det = K.determinant();
  const double size = std::abs(K(0, 0)) + std::abs(K(1, 1));
  return std::isfinite(det) && std::abs(det) > 1e-12 * size * size;
}

std::vector<RateSpaceFit> FitRateSpace(const MeasurementSet& set, const StandPassport& passport,
                                       const Site& site, bool fit_wh) {
  std::unordered_map<std::string, int> gyro_index;
  std::vector<std::vector<int>> rows_of;
  for (size_t r = 0; r < set.rows.size(); ++r) {
    const auto [it, is_new] =
        gyro_index.try_emplace(set.rows[r].gyro, static_cast<int>(rows_of.size()));
    if (is_new) rows_of.emplace_back();
    rows_of[it->second].push_back(static_cast<int>(r));
  }
  std::vector<RateSpaceFit> fits;
  for (const std::vector<int>& rows : rows_of)
    fits.push_back(FitOneGyro(set, rows, passport, site, fit_wh));
  return fits;
}

}  // namespace dtg

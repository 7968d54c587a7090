#include "dtg/plan_optimize/information.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "dtg/current_model.h"
#include "dtg/error.h"
#include "dtg/parameters.h"
#include "dtg/passport_priors.h"
#include "dtg/request_checks.h"
#include "dtg/rotations.h"
#include "dtg/sim/row_sigma.h"
#include "dtg/stand_geometry.h"
#include "dtg/text_number.h"
#include "dtg/units.h"

namespace dtg::plan_opt {

namespace {

constexpr int kZ = kZIndexCount;
// A parameter's component in a unit null direction of the scaled information below which it is
// round-off of the eigen-decomposition, not a dependence.
constexpr double kNullWeightFloor = 1e-6;
constexpr int kXiSpan = kXiIndexMax - kXiIndexMin + 1;

int LabelId(int xi, int z) { return (xi - kXiIndexMin) * kZ + z; }

}  // namespace

void InformationOptions::Validate() const {
  CheckNeeds("request.stand_model", "stand_model", stand_model == StandModel::kKinematic,
             {{"estimate_passport", "true"}}, estimate_passport);
  if (level_prior_arcsec) CheckedPriorArcsec(*level_prior_arcsec, "level_prior_arcsec");
  if (sigma_current_mA)
    CheckInRange("request.sigma_current_mA", "sigma_current_mA", *sigma_current_mA,
                 sim::kSigmaCurrentRange_mA, "mA");
}

std::vector<std::string> GyroParameterNames(bool fit_wh) {
  std::vector<std::string> names;
  for (const ParameterInfo& p : kGyroParameterTable)
    if (p.seed || fit_wh) names.push_back(p.name);
  return names;
}

InformationModel::InformationModel(const sim::GyroDescription& gyro, const StandPassport& passport,
                                   const Site& site, const StandSpace& space,
                                   const VisitRules& rules, const InformationOptions& options)
    : gyro_(gyro),
      site_(site),
      space_(space),
      rules_(rules),
      options_(options),
      passport_(passport) {
  if (options.sigma_current_mA) {  // as plan design: then the only noise
    gyro_.noise = sim::GyroNoise{};
    gyro_.noise.noise_current_sigma_mA = *options.sigma_current_mA;
    gyro_.noise.lock_repeatability_arcsec = 0.0;
  }
  names_ = plan_opt::GyroParameterNames(options.fit_wh);
  const int ng = GyroCount();
  const std::size_t n_az = space.azimuths_deg.size();
  candidates_.resize(static_cast<std::size_t>(kXiSpan * kZ) * n_az);
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  const GyroParameters& g = gyro_.parameters;
  for (int xi = kXiIndexMin; xi <= kXiIndexMax; ++xi)
    for (int z = 0; z < kZ; ++z)
      for (std::size_t a = 0; a < n_az; ++a) {
        Candidate& c = candidates_[static_cast<std::size_t>(LabelId(xi, z)) * n_az + a];
        c.theta_rad = 45.0 * xi * kDegToRad;
        c.phi_rad = 45.0 * z * kDegToRad;
        c.psi_rad = space.azimuths_deg[a] * kDegToRad;
        c.passport_rad = passport.AnglesRad(PositionLabel(xi, z));
        const NominalRow row =
            NominalRowOf(SetPosition(c.theta_rad, c.phi_rad) * R3(c.psi_rad), w_g);
        CurrentJacobians H;
        PredictCurrentsWithJacobians_mA(g.scale_deg_h_mA.data(), g.gdrift_deg_h_g.data(),
                                        g.wh_deg_h_g2, gyro_.w0_mean_deg_h.data(),
                                        c.passport_rad.data(), row, &H);
        c.G.resize(2, ng + 2 + 3);
        int col = 0;
        for (const ParameterInfo& p : kGyroParameterTable) {
          if (!(p.seed || options.fit_wh)) continue;
          c.G.col(col++) = p.block == Block::kScale    ? H.scale.col(p.index).eval()
                           : p.block == Block::kGDrift ? H.gdrift.col(p.index).eval()
                                                       : H.wh;
        }
        c.G.block(0, ng, 2, 2) = H.w0;
        c.G.block(0, ng + 2, 2, 3) = H.angles;
      }
  if (options.estimate_passport && options.stand_model == StandModel::kKinematic) {
    // d(angles)/d(minimal set) of every position of the grid, once (kinematic_stand.h).
    std::vector<StandStop> stops;
    for (int xi = kXiIndexMin; xi <= kXiIndexMax; ++xi)
      for (int z = 0; z < kZ; ++z) stops.push_back(GridStop(xi, z));
    kinematic_ = MinimalKinematicSet(stops);
    const Eigen::MatrixXd H = kinematic_.Jacobian(stops);
    label_jacobian_.resize(stops.size());
    for (std::size_t i = 0; i < stops.size(); ++i)
      label_jacobian_[i] = H.middleRows<3>(3 * static_cast<int>(i));
  }
}

const InformationModel::Candidate& InformationModel::CandidateAt(int xi, int z, int azimuth) const {
  return candidates_[static_cast<std::size_t>(LabelId(xi, z)) * space_.azimuths_deg.size() +
                     static_cast<std::size_t>(azimuth)];
}

std::optional<Evaluation> InformationModel::Evaluate(const Design& d, bool with_gain) const {
  std::vector<Visit> visits;
  visits.reserve(static_cast<std::size_t>(d.VisitCount()));
  for (std::size_t s = 0; s < d.starts.size(); ++s)
    for (const DesignVisit& v : d.starts[s].visits)
      visits.push_back({static_cast<int>(s), d.starts[s].xi, v.z, d.starts[s].azimuth,
                        rules_.dwell_unit_s * v.units, rules_.settle_s});
  return EvaluateVisits(visits, static_cast<int>(d.starts.size()), rules_.sample_rate_hz,
                        with_gain);
}

std::vector<InformationModel::Visit> InformationModel::VisitsOf(const TestPlan& plan) const {
  std::vector<Visit> visits;
  for (std::size_t s = 0; s < plan.starts.size(); ++s) {
    const PlannedStart& st = plan.starts[s];
    int azimuth = -1;
    for (std::size_t a = 0; a < space_.azimuths_deg.size(); ++a)
      if (std::abs(space_.azimuths_deg[a] - st.base_azimuth_deg) < 1e-9)
        azimuth = static_cast<int>(a);
    if (azimuth < 0)
      ThrowBadInput("plan.azimuth", "plan '" + plan.name + "': base azimuth " +
                                        FormatDouble(st.base_azimuth_deg) +
                                        " deg is not among the azimuths of the search");
    for (const PlannedPosition& p : st.positions)
      visits.push_back({static_cast<int>(s), XiIndexOfTheta(p.theta_deg), ZIndexOfPhi(p.phi_deg),
                        azimuth, p.dwell_s, p.settle_s});
  }
  return visits;
}

std::optional<Evaluation> InformationModel::EvaluatePlan(const TestPlan& plan,
                                                         bool with_gain) const {
  return EvaluateVisits(VisitsOf(plan), static_cast<int>(plan.starts.size()), plan.sample_rate_hz,
                        with_gain);
}

InformationModel::StandMap InformationModel::StandOf(const std::vector<Visit>& visits,
                                                     int first_column) const {
  StandMap m;
  if (!options_.estimate_passport) return m;
  for (const Visit& v : visits) m.labels.emplace(LabelId(v.xi, v.z), LabelMap{});
  if (options_.stand_model == StandModel::kFree) {
    // The identity: each label its own alpha, beta, gamma, in order of the stand index.
    int col = first_column;
    for (auto& [id, map] : m.labels) {
      const std::string label = PositionLabel(id / kZ + kXiIndexMin, id % kZ);
      for (const ParameterInfo& a : kAngleTable)
        m.names.push_back(std::string(a.name) + "[" + label + "]");
      map.columns = {col, col + 1, col + 2};
      map.A = Eigen::Matrix3d::Identity();
      col += 3;
    }
    return m;
  }
  // Kinematic: the minimal set of the visited stops, a subset (in the same order) of the grid's
  // whole set, whose columns of d(angles)/d(set) do not depend on which other stops are in it.
  std::vector<StandStop> stops;
  for (const auto& [id, map] : m.labels) {
    const int xi = id / kZ + kXiIndexMin, z = id % kZ;
    stops.push_back(GridStop(xi, z));
  }
  const KinematicParameterization set = MinimalKinematicSet(stops);
  std::vector<int> subset;  // columns of the grid's set
  for (const std::string& name : set.names) {
    const auto it = std::find(kinematic_.names.begin(), kinematic_.names.end(), name);
    subset.push_back(static_cast<int>(it - kinematic_.names.begin()));
  }
  m.names = set.names;
  std::vector<int> columns(subset.size());
  for (std::size_t k = 0; k < subset.size(); ++k) columns[k] = first_column + static_cast<int>(k);
  for (auto& [id, map] : m.labels) {
    map.columns = columns;
    map.A = label_jacobian_[static_cast<std::size_t>(id)](Eigen::all, subset);
  }
  return m;
}

std::vector<std::string> InformationModel::StandNames(const std::vector<Visit>& visits) const {
  return StandOf(visits, 0).names;
}

std::vector<InformationModel::VisitColumns> InformationModel::MappedColumns(
    const std::vector<Visit>& visits, int starts) const {
  return MappedColumns(visits, StandOf(visits, GyroCount() + 2 * starts));
}

std::vector<InformationModel::VisitColumns> InformationModel::MappedColumns(
    const std::vector<Visit>& visits, const StandMap& stand) const {
  const int ng = GyroCount();
  std::vector<VisitColumns> out;
  for (const Visit& v : visits) {
    const Candidate& c = CandidateAt(v.xi, v.z, v.azimuth);
    VisitColumns vc;
    const LabelMap* map =
        options_.estimate_passport ? &stand.labels.at(LabelId(v.xi, v.z)) : nullptr;
    const int k = map ? static_cast<int>(map->columns.size()) : 0;
    vc.G.resize(2, ng + 2 + k);
    vc.G.leftCols(ng + 2) = c.G.leftCols(ng + 2);
    for (int i = 0; i < ng; ++i) vc.columns.push_back(i);
    vc.columns.push_back(ng + 2 * v.start);
    vc.columns.push_back(ng + 2 * v.start + 1);
    if (map) {
      vc.G.rightCols(k) = c.G.rightCols(3) * map->A;
      vc.columns.insert(vc.columns.end(), map->columns.begin(), map->columns.end());
    }
    out.push_back(std::move(vc));
  }
  return out;
}

InformationModel::Assembled InformationModel::Assemble(const std::vector<Visit>& visits, int starts,
                                                       double sample_rate_hz, bool with_gain,
                                                       Evaluation* out) const {
  const int ng = GyroCount();
  const int S = starts;
  Assembled a;
  for (const std::string& n : names_) a.names.push_back(n);
  for (int s = 0; s < S; ++s)
    for (const ParameterInfo& w : kStartDriftTable)
      a.names.push_back(std::string(w.name) + "[" + std::to_string(s) + "]");
  a.stand_first = ng + 2 * S;
  const StandMap stand = StandOf(visits, a.stand_first);
  for (const std::string& n : stand.names) a.names.push_back(n);
  const int P = static_cast<int>(a.names.size());
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(P, P);
  const std::vector<VisitColumns> mapped = MappedColumns(visits, stand);
  const int V = static_cast<int>(visits.size());
  out->t_mid_s.reserve(static_cast<std::size_t>(V));
  out->start_of.reserve(static_cast<std::size_t>(V));
  double t_s = 0.0;  // the simulator's time line of a start: settle, then dwell, per position
  for (std::size_t i = 0; i < visits.size(); ++i) {
    const Visit& v = visits[i];
    const int s = v.start;
    if (i == 0 || visits[i - 1].start != s) t_s = 0.0;
    const Candidate& c = CandidateAt(v.xi, v.z, v.azimuth);
    const double dwell_s = v.dwell_s;
    t_s += v.settle_s;
    const long n = std::max(1L, std::lround(dwell_s * sample_rate_hz));
    const Eigen::Vector2d var = sim::RowVarianceOfMean(gyro_, site_, c.theta_rad, c.phi_rad,
                                                       c.psi_rad, c.passport_rad, {n, t_s, dwell_s})
                                    .Total_mA2();
    out->t_mid_s.push_back(t_s + dwell_s / 2.0);
    out->start_of.push_back(s);
    out->dwell_s.push_back(dwell_s);
    t_s += dwell_s;
    const std::vector<int>& idx = mapped[i].columns;
    Eigen::Matrix<double, 2, Eigen::Dynamic> Gw = mapped[i].G;
    Gw.row(0) /= std::sqrt(var(0));
    Gw.row(1) /= std::sqrt(var(1));
    const Eigen::MatrixXd info = Gw.transpose() * Gw;
    const int m = static_cast<int>(idx.size());
    for (int r = 0; r < m; ++r)
      for (int q = 0; q < m; ++q) F(idx[r], idx[q]) += info(r, q);
    if (with_gain) {
      a.whitened.push_back(Gw);
      a.row_scale.push_back(var.cwiseSqrt().cwiseInverse());
      a.cols_of.push_back(idx);
    }
  }
  // Passport priors on each label's angles, A^T diag(1/sigma^2) A, and the gauge's c.
  bool any_gamma_prior = false;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(P);
  for (const auto& [id, map] : stand.labels) {
    const int xi = id / kZ + kXiIndexMin, z = id % kZ;
    const auto it = passport_.positions.find(PositionLabel(xi, z));
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      std::optional<double> sigma_rad;
      if (it != passport_.positions.end()) sigma_rad = it->second.sigma_rad[k];
      if (!sigma_rad && k < 2 && options_.level_prior_arcsec)
        sigma_rad = *options_.level_prior_arcsec * kArcsecToRad;
      if (sigma_rad && *sigma_rad > 0) w(k) = 1.0 / (*sigma_rad * *sigma_rad);
      if (k == 2 && sigma_rad) any_gamma_prior = true;
    }
    const Eigen::MatrixXd prior = map.A.transpose() * w.asDiagonal() * map.A;
    const int m = static_cast<int>(map.columns.size());
    for (int r = 0; r < m; ++r) {
      c(map.columns[r]) += map.A(2, r);
      for (int q = 0; q < m; ++q) F(map.columns[r], map.columns[q]) += prior(r, q);
    }
  }
  // The gauge as an exact constraint c^T x = 0: the parameter j with the largest |c_j| (the last
  // of equals: for the free model the last label's gamma) is -(e^T the others), e = c / c_j.
  // With the others first and x = T x_r, T = [I; -e^T], the information is
  // T^T F T = F_rr - f e^T - e f^T + F_jj e e^T, f = F_rj: formed in O(P^2).
  const bool gauge = options_.estimate_passport && !stand.labels.empty() && !any_gamma_prior;
  if (gauge) {
    int j = a.stand_first;
    for (int k = a.stand_first; k < P; ++k)
      if (std::fabs(c(k)) >= std::fabs(c(j))) j = k;
    a.eliminated = j;
    for (int k = 0; k < P; ++k)
      if (k != j) a.order.push_back(k);
    const int r = P - 1;
    a.e.resize(r);
    Eigen::VectorXd f(r);
    for (int k = 0; k < r; ++k) {
      a.e(k) = c(a.order[k]) / c(j);
      f(k) = F(a.order[k], j);
    }
    const double d = F(j, j);
    Eigen::MatrixXd Fr =
        j == r ? Eigen::MatrixXd(F.topLeftCorner(r, r)) : Eigen::MatrixXd(F(a.order, a.order));
    Fr -= f * a.e.transpose() + a.e * f.transpose();
    Fr += d * a.e * a.e.transpose();
    a.F = std::move(Fr);
  } else {
    for (int k = 0; k < P; ++k) a.order.push_back(k);
    a.F = std::move(F);
  }
  return a;
}

Eigen::MatrixXd InformationModel::Restore(const Assembled& a, const Eigen::MatrixXd& Cr) const {
  // Rows of the full parameters from the reduced ones: x = T x_r.
  const int P = static_cast<int>(a.names.size());
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(P, static_cast<int>(a.order.size()));
  for (std::size_t k = 0; k < a.order.size(); ++k) T(a.order[k], static_cast<int>(k)) = 1.0;
  if (a.eliminated >= 0) T.row(a.eliminated) = -a.e.transpose();
  return T * Cr * T.transpose();
}

std::optional<Evaluation> InformationModel::EvaluateVisits(const std::vector<Visit>& visits,
                                                           int starts, double sample_rate_hz,
                                                           bool with_gain) const {
  const int ng = GyroCount();
  Evaluation out;
  const Assembled a = Assemble(visits, starts, sample_rate_hz, with_gain, &out);
  const Eigen::MatrixXd& F = a.F;
  const int Pr = static_cast<int>(F.rows());
  const int P = static_cast<int>(a.names.size());
  // Jacobi scaling, then a Cholesky factorisation; a tiny pivot is a singular design.
  Eigen::VectorXd D(Pr);
  for (int i = 0; i < Pr; ++i) {
    if (!(F(i, i) > 0)) return std::nullopt;
    D(i) = 1.0 / std::sqrt(F(i, i));
  }
  const Eigen::MatrixXd Fs = D.asDiagonal() * F * D.asDiagonal();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Fs);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd piv = ldlt.vectorD();
  if (!(piv.minCoeff() > 1e-12 * piv.maxCoeff())) return std::nullopt;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(Pr, ng);
  for (int k = 0; k < ng; ++k) E(k, k) = D(k);
  const Eigen::MatrixXd Y = D.asDiagonal() * ldlt.solve(E);  // columns of F^-1 for the gyro
  out.cov = Y.topRows(ng);
  out.cov = (0.5 * (out.cov + out.cov.transpose())).eval();
  if (options_.stand_covariance && options_.estimate_passport) {
    const Eigen::MatrixXd Cr = D.asDiagonal() * ldlt.solve(Eigen::MatrixXd(D.asDiagonal()));
    const Eigen::MatrixXd C = Restore(a, Cr);
    const int n = P - a.stand_first;
    out.stand_names.assign(a.names.begin() + a.stand_first, a.names.end());
    out.stand_cov = C.bottomRightCorner(n, n);
    out.stand_cov = (0.5 * (out.stand_cov + out.stand_cov.transpose())).eval();
  }
  if (with_gain) {
    // gain = [F^-1 G^T W]_gyro: rows of F^-1 (Y^T, in the full parameters through T).
    Eigen::MatrixXd Yfull = Eigen::MatrixXd::Zero(P, ng);
    for (int k = 0; k < Pr; ++k) Yfull.row(a.order[static_cast<std::size_t>(k)]) = Y.row(k);
    if (a.eliminated >= 0) Yfull.row(a.eliminated) = -(a.e.transpose() * Y);
    const int V = static_cast<int>(visits.size());
    out.gain.resize(ng, 2 * V);
    for (int v = 0; v < V; ++v) {
      const auto& Gw = a.whitened[static_cast<std::size_t>(v)];
      Eigen::MatrixXd Yv(static_cast<int>(Gw.cols()), ng);
      for (int i = 0; i < Gw.cols(); ++i)
        Yv.row(i) = Yfull.row(a.cols_of[static_cast<std::size_t>(v)][static_cast<std::size_t>(i)]);
      // G^T W = (W^(1/2) G)^T W^(1/2): Gw^T times the row scales.
      const Eigen::Matrix<double, Eigen::Dynamic, 2> GtW =
          Gw.transpose() * a.row_scale[static_cast<std::size_t>(v)].asDiagonal();
      out.gain.block(0, 2 * v, ng, 2) = Yv.transpose() * GtW;
    }
  }
  return out;
}

Analysis InformationModel::AnalysePlan(const TestPlan& plan) const {
  Evaluation timing;
  const Assembled a = Assemble(VisitsOf(plan), static_cast<int>(plan.starts.size()),
                               plan.sample_rate_hz, false, &timing);
  const int Pr = static_cast<int>(a.F.rows());
  Analysis out;
  out.names = a.names;
  // As the joint fit counts them: every parameter, the gauge's constraint determining the one
  // direction it fixes.
  out.parameter_count = static_cast<int>(a.names.size());
  if (a.eliminated >= 0) out.rank = 1;
  // Jacobi scaling (a parameter no visit touches has no information: scale 1), then the
  // eigen-decomposition; 1e-12 of the largest eigenvalue is the null space (as Evaluate's
  // pivot test).
  Eigen::VectorXd D(Pr);
  for (int i = 0; i < Pr; ++i) D(i) = a.F(i, i) > 0 ? 1.0 / std::sqrt(a.F(i, i)) : 1.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(D.asDiagonal() * a.F * D.asDiagonal());
  const double top = std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  Eigen::MatrixXd pinv = Eigen::MatrixXd::Zero(Pr, Pr);
  std::set<int> undetermined;
  for (int i = 0; i < Pr; ++i) {
    const double ev = eig.eigenvalues()(i);
    const Eigen::VectorXd u = eig.eigenvectors().col(i);
    if (ev > 1e-12 * top) {
      pinv += u * u.transpose() / ev;
      ++out.rank;
      continue;
    }
    // The direction in the parameters, x = D u, with the gauge restored.
    Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<int>(a.names.size()));
    for (int k = 0; k < Pr; ++k) x(a.order[static_cast<std::size_t>(k)]) = D(k) * u(k);
    if (a.eliminated >= 0) x(a.eliminated) = -a.e.dot((D.asDiagonal() * u).eval());
    x /= x.norm();
    UnobservableDirection d;
    d.relative_singular_value = std::sqrt(std::max(ev, 0.0) / top);
    // Every parameter with weight in the direction, largest first: the parameter's component in
    // the scaled unit direction u (x_k / |D e_k|, for the eliminated one through T), above
    // round-off. A parameter is undetermined exactly when a direction names it (as in the joint
    // fit's report, observability.h), so the report's unobservable parameters are the
    // directions' ones.
    Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<int>(a.names.size()));
    for (int k = 0; k < Pr; ++k) w(a.order[static_cast<std::size_t>(k)]) = u(k);
    if (a.eliminated >= 0) {
      const double scale = (D.asDiagonal() * a.e).norm();
      w(a.eliminated) = scale > 0 ? -a.e.dot((D.asDiagonal() * u).eval()) / scale : 0.0;
    }
    std::vector<int> named;
    for (int k = 0; k < w.size(); ++k)
      if (std::fabs(w(k)) > kNullWeightFloor) named.push_back(k);
    std::stable_sort(named.begin(), named.end(),
                     [&](int i, int j) { return std::fabs(w(i)) > std::fabs(w(j)); });
    for (int k : named) {
      d.parameters.push_back(a.names[static_cast<std::size_t>(k)]);
      d.weights.push_back(x(k));
      undetermined.insert(k);
    }
    out.unobservable.push_back(std::move(d));
  }
  out.cov = Restore(a, D.asDiagonal() * pinv * D.asDiagonal());
  const int P = static_cast<int>(a.names.size());
  out.determined.assign(static_cast<std::size_t>(P), true);
  for (int k : undetermined) out.determined[static_cast<std::size_t>(k)] = false;
  return out;
}

}  // namespace dtg::plan_opt

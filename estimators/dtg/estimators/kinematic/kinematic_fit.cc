#include "dtg/estimators/kinematic/kinematic_fit.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>

#include "dtg/error.h"

namespace dtg {

namespace {

// Information of the angles: the pseudo-inverse of C over the directions C resolves. C comes from
// the free fit's arrow analysis, which already leaves null directions at exactly 0; 1e-12 of the
// largest eigenvalue separates them from the gauge's tiny-but-real variance, projected out next.
Eigen::MatrixXd Information(const Eigen::MatrixXd& C, int* rank) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (C + C.transpose()));
  const double top = std::max(eig.eigenvalues().maxCoeff(), 0.0);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(C.rows(), C.cols());
  *rank = 0;
  for (int i = 0; i < C.rows(); ++i) {
    const double d = eig.eigenvalues()[i];
    if (d <= 1e-12 * top) continue;
    S += eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose() / d;
    ++*rank;
  }
  return S;
}

}  // namespace

KinematicFit FitKinematicStand(const std::vector<StandStop>& stops,
                               const Eigen::VectorXd& angles_rad,
                               const Eigen::MatrixXd& covariance_rad2, bool allow_unobservable) {
  KinematicFit fit;
  fit.parameterization = MinimalKinematicSet(stops);
  const KinematicParameterization& k = fit.parameterization;
  const int n = 3 * static_cast<int>(stops.size()), m = k.size();
  const Eigen::MatrixXd H = k.Jacobian(stops);
  // The free angles are defined up to a common rotation about case z (their gauge): only what
  // is orthogonal to it is information about the stand.
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  for (int i = 2; i < n; i += 3) g[i] = 1.0;
  g.normalize();
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) - g * g.transpose();
  int rank_S = 0;
  Eigen::MatrixXd S = Information(covariance_rad2, &rank_S);
  S = P * S * P;
  // The free gauge may or may not have been resolved in C (its soft constraint's weight): count
  // the rank after the projection.
  Information(S, &rank_S);
  // The kinematic set's own gauge: mean gamma of H p = 0 (as the free passport's), so p = N z
  // with N spanning the null space of c = g^T H.
  const Eigen::RowVectorXd c = g.transpose() * H;
  Eigen::MatrixXd N;
  if (c.norm() > 1e-12) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(c.transpose());
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(m, m);
    N = Q.rightCols(m - 1);
  } else {
    N = Eigen::MatrixXd::Identity(m, m);
  }
  const Eigen::MatrixXd HN = H * N;
  const Eigen::MatrixXd A = HN.transpose() * S * HN;
  // Observability on the column-scaled normal matrix (units differ only by H's scale).
  Eigen::VectorXd d = A.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int i = 0; i < d.size(); ++i) d[i] = d[i] > 0 ? 1.0 / d[i] : 1.0;
  const Eigen::MatrixXd As = d.asDiagonal() * A * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(As);
  const double top = std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  Eigen::MatrixXd As_pinv = Eigen::MatrixXd::Zero(As.rows(), As.cols());
  int rank = 0;
  for (int i = 0; i < As.rows(); ++i) {
    const double ev = eig.eigenvalues()[i];
    if (ev > 1e-10 * top) {
      As_pinv += eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose() / ev;
      ++rank;
      continue;
    }
    // The direction in the minimal set: p = N D v.
    const Eigen::VectorXd v = N * (d.asDiagonal() * eig.eigenvectors().col(i));
    const double vmax = v.cwiseAbs().maxCoeff();
    KinematicFit::Direction dir;
    dir.relative_eigenvalue = ev / top;
    for (int j = 0; j < m; ++j)
      if (std::fabs(v[j]) >= 0.1 * vmax) {
        dir.parameters.push_back(k.names[j]);
        dir.weights.push_back(v[j] / v.norm());
      }
    fit.unobservable.push_back(dir);
  }
  if (!fit.unobservable.empty() && !allow_unobservable) {
    std::string what;
    for (const KinematicFit::Direction& dir : fit.unobservable) {
      std::string names;
      for (size_t j = 0; j < dir.parameters.size(); ++j)
        names += fmt::format("{}{} {:+.2f}", j ? ", " : "", dir.parameters[j], dir.weights[j]);
      what += "\n  " + names;
    }
    ThrowUnanswerable(
        "passport.kinematic-unobservable",
        fmt::format("the data do not determine {} combination(s) of the kinematic "
                    "stand model:{}\nadd sessions at other base azimuths or frame "
                    "stops, or priors ({})",
                    fit.unobservable.size(), what, RequestField("level_prior_arcsec")),
        Reason::kUnobservable, {}, {{"level_prior_arcsec", ""}});
  }
  const Eigen::MatrixXd A_pinv = d.asDiagonal() * As_pinv * d.asDiagonal();
  const Eigen::VectorXd z = A_pinv * (HN.transpose() * S * angles_rad);
  fit.values_rad = N * z;
  fit.covariance_rad2 = N * A_pinv * N.transpose();
  const Eigen::VectorXd r = angles_rad - H * fit.values_rad;
  fit.chi2 = r.dot(S * r);
  fit.dof = std::max(0, rank_S - rank);
  return fit;
}

}  // namespace dtg

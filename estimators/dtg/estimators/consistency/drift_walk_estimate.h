// The drift's random walk q (deg/h per root hour) estimated from a session's own rows: the mean
// currents of its dwells, their sigmas (the samples' batch means, with the stand's lock term) and
// their times (docs/physics.md, "The drift walk from the data").
//
// What the data can tell. The walk b(t), E b(t)^2 = q^2 t, is a random walk of the rate. Inside
// one dwell of T seconds it competes with the white current noise sigma (per sample at rate f):
// at averaging time tau its Allan variance q^2 tau / 3 against sigma^2 / (f tau), equal only at
// tau = sqrt(3 / f) sigma / q (in current units), about 13 minutes for the shipped gyro, so a
// dwell of a minute sees the walk at 1e-3 of the white noise: on the seed's plan the samples of
// all 16 dwell-axes hold a seventh of the residuals' (already small) information about q^2, and
// on longer starts a vanishing part, read where non-white electronics noise would sit; they are
// left out. What the walk does visibly is move the dwell means of one start apart
// over the minutes between them; the fit absorbs what its parameters and each start's w0 can
// explain, and the rest is in the residuals. So q^2 is a variance component of the residual
// contrasts y_c = N^T y (N an orthonormal basis of the left null space of the model Jacobian G at
// the fit: the residual space, of dimension m = 2 rows - rank): y_c ~ N(0, A + q^2 B) with
// A = N^T D N (D: the rows' sigma_eff^2, white noise and lock term, taken as known) and
// B = N^T W N (W: the walk's covariance per unit q^2, dtg/estimators/consistency/drift_walk.h).
// q^2 is the restricted (REML) maximum-likelihood estimate over q^2 >= 0; with B v = lambda A v
// (v^T A v = 1) and w = V^T y_c, the log-likelihood is
//   l(q^2) = -1/2 sum_k [log(1 + q^2 lambda_k) + w_k^2 / (1 + q^2 lambda_k)],
// its Fisher information I(q^2) = 1/2 sum_k lambda_k^2 / (1 + q^2 lambda_k)^2, the standard
// uncertainty u(q^2) = I^-1/2, the degrees of freedom 2 (q^2)^2 / u(q^2)^2 (those of a
// chi-square variance estimate with that relative spread) and the one-sided 95 % bounds where
// l has fallen by chi2(1, 0.90) / 2 = 1.353 from its maximum (likelihood bounds, valid at the
// boundary q = 0 too; the lower is 0 when l(0) is within that of the maximum, which is the
// likelihood-ratio test of q = 0 at 5 %). The information sum_k lambda_k^2 / 2 says in advance how
// much a plan can tell: on the seed's 8-position plan the walk is about 1 % of each residual
// contrast's variance, so one session bounds q only loosely (docs/physics.md gives the numbers).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/site.h"

namespace dtg {

// The largest number of rows of one estimate: the contrasts' covariance is dense (2 rows)^2 and
// its decomposition cubic in it.
constexpr int kMaxWalkEstimateRows = 600;

// The level at which the data are said to show a walk: its one-sided 95 % lower bound above 0,
// i.e. the likelihood-ratio test of q = 0 (on the boundary: p = P(chi2(1) >= LR) / 2) below 0.05.
constexpr double kWalkSignificance = 0.05;

struct DriftWalkEstimate {
  // Why nothing was estimated (the rows have no sigmas or no dwell times, too many rows, no
  // residual degree of freedom); empty: estimated, and every field below is filled.
  std::string not_estimated;
  double walk_deg_h_rth = 0.0;  // sqrt of the estimate of q^2, >= 0
  double q2_deg2_h2_per_h = 0.0;
  double u_q2_deg2_h2_per_h = 0.0;    // standard uncertainty of q^2 (inverse Fisher information)
  std::optional<double> u_deg_h_rth;  // of q: u(q^2) / (2 q); absent at q = 0
  double dof = 0.0;                   // 2 (q^2)^2 / u(q^2)^2; 0 at q = 0
  // One-sided 95 % bounds on q from the likelihood; the lower is 0 unless the data exclude 0.
  double lower95_deg_h_rth = 0.0, upper95_deg_h_rth = 0.0;
  double p_value = 1.0;                     // of q = 0 (likelihood ratio, boundary mixture)
  double u_q2_at_zero_deg2_h2_per_h = 0.0;  // u(q^2) at q = 0: how well the plan sees a walk
  int contrasts = 0;                        // m, the residual degrees of freedom used
  int starts = 0;                           // (gyro, start) blocks
  // p_value < kWalkSignificance: the data show a walk.
  bool Shows() const { return not_estimated.empty() && p_value < kWalkSignificance; }
};

// The estimate from the rows as the fit weighted them (sigma_eff, with the lock term) and the
// fit made without a walk (its gyros' parameters, which of them were fitted, the starts' w0, the
// angles it used: `angles`, estimated ones as free columns). One q for every gyro of the set.
DriftWalkEstimate EstimateDriftWalk(const MeasurementSet& rows, const CalibrationResult& fit,
                                    const StandPassport& angles, const Site& site);

// The likelihood part alone, over the generalised eigenvalues lambda_k and the whitened
// contrasts w_k (see above); tests check it against a direct evaluation.
struct WalkLikelihood {
  std::vector<double> lambda, w;
  double LogLikelihood(double q2) const;
  double Score(double q2) const;
  double Information(double q2) const;
};
// Fills the value, uncertainty, degrees of freedom, bounds and p-value of `out` from `l`.
void MaximiseWalkLikelihood(const WalkLikelihood& l, DriftWalkEstimate* out);

}  // namespace dtg

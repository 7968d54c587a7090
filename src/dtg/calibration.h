// Calibration result `dtg-calibration/1` (docs/formats.md), the common output of every estimator.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dtg/dtg_model.h"
#include "dtg/label.h"
#include "dtg/method.h"
#include "dtg/packed_optional.h"
#include "dtg/parameters.h"
#include "dtg/site.h"

namespace dtg {

// The standard uncertainty of one estimate by source (dtg/estimators/uncertainty_budget.h), in
// the estimate's unit. noise (sigma_J of the samples), lock (the stand's lock repeatability),
// drift (the turn-on drift's random walk) and stand (the passport's covariance) add in
// quadrature to sigma; measurement is the fit's own (the quadrature sum of the first three).
// A line is absent where the sources were not separated.
struct UncertaintyBudget {
  PackedOptional<double> noise, lock, drift, stand, measurement;
  bool empty() const { return !noise && !lock && !drift && !stand && !measurement; }
};

// Its optional figures are PackedOptionals (80 bytes, not 144): a result holds two per start, and
// a file of 10^5 starts has as many.
struct Estimate {
  double value = 0.0;
  PackedOptional<double> sigma;  // 1-sigma standard uncertainty; nullopt: the method gives none
  bool fitted = true;            // false: held at `value`, not estimated
  // Effective degrees of freedom of sigma (Welch-Satterthwaite, GUM G.4); nullopt: infinite
  // (every noise level known). The expanded uncertainty at 95 % is CoverageFactor(0.95, dof) sigma.
  PackedOptional<double> dof;
  PackedOptional<double> k95;  // coverage factor t_0.975(dof): U95 = k95 sigma
  UncertaintyBudget budget;
};

// The unit of a gyro or start-drift parameter named as in dtg/parameters.h.
const char* UnitOfParameter(const std::string& name);

// One gyro's estimates indexed by the parameter table (dtg/parameters.h): one slot per row of
// kGyroParameterTable, empty where the method does not estimate that parameter. Iteration gives
// the present entries in the table's (the contract's) order.
class ParameterEstimates {
 public:
  struct Entry {
    const ParameterInfo& info;
    Estimate& estimate;
  };
  struct ConstEntry {
    const ParameterInfo& info;
    const Estimate& estimate;
  };

  // The slot of a table row, created empty-valued when absent.
  Estimate& operator[](const ParameterInfo& p);
  // By contract name; a name outside the table is a programming error (std::out_of_range).
  Estimate& operator[](std::string_view name);
  // nullptr: absent, or no such parameter.
  const Estimate* Find(const ParameterInfo& p) const;
  const Estimate* Find(std::string_view name) const;
  Estimate* Find(const ParameterInfo& p);
  Estimate* Find(std::string_view name);
  // The present estimate; std::out_of_range when absent.
  const Estimate& at(std::string_view name) const;
  bool contains(std::string_view name) const { return Find(name) != nullptr; }
  std::size_t size() const;
  bool empty() const { return size() == 0; }

  std::vector<Entry> Entries();
  std::vector<ConstEntry> Entries() const;

 private:
  std::array<std::optional<Estimate>, kGyroParameterCount> slots_;
};

struct GyroCalibration {
  std::string id = "gyro";
  ParameterEstimates parameters;
  std::map<std::string, std::array<Estimate, 2>> drift_deg_h;  // start -> (w0x, w0y)
  // Covariance of the fitted parameters (dtg/estimators/uncertainty_budget.h), labelled "Kx", ...,
  // "w0x[s1]" in the order of dtg/estimators/fitted_outputs.h, each entry in the product of its
  // row's and column's units; its diagonal is the sigmas squared. Empty when not computed.
  std::vector<std::string> covariance_labels;
  Eigen::MatrixXd covariance;

  // Point values as the model's blocks.
  GyroParameters Values() const;
  void SetValues(const GyroParameters& p);  // sets values, keeps sigmas untouched
};

// One direction of parameter space that the data do not determine.
struct UnobservableDirection {
  std::vector<std::string> parameters;   // names it mixes, e.g. "alpha[1A]", "w0y[s1]"
  std::vector<double> weights;           // components of the (scaled) null vector
  double relative_singular_value = 0.0;  // sigma_i / sigma_max of the scaled Jacobian
};

// One measurement row's residual and diagnostics (dtg/estimators/consistency/). Names shared
// with the rows (Label) and the diagnostics PackedOptionals: a result holds one per row.
struct RowResidual {
  Label gyro, start, position;
  int line = 0;                                           // in the measurements file; 0 if none
  Eigen::Vector2d residual_mA = Eigen::Vector2d::Zero();  // measured - predicted currents
  // Residual of the generalised least-squares projection in units of its own standard deviation
  // (internally studentized; with the estimated noise level when the rows have no sigmas).
  PackedOptional<Eigen::Vector2d> residual_sigma;
  PackedOptional<Eigen::Vector2d> leverage;  // 1 - var(residual) / var(measurement), per axis
  // Fall of chi2 when this row gets a free offset (the outlier-shift test), and that offset:
  // the deleted residual, mA.
  PackedOptional<Eigen::Vector2d> deleted_residual_mA;
  PackedOptional<double> chi2_drop;
  PackedOptional<double> weight;  // robust loss weight of the row (1: full), when a loss was used

  // The row's share of the misfit, for ordering rows largest first (the gate's message, the
  // text table): its chi2 drop, else its squared standardized residual, else 0.
  double MisfitShare() const {
    if (chi2_drop) return *chi2_drop;
    return residual_sigma ? residual_sigma->squaredNorm() : 0.0;
  }
};

// The site the Earth rate and g came from, as the fit used it (a wrong latitude is a wrong
// calibration): the record the result states, not a recomputation.
struct ResultSite {
  double latitude_deg = 0.0, height_m = 0.0, g_mps2 = 0.0;
  std::string g_source;  // "site file" or "WGS84 normal gravity"
  double earth_rate_horizontal_deg_h = 0.0, earth_rate_vertical_deg_h = 0.0;
};
ResultSite ResultSiteOf(const Site& site);

// How the method computed its answer; each figure is present where the method has it.
// The passport priors' test against the data (dtg/estimators/consistency/prior_conflict.h).
struct PriorCheck {
  double chi2 = 0.0;  // the joint statistic
  int dof = 0;
  double p_value = 1.0;  // the smaller of the two tests' p-values, times 2 (at most 1)
  struct Angle {
    std::string label;
    int component = 0;  // 0 alpha, 1 beta, 2 gamma
    double prior_rad = 0.0, prior_sigma_rad = 0.0, estimate_rad = 0.0;
    double z = 0.0;  // r / sqrt(V)
  };
  std::vector<Angle> worst;  // largest |z| first, at most 5
  // Per component with priors (alpha/beta together: the level prior; gamma: the azimuth prior):
  // a sigma the data would fit, rad; absent where the data cannot say.
  std::optional<double> fitting_level_sigma_rad, fitting_azimuth_sigma_rad;
  bool conflict = false;  // p_value < alpha
  bool accepted = false;  // kept anyway (accept_prior_conflict): flagged wherever it is used
};

// One linear constraint on the estimated angles (joint fit, estimate_passport): unit weights over
// the labels' (alpha, beta, gamma), and the value their weighted sum is held at, rad.
struct InnerConstraint {
  std::map<std::string, std::array<double, 3>> weights;
  double value_rad = 0.0;
};

struct FitDetails {
  std::optional<int> opposite_pairs;       // analytic: pairs of opposite positions used
  std::optional<int> iterations;           // iterative, joint
  std::optional<double> spectral_radius;   // iterative: of its iteration matrix
  std::string linear_solver, termination;  // joint: Ceres' words
  std::optional<double> noise_level_mA;    // joint without sigmas: the estimated level
  std::string gauge;                       // joint with estimated angles: "priors", ...
  // With estimated angles: the inner constraints that fixed what the data do not give (the
  // stand's common rotation about case z; tilts common to a start's positions that the turn-on
  // drifts absorb), sum over labels of weights . (alpha, beta, gamma) = value_rad.
  std::vector<InnerConstraint> inner_constraints;
  std::optional<int> walk_covariance_starts;  // joint: starts with a walk covariance
  std::string loss;                           // joint: "huber", "cauchy"; "": none
};

// The stand passport a fit used (dtg/passport.h): a file, or a version stored in an archive.
struct PassportReference {
  std::string file;  // or
  std::string archive, stand;
  std::optional<int> version;
  // The passport was kept although the data contradict its priors (accept_prior_conflict).
  bool prior_conflict = false;
};

// Where the data came from, stated by the workflow that ran the fit.
struct ResultProvenance {
  std::string session;                        // certify: the archived session
  std::optional<PassportReference> passport;  // absent: the ideal stand
  std::string archive;                        // the archive the rows came from
  std::vector<std::string> sessions;          // solve --archive: the sessions pooled
  // certify on the simulator: the session's seed, with which it can be simulated again.
  std::optional<std::uint64_t> sim_seed;
};

// How the noise levels were obtained and which parts of the uncertainty were propagated.
struct PooledNoiseNote {
  std::string gyro;
  int axis = 0;  // 0: x, 1: y
  int rows = 0;
  double dof = 0.0, bartlett_p = 1.0;
  bool pooled = false;
};
struct StandUncertaintyNote {
  std::string passport;    // the stand the angles' uncertainty came from
  std::string covariance;  // "full" or "diagonal (passport sigmas)"
  int angles = 0;          // angles with an uncertainty
};
struct BudgetNote {
  std::string not_computed;  // why the budget lines are missing; empty: computed
  std::string method;        // closed form or central differences
  int rows = 0;
  double closure = 0.0;  // of the propagation against the method's sigmas
};
// Where the drift's random walk of a fit came from (docs/formats.md, noise.drift_walk):
// given (the request), the simulator's gyro description, estimated from the session's rows
// (dtg/estimators/consistency/drift_walk_estimate.h), or none: the data show no walk (their
// estimate does not exclude 0 at 95 %) or it could not be estimated (`note` says which).
enum class DriftWalkSource { kGiven, kGyroDescription, kEstimated, kNone };
const char* DriftWalkSourceName(DriftWalkSource s);  // "given", "gyro description", ...
std::optional<DriftWalkSource> DriftWalkSourceFromName(std::string_view name);
// The estimate from the data, deg/h per root hour: the restricted maximum-likelihood value, its
// standard uncertainty (absent at 0) and degrees of freedom (0 at 0), the one-sided 95 % bounds
// (lower 0 when the data do not exclude 0), the p-value of "no walk" and the residual contrasts
// it came from.
struct DriftWalkEstimateNote {
  double value_deg_h_rth = 0.0;
  std::optional<double> u_deg_h_rth;
  double dof = 0.0;
  double lower95_deg_h_rth = 0.0, upper95_deg_h_rth = 0.0;
  double p_value = 1.0;
  int contrasts = 0;
};
struct DriftWalkNote {
  DriftWalkSource source = DriftWalkSource::kGiven;
  double value_deg_h_rth = 0.0;  // the walk the fit used
  std::optional<DriftWalkEstimateNote> estimate;
  std::string note;  // what the value means, in words (why none, how well the data tell it)
};
// One line: the value, where it came from, its uncertainty and bound, the note.
std::string FormatDriftWalkNote(const DriftWalkNote& note);
struct NoiseNotes {
  std::vector<PooledNoiseNote> estimated_sigmas;
  std::optional<double> drift_walk_deg_h_rth;  // the walk the consistency gate applied
  std::optional<DriftWalkNote> drift_walk;     // where the fit's walk came from
  std::string analysis;                        // the residual analysis' note
  std::optional<StandUncertaintyNote> stand;
  std::optional<BudgetNote> budget;
  bool empty() const {
    return estimated_sigmas.empty() && !drift_walk_deg_h_rth && !drift_walk && analysis.empty() &&
           !stand && !budget;
  }
};

struct CalibrationResult {
  Method method = Method::kAnalytic;
  std::vector<GyroCalibration> gyros;
  // Estimated angles (deg) per position; absent when the angles were held.
  std::optional<std::map<std::string, std::array<Estimate, 3>>> passport_deg;
  // Their full covariance, rad^2, 3 rows (alpha, beta, gamma) per label of `passport_labels`
  // (estimated angles only; what `passport estimate` writes into the passport file).
  std::vector<std::string> passport_labels;
  std::optional<PriorCheck> prior_check;  // with estimated angles and priors
  Eigen::MatrixXd passport_covariance_rad2;
  double residual_rms_deg_h = 0.0;
  int dof = 0;
  std::optional<double> chi2;  // only with known sigmas
  // The consistency gate (dtg/estimators/consistency/gate.h): p-value of the test named in
  // `consistency_test` (chi2, F with the noise level's degrees of freedom, or the studentized
  // outlier test without sigmas); consistent = p_value >= alpha.
  std::optional<double> p_value;
  std::optional<bool> consistent;
  std::string consistency_test;
  std::vector<RowResidual> rows;
  std::string culprit;  // the most likely culprit row, or why none can be named
  NoiseNotes noise;
  int rank = 0;
  int parameter_count = 0;
  std::vector<UnobservableDirection> unobservable;
  FitDetails details;
  ResultProvenance provenance;
  std::optional<ResultSite> site;
};

// The human-readable table for standard output.
std::string FormatCalibrationTable(const CalibrationResult& r);
// Its parts: the per-row residual table (all rows up to 16, else the 8 largest) and the
// observability line with its directions.
std::string FormatRowTable(const std::vector<RowResidual>& rows);
std::string FormatObservability(const CalibrationResult& r);

}  // namespace dtg

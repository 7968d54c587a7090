// The Fisher information of a candidate plan (issue 15): the same Cramér–Rao bound as plan
// design (dtg/study/plan_design.h, which fits the joint model to noise-free currents and reads
// its covariance), written out in closed form so that a search can afford thousands of plans.
// For fixed starts the information is a sum over the visits,
//   F = sum_v G_v^T W_v G_v  (+ passport priors),   G_v = dJ^/d(gyro, w0 of its start, angles
//   of its label) from PredictCurrentsWithJacobians_mA (dtg/current_model.h),
//   W_v = diag(1 / var_v),   var_v the simulator's variance of the visit's mean
//   (sim/row_sigma.h: white noise and ADC over the dwell, lock repeatability, random walk on the
//   simulator's time line of the start: settle then dwell per position),
// so it is linear in the positions. With the passport estimated, the stand's parameters s enter
// through each visit's label: angles = A_label s. The free model gives each label its own three
// angles (A the identity on the label's columns); the kinematic model (docs/physics.md, 9a) the
// minimal set of the stops the plan visits (MinimalKinematicSet), A = d(angles)/d(set)
// (KinematicParameterization::Jacobian), so the information is F = sum_v M_v^T G_v^T W_v G_v M_v
// with M_v = blockdiag(I, A_label). Priors on a label's angles (passport sigmas, the level prior
// on alpha and beta) enter as A^T diag(1/sigma^2) A: for the kinematic model this is the prior
// `passport estimate --model kinematic` applies (its free fit carries the level prior into the
// angles' covariance it reduces), so the bound predicts that estimator. Unless a label has a gamma
// prior, the gauge is the joint fit's and the kinematic fit's: mean gamma over the estimated
// labels = 0, c^T s = 0 with c the sum of the labels' gamma rows of A, an exact constraint.
// tests/plan_optimize/information_test.cc checks it against plan design (free) and against the
// two-stage kinematic reduction (FitKinematicStand of the free angles' covariance).
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"
#include "dtg/kinematic_stand.h"
#include "dtg/passport.h"
#include "dtg/plan_optimize/design.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/site.h"

namespace dtg::plan_opt {

struct InformationOptions {
  bool fit_wh = false;
  bool estimate_passport = false;              // the stand's parameters are estimated too
  StandModel stand_model = StandModel::kFree;  // with estimate_passport: which parameters
  // Prior on alpha, beta of labels without sigmas, kAnglePriorRange_arcsec (passport_priors.h).
  std::optional<double> level_prior_arcsec;
  // As PlanDesignOptions: the only noise, sim::kSigmaCurrentRange_mA.
  std::optional<double> sigma_current_mA;
  bool stand_covariance = false;  // Evaluation::stand_cov too (one more solve)
  // Throws dtg::Error (bad input, request.<field>): a value out of range, the kinematic stand
  // model without estimate_passport.
  void Validate() const;
};

// The gyro parameters a model with these options estimates, in parameter-table order: the
// seed's, and wh with fit_wh (InformationModel::GyroParameterNames).
std::vector<std::string> GyroParameterNames(bool fit_wh);

// What one evaluation gives: the gyro parameters' covariance and, when asked, the gain of the
// estimate with respect to each visit's mean currents (for the drift's bias).
struct Evaluation {
  Eigen::MatrixXd cov;          // gyro parameters (GyroParameterNames order), their units^2
  Eigen::MatrixXd gain;         // d(gyro estimate)/d(J of visit v), columns 2v, 2v + 1 (with_gain)
  std::vector<double> t_mid_s;  // each visit's mid-dwell time since its start's turn-on
  std::vector<double> dwell_s;  // each visit's dwell
  std::vector<int> start_of;    // each visit's start
  // With estimate_passport and stand_covariance: the stand's parameters (free: alpha[L], beta[L],
  // gamma[L] per label L; kinematic: the minimal set's names) and their covariance, rad^2, with
  // the gyro parameters and drifts profiled out and the gauge applied.
  std::vector<std::string> stand_names;
  Eigen::MatrixXd stand_cov;
};

// The rank-revealing form of the same information, for a plan that may not determine everything
// (dtgcal plan --stand-model kinematic): every parameter's name (gyro, w0x[s]/w0y[s] per start
// by its index in the plan, the stand's), the pseudo-inverse over the determined directions
// (gauge restored), which parameters are determined (orthogonal to every null direction) and
// the null directions. Rank and parameter count as the joint fit reports them: every parameter,
// the gauge's constraint counted as determining the direction it fixes.
struct Analysis {
  std::vector<std::string> names;
  Eigen::MatrixXd cov;
  std::vector<bool> determined;
  int rank = 0, parameter_count = 0;
  std::vector<UnobservableDirection> unobservable;
};

class InformationModel {
 public:
  InformationModel(const sim::GyroDescription& gyro, const StandPassport& passport,
                   const Site& site, const StandSpace& space, const VisitRules& rules,
                   const InformationOptions& options);

  // The gyro parameters this model estimates, in parameter-table order (wh only with fit_wh).
  const std::vector<std::string>& GyroParameterNames() const { return names_; }
  int GyroCount() const { return static_cast<int>(names_.size()); }
  const sim::GyroDescription& gyro() const { return gyro_; }

  // nullopt when the information is singular (a parameter the design cannot determine).
  std::optional<Evaluation> Evaluate(const Design& d, bool with_gain = false) const;
  // Any plan on the stand's grid whose base azimuths the model's space lists (throws
  // dtg::Error, bad input, otherwise), in its written order.
  std::optional<Evaluation> EvaluatePlan(const TestPlan& plan, bool with_gain = false) const;

  struct Visit {
    int start = 0, xi = 0, z = 0, azimuth = 0;
    double dwell_s = 0.0, settle_s = 0.0;
  };
  std::optional<Evaluation> EvaluateVisits(const std::vector<Visit>& visits, int starts,
                                           double sample_rate_hz, bool with_gain) const;
  Analysis AnalysePlan(const TestPlan& plan) const;

  // The visit's derivatives with respect to the gyro parameters, its start's w0 and its label's
  // stand parameters (the angles mapped by A_label), and those parameters' columns: what
  // enters F. For the tests (finite differences of the mapped columns).
  struct VisitColumns {
    Eigen::Matrix<double, 2, Eigen::Dynamic> G;
    std::vector<int> columns;
  };
  // The stand's parameters of a set of visits (names) and each one's mapped G.
  std::vector<std::string> StandNames(const std::vector<Visit>& visits) const;
  std::vector<VisitColumns> MappedColumns(const std::vector<Visit>& visits, int starts) const;

 private:
  // The stand parameters of a set of visits: their names and, per estimated label, the columns
  // its angles depend on with A_label (3 x columns). Free: the identity.
  struct LabelMap {
    std::vector<int> columns;
    Eigen::Matrix<double, 3, Eigen::Dynamic> A;
  };
  struct StandMap {
    std::vector<std::string> names;
    std::map<int, LabelMap> labels;  // by label id
  };
  StandMap StandOf(const std::vector<Visit>& visits, int first_column) const;
  // MappedColumns with the stand map at hand (Assemble has it: computed once per evaluation).
  std::vector<VisitColumns> MappedColumns(const std::vector<Visit>& visits,
                                          const StandMap& stand) const;
  // F over (gyro, w0 per start, stand), priors added, the gauge eliminated (the parameter
  // `eliminated` = -e^T (the others), `order` the others' full indices).
  struct Assembled {
    Eigen::MatrixXd F;
    std::vector<std::string> names;  // full
    std::vector<int> order;
    int eliminated = -1;
    Eigen::VectorXd e;
    int stand_first = 0;
    std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic>> whitened;
    std::vector<std::vector<int>> cols_of;
    std::vector<Eigen::Vector2d> row_scale;
  };
  Assembled Assemble(const std::vector<Visit>& visits, int starts, double sample_rate_hz,
                     bool with_gain, Evaluation* timing) const;
  // The reduced covariance back in the full parameters: T Cr T^T.
  Eigen::MatrixXd Restore(const Assembled& a, const Eigen::MatrixXd& Cr) const;
  std::vector<Visit> VisitsOf(const TestPlan& plan) const;

  struct Candidate {
    Eigen::Matrix<double, 2, Eigen::Dynamic> G;  // columns: gyro (names_), w0x w0y, angles
    double theta_rad, phi_rad, psi_rad;
    std::array<double, 3> passport_rad;
  };
  const Candidate& CandidateAt(int xi, int z, int azimuth) const;

  sim::GyroDescription gyro_;
  Site site_;
  StandSpace space_;
  VisitRules rules_;
  InformationOptions options_;
  StandPassport passport_;
  std::vector<std::string> names_;
  std::vector<Candidate> candidates_;  // by (xi, z, azimuth)
  // Kinematic: the minimal set of every stop of the grid and each label's d(angles)/d(set).
  KinematicParameterization kinematic_;
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> label_jacobian_;  // by label id
};

}  // namespace dtg::plan_opt

// Stand passport `dtg-stand-passport/1` (docs/formats.md): the orientation-error angles
// (alpha, beta, gamma) of E = R3(gamma) R2(beta) R1(alpha) for each stand position label,
// optionally with their standard uncertainties, and (written by `dtgcal passport estimate`) their
// full covariance and provenance. Where angles are held, a position the passport lacks is an
// error (CheckPassportCovers); the empty passport is the ideal stand.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dtg/kinematic_stand.h"

namespace dtg {

struct PassportEntry {
  std::array<double, 3> angles_rad{};                // alpha, beta, gamma
  std::array<std::optional<double>, 3> sigma_rad{};  // priors where present
  bool HasAnySigma() const { return sigma_rad[0] || sigma_rad[1] || sigma_rad[2]; }
};

// A kinematic passport (model "kinematic", docs/physics.md section 9a): the stand's error sources,
// which predict the angles of any position its drives reach (PassportAtPositions).
struct KinematicPassportModel {
  KinematicStand stand;  // what predicts the angles, by the exact composition
  // The estimated minimal set, its values and covariance (rad, rad^2); empty for a stand truth
  // (dtg-stand-kinematic/1), whose angles are exact.
  KinematicParameterization parameterization;
  Eigen::VectorXd values_rad;
  Eigen::MatrixXd covariance_rad2;
  // The index error of a stop the estimation never visited: the mean of its drive's estimated
  // ones plus its own part, assumed 0 with this 1-sigma.
  double unvisited_index_sigma_rad = 0.0;
};

struct StandPassport {
  std::string stand;
  // free: angles per position label; kinematic: error sources (`kinematic`), angles per label
  // predicted for the positions at hand (PassportAtPositions)
  std::string model = "free";
  std::map<std::string, PassportEntry> positions;
  std::optional<KinematicPassportModel> kinematic;
  // Written by `dtgcal passport estimate`: the full covariance of the angles, rad^2, 3 rows
  // (alpha, beta, gamma) per label of covariance_labels; empty when the file has none.
  std::vector<std::string> covariance_labels;
  Eigen::MatrixXd covariance_rad2;
  // Where it came from (source sessions, the fit's chi2 and p-value, date, software): kept as
  // written and carried along, so that a result can say which passport it used.
  nlohmann::ordered_json estimation = nlohmann::ordered_json::object();

  // Angles of `label`, zero when the passport does not list it.
  std::array<double, 3> AnglesRad(const std::string& label) const;
  bool HasCovariance() const { return covariance_rad2.size() > 0; }
  // The covariance of the angles of `labels` (3 rows each, rad^2): the file's full covariance
  // where it has one, else the per-angle sigmas on the diagonal (0 where none).
  Eigen::MatrixXd CovarianceOf(const std::vector<std::string>& labels) const;
};

// The covariance of angles as written in a passport and a calibration result: {"parameters":
// ["1A.alpha_deg", "1A.beta_deg", "1A.gamma_deg", ...], "unit": "deg^2", "matrix": [[...]]}.
nlohmann::ordered_json AngleCovarianceJson(const std::vector<std::string>& labels,
                                           const Eigen::MatrixXd& covariance_rad2);

// A free passport used on positions (angles held at its values) must describe each of them:
// throws dtg::Error (bad input, passport.missing-position) naming the first it lacks. An empty
// passport (none given: the ideal stand) describes every position.
void CheckPassportCovers(const StandPassport& passport, const std::vector<std::string>& labels,
                         const std::string& passport_source);

// The passport for the positions at hand (labels and stops, e.g. StandStopsOf a measurement set):
// a free passport is checked to cover them (CheckPassportCovers) and returned as it is; a
// kinematic one gets each position's angles from its model and, when it has one, their full
// covariance (H Cov H^T, with the unvisited stops' index sigma). Throws dtg::Error (bad input):
// passport.missing-position, passport.stop (a set angle that is no stop of the drives).
StandPassport PassportAtPositions(const StandPassport& passport,
                                  const std::vector<StandStop>& stops,
                                  const std::string& passport_source);

// The passport a fit of these positions starts from: PassportAtPositions, except that a free
// passport whose angles the fit estimates need not list every position (those it lacks start
// at zero). One rule for every caller (solve on the command line and in Python).
StandPassport PassportForFit(const StandPassport& passport, const std::vector<StandStop>& stops,
                             bool angles_estimated, const std::string& passport_source);

// A passport file: dtg-stand-passport/1 JSON, or (by the extension .yaml/.yml) a kinematic stand
// truth dtg-stand-kinematic/1, read as a kinematic passport without uncertainty.
StandPassport ReadStandFile(const std::string& path);

// Rejects with dtg::Error (bad input): bad JSON (file:line:column), wrong format tag, missing or
// non-numeric angles, non-positive sigmas, angles beyond +-30 deg (a stand that far off is not
// "an error of a set position"; it is a wrong label).
StandPassport ReadPassportJson(const std::string& path);
// The same for the file's text; `source` names it in messages.
StandPassport ParsePassportJson(const std::string& text, const std::string& source);
std::string FormatPassportJson(const StandPassport& passport);
void WritePassportJson(const std::string& path, const StandPassport& passport);

}  // namespace dtg

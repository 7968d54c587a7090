// The structure the seed's two solutions need (docs/physics.md section 10): two theta groups, each
// with opposite-position pairs (phi, phi + 180 deg) measured in one start, so that the difference
// of a pair removes that start's drift w0.
//
// Built from a measurements file, a stand passport and a site: the geometry (At, and from it the
// case rate w and the load factor n of every position) is done here once, so that the solvers are
// pure linear algebra (fast enough for studies of millions of cases).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dtg/label.h"
#include "dtg/measurements.h"
#include "dtg/packed_optional.h"
#include "dtg/passport.h"
#include "dtg/site.h"

namespace dtg {

// One (start, position, base azimuth) of one gyro: that visit of the stand (its rows' start,
// label, angles and base azimuth; dwell_s the total duration_s of its rows, 0 when the file gives
// none) with the rows' currents; repeated rows are averaged into it. 128 bytes: a file of 10^6
// one-row visits holds 10^6 of them next to its rows (names shared with the rows, no list of its
// own: the problem's set_rows say which rows it averaged).
struct PositionObservation {
  Label start_id;
  Label label;
  double theta_deg = 0.0, phi_deg = 0.0, base_azimuth_deg = 0.0;
  double dwell_s = 0.0;
  Eigen::Vector2d J_mA = Eigen::Vector2d::Zero();     // mean currents
  PackedOptional<Eigen::Vector2d> sigma_J_mA;         // of the mean
  Eigen::Vector2d w_deg_h = Eigen::Vector2d::Zero();  // case rate (x, y) from At
  Eigen::Vector3d n_g = Eigen::Vector3d::Zero();      // load factor from At
  int start_index = 0;
  int rows = 0;  // measurement rows averaged
};

// Opposite positions a, c (indices into observations): same start, same group, phi differing by
// 180 deg. Its column of the seed's system is [J(a) - J(c); n(a) - n(c)] -> w(a) - w(c).
struct OppositePair {
  int a = 0, c = 0;
};

struct EightPositionProblem {
  std::string gyro;
  std::vector<PositionObservation> observations;
  std::vector<Label> starts;
  // The measurement set's rows each observation averaged, ascending: observation i's are
  // set_rows[set_rows_begin[i]] .. set_rows[set_rows_begin[i + 1] - 1].
  std::vector<int> set_rows, set_rows_begin;
  // Group 0: the theta whose spin axis is nearest the vertical (the seed's group 1: n ~ 0, it
  // determines K); group 1: the other (spin axis horizontal: determines Wn).
  std::array<double, 2> group_theta_deg{};
  std::array<std::vector<OppositePair>, 2> pairs;
  bool has_sigmas = false;
  // Covariance of the inputs of each start (2 per observation of the start, in the order of
  // `observations`: x, y), mA^2, when they are correlated (the drift's random walk inside a
  // start, dtg/estimators/consistency/drift_walk.h); absent: the observations' sigma_J,
  // independent. Starts are independent of each other either way.
  std::optional<std::vector<Eigen::MatrixXd>> start_covariance_mA2;
};

// Gyro ids in order of first appearance.
std::vector<std::string> GyroIds(const MeasurementSet& set);

// Each gyro's row indices into the set, gyros in order of first appearance: one pass over the
// rows, so that work per gyro stays linear in the set however many gyros it holds.
struct GyroRows {
  std::string gyro;
  std::vector<int> rows;
};
std::vector<GyroRows> RowsByGyro(const MeasurementSet& set);

// Throws dtg::Error (unanswerable, exit 3) naming the positions when the structure is missing:
// not exactly two theta groups, a position without its opposite in the same start, fewer than
// two pairs in a group.
EightPositionProblem BuildEightPositionProblem(const MeasurementSet& set, const std::string& gyro,
                                               const StandPassport& passport, const Site& site);
// The same from the gyro's rows (RowsByGyro).
EightPositionProblem BuildEightPositionProblem(const MeasurementSet& set, const GyroRows& gyro,
                                               const StandPassport& passport, const Site& site);

}  // namespace dtg

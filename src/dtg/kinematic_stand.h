// The kinematic model of a two-axis Geneva stand (docs/physics.md, section 9a): the physical
// error sources - base level, the frame axis, the frame's index error at each stop, the platform
// axis against the frame, the platform's index error at each stop, the gyro's mounting - composed
// exactly into the orientation error E (alpha, beta, gamma) of any position the drives can reach,
// and the minimal identifiable set of them that `passport estimate --model kinematic` fits.
//
//   At = M R3(phi + dphi_j) Q R1(theta + dtheta_i) U L R3(psi),  E = At (R3(phi) R1(theta)
//   R3(psi))^T L = R2(ly) R1(lx)   base level, base axes          U = R3(uz) R2(uy)  frame axis
//   (elev., az.) Q = R2(qy) R1(qx)   platform axis against frame    M = R3(mz) R2(my) R1(mx)
//   mounting
// E does not depend on psi: the stand's errors turn with its base, as the free model's labels
// shared across base azimuths assume.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

namespace dtg {

// How a passport describes the stand (docs/physics.md, 9 and 9a): free, three angles per
// position label; kinematic, the minimal identifiable set of the stand's error sources.
enum class StandModel { kFree, kKinematic };
// "free" or "kinematic".
const char* StandModelName(StandModel m);

// A stand position by its drives' stops: the label and the set angles (multiples of 45 deg).
struct StandStop {
  std::string label;
  double theta_deg = 0.0;
  double phi_deg = 0.0;
};

// The stop a set angle names: theta in (-180, 180], phi in [0, 360), both multiples of 45 deg.
// Throws dtg::Error (bad input, passport.stop) naming `where` when the angle is not a stop.
int FrameStop_deg(double theta_deg, const std::string& where);
int PlatformStop_deg(double phi_deg, const std::string& where);

struct KinematicStand {
  std::string stand;
  double base_level_x_rad = 0.0;          // tilt of the base about its x axis (the frame axis xi)
  double base_level_y_rad = 0.0;          // tilt of the base about its y axis
  double frame_axis_elevation_rad = 0.0;  // xi turned about the base's y axis
  double frame_axis_azimuth_rad = 0.0;    // xi turned about the base's z axis
  double platform_axis_x_rad = 0.0;       // the platform axis turned about the frame's x axis
  double platform_nonorthogonality_rad = 0.0;  // ... about the frame's y axis (not normal to xi)
  std::map<int, double> frame_index_rad;       // stop (deg) -> index error; a stop not listed: 0
  std::map<int, double> platform_index_rad;
  std::array<double, 3> mounting_rad{};  // the case against the platform, about x, y, z

  // The orientation error (alpha, beta, gamma), rad, of the position at (theta, phi): exact.
  Eigen::Vector3d AnglesAt(double theta_deg, double phi_deg) const;
};

// The minimal identifiable set for a set of visited stops (docs/physics.md, section 9a):
//   base_level_y     ly + uy (the two tilt the frame axis alike about base y)
//   frame_axis_azimuth  uz
//   platform_nonorthogonality  qy
//   frame_index[T]   per visited frame stop: dtheta_T + lx + qx (lx and qx turn every stop alike)
//   platform_index[P] per visited platform stop: dphi_P + mz (a rotation about case z)
// Left out, with the reason: the mounting tilt (mx, my) is a tilt common to every position, which
// each start's w0 absorbs; a common rotation about case z (mz, a common dphi) is the gauge, fixed
// by the fit. Values in rad.
struct KinematicParameterization {
  std::vector<int> frame_stops_deg, platform_stops_deg;
  std::vector<std::string> names;  // in the order of the parameter vector
  int size() const { return static_cast<int>(names.size()); }
  KinematicStand StandOf(const Eigen::VectorXd& p_rad) const;
  Eigen::VectorXd ParametersOf(const KinematicStand& stand) const;  // the reduction above
  // d(alpha, beta, gamma)/dp at p = 0 for each stop, 3 rows per stop (central differences of the
  // exact composition; the model is linear in p to second order in the angles).
  Eigen::MatrixXd Jacobian(const std::vector<StandStop>& stops) const;
};

KinematicParameterization MinimalKinematicSet(const std::vector<StandStop>& stops);

// dtg-stand-kinematic/1 (docs/formats.md): the physical error sources in arcsec, for the
// simulator's and the emulator's stand truth. Throws dtg::Error (bad input) with file:line:column.
KinematicStand ReadKinematicStandYaml(const std::string& path);
KinematicStand ParseKinematicStandYaml(const std::string& text, const std::string& source);

}  // namespace dtg

#include "dtg/kinematic_stand.h"

#include <cmath>

#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/input_file.h"
#include "dtg/rotations.h"
#include "dtg/text_number.h"
#include "dtg/units.h"
#include "dtg/yaml_util.h"

namespace dtg {

namespace {

// A set angle within 1e-6 deg of a multiple of 45 deg is that stop (plans write 0, 45, 90, ...).
int StopOf(double angle_deg, double lowest_deg, const char* axis, const std::string& where) {
  if (!std::isfinite(angle_deg)) ThrowBadInput("passport.stop", where + ": angle not finite");
  double a = std::fmod(angle_deg - lowest_deg, 360.0);
  if (a < 0) a += 360.0;
  a += lowest_deg;
  const double k = std::round(a / 45.0);
  if (std::fabs(a - 45.0 * k) > 1e-6)
    ThrowBadInput("passport.stop", where + ": " + axis + " " + FormatDouble(angle_deg) +
                                       " deg is not a stop of the Geneva drive (a multiple of "
                                       "45 deg); a kinematic passport predicts stops only");
  int stop = static_cast<int>(45 * k);
  if (stop == static_cast<int>(lowest_deg) && lowest_deg < 0) stop += 360;  // -180 -> 180
  return stop;
}

}  // namespace

const char* StandModelName(StandModel m) { return m == StandModel::kFree ? "free" : "kinematic"; }

int FrameStop_deg(double theta_deg, const std::string& where) {
  return StopOf(theta_deg, -180.0, "theta", where);
}

int PlatformStop_deg(double phi_deg, const std::string& where) {
  const int stop = StopOf(phi_deg, 0.0, "phi", where);
  return stop == 360 ? 0 : stop;
}

Eigen::Vector3d KinematicStand::AnglesAt(double theta_deg, double phi_deg) const {
  const int ts = FrameStop_deg(theta_deg, "kinematic stand");
  const int ps = PlatformStop_deg(phi_deg, "kinematic stand");
  auto index = [](const std::map<int, double>& m, int stop) {
    const auto it = m.find(stop);
    return it == m.end() ? 0.0 : it->second;
  };
  const double theta = theta_deg * kDegToRad, phi = phi_deg * kDegToRad;
  const Mat3<double> L = R2(base_level_y_rad) * R1(base_level_x_rad);
  const Mat3<double> U = R3(frame_axis_azimuth_rad) * R2(frame_axis_elevation_rad);
  const Mat3<double> Q = R2(platform_nonorthogonality_rad) * R1(platform_axis_x_rad);
  const Mat3<double> M = R3(mounting_rad[2]) * R2(mounting_rad[1]) * R1(mounting_rad[0]);
  const Mat3<double> actual = M * R3(phi + index(platform_index_rad, ps)) * Q *
                              R1(theta + index(frame_index_rad, ts)) * U * L;
  return OrientationAngles(actual * SetPosition(theta, phi).transpose());
}

KinematicParameterization MinimalKinematicSet(const std::vector<StandStop>& stops) {
  std::map<int, bool> frames, platforms;
  for (const StandStop& s : stops) {
    frames[FrameStop_deg(s.theta_deg, "position " + s.label)] = true;
    platforms[PlatformStop_deg(s.phi_deg, "position " + s.label)] = true;
  }
  KinematicParameterization k;
  k.names = {"base_level_y", "frame_axis_azimuth", "platform_nonorthogonality"};
  for (const auto& [stop, _] : frames) {
    k.frame_stops_deg.push_back(stop);
    k.names.push_back("frame_index[" + std::to_string(stop) + "]");
  }
  for (const auto& [stop, _] : platforms) {
    k.platform_stops_deg.push_back(stop);
    k.names.push_back("platform_index[" + std::to_string(stop) + "]");
  }
  return k;
}

KinematicStand KinematicParameterization::StandOf(const Eigen::VectorXd& p) const {
  KinematicStand s;
  s.base_level_y_rad = p[0];
  s.frame_axis_azimuth_rad = p[1];
  s.platform_nonorthogonality_rad = p[2];
  int i = 3;
  for (int stop : frame_stops_deg) s.frame_index_rad[stop] = p[i++];
  for (int stop : platform_stops_deg) s.platform_index_rad[stop] = p[i++];
  return s;
}

Eigen::VectorXd KinematicParameterization::ParametersOf(const KinematicStand& s) const {
  Eigen::VectorXd p(size());
  p[0] = s.base_level_y_rad + s.frame_axis_elevation_rad;
  p[1] = s.frame_axis_azimuth_rad;
  p[2] = s.platform_nonorthogonality_rad;
  auto index = [](const std::map<int, double>& m, int stop) {
    const auto it = m.find(stop);
    return it == m.end() ? 0.0 : it->second;
  };
  int i = 3;
  for (int stop : frame_stops_deg)
    p[i++] = index(s.frame_index_rad, stop) + s.base_level_x_rad + s.platform_axis_x_rad;
  for (int stop : platform_stops_deg)
    p[i++] = index(s.platform_index_rad, stop) + s.mounting_rad[2];
  return p;
}

Eigen::MatrixXd KinematicParameterization::Jacobian(const std::vector<StandStop>& stops) const {
  // 1e-6 rad: the central difference's truncation (~h^2 times the second derivative, O(1)) is
  // 1e-12, its round-off 1e-16 / h = 1e-10: both far below any angle the fit resolves.
  constexpr double h = 1e-6;
  Eigen::MatrixXd H(3 * static_cast<int>(stops.size()), size());
  for (int k = 0; k < size(); ++k) {
    Eigen::VectorXd dp = Eigen::VectorXd::Zero(size());
    dp[k] = h;
    const KinematicStand plus = StandOf(dp), minus = StandOf(-dp);
    for (size_t i = 0; i < stops.size(); ++i)
      H.block<3, 1>(3 * static_cast<int>(i), k) =
          (plus.AnglesAt(stops[i].theta_deg, stops[i].phi_deg) -
           minus.AnglesAt(stops[i].theta_deg, stops[i].phi_deg)) /
          (2 * h);
  }
  return H;
}

namespace {

// 1 deg: beyond it a stand is not "an error of a set position" but a wrong build, and the
// small-angle gauge and absorption arguments of physics.md section 9a no longer hold.
constexpr double kMaxKinematicAngle_arcsec = 3600.0;

double Arcsec(const YAML::Node& n, const std::string& path, const std::string& what) {
  const std::optional<double> v = n.IsScalar() ? ParseFiniteDouble(n.Scalar()) : std::nullopt;
  if (!v) ThrowBadInput("stand.value", YamlAt(path, n) + ": " + what + " must be a finite number");
  if (std::fabs(*v) > kMaxKinematicAngle_arcsec)
    ThrowBadInput("stand.range", YamlAt(path, n) + ": " + what + " " + n.Scalar() +
                                     " arcsec is beyond +-3600 arcsec (1 deg)");
  return *v * kArcsecToRad;
}

void Pair(const YAML::Node& n, const std::string& path, const char* key, int size, double* out[]) {
  if (!n) return;
  if (!n.IsSequence() || static_cast<int>(n.size()) != size)
    ThrowBadInput("stand.schema", YamlAt(path, n) + ": " + key + " must be a list of " +
                                      std::to_string(size) + " numbers (arcsec)");
  for (int i = 0; i < size; ++i)
    *out[i] = Arcsec(n[i], path, std::string(key) + "[" + std::to_string(i) + "]");
}

void Stops(const YAML::Node& n, const std::string& path, const char* key, bool frame,
           std::map<int, double>* out) {
  if (!n) return;
  if (!n.IsMap())
    ThrowBadInput("stand.schema", YamlAt(path, n) + ": " + key +
                                      " must map stops (deg, multiples of 45) to arcsec");
  for (const auto& kv : n) {
    const std::optional<double> deg =
        kv.first.IsScalar() ? ParseFiniteDouble(kv.first.Scalar()) : std::nullopt;
    if (!deg) ThrowBadInput("stand.schema", YamlAt(path, kv.first) + ": a stop must be a number");
    const std::string where = YamlAt(path, kv.first);
    const int stop = frame ? FrameStop_deg(*deg, where) : PlatformStop_deg(*deg, where);
    if (out->count(stop))
      ThrowBadInput("stand.duplicate", where + ": stop " + std::to_string(stop) + " given twice");
    (*out)[stop] = Arcsec(kv.second, path, std::string(key) + "[" + kv.first.Scalar() + "]");
  }
}

KinematicStand ReadRoot(const YAML::Node& root, const std::string& path) {
  if (!root.IsMap()) ThrowBadInput("stand.syntax", path + ": expected a mapping");
  if (!root["format"] || !root["format"].IsScalar() ||
      root["format"].Scalar() != "dtg-stand-kinematic/1")
    ThrowBadInput("stand.format", path + ": \"format\" must be \"dtg-stand-kinematic/1\"");
  static const char* const kKeys[] = {"format",
                                      "stand",
                                      "base_level_arcsec",
                                      "frame_axis_arcsec",
                                      "platform_axis_arcsec",
                                      "frame_index_arcsec",
                                      "platform_index_arcsec",
                                      "mounting_arcsec"};
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "(not a scalar)";
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known)
      ThrowBadInput("stand.key", YamlAt(path, kv.first) + ": unknown key '" + Excerpt(key) +
                                     "' (expected stand, base_level_arcsec, frame_axis_arcsec, "
                                     "platform_axis_arcsec, frame_index_arcsec, "
                                     "platform_index_arcsec, mounting_arcsec)");
  }
  KinematicStand s;
  if (root["stand"]) {
    if (!root["stand"].IsScalar())
      ThrowBadInput("stand.schema", YamlAt(path, root["stand"]) + ": stand must be text");
    s.stand = root["stand"].Scalar();
  }
  double* level[] = {&s.base_level_x_rad, &s.base_level_y_rad};
  Pair(root["base_level_arcsec"], path, "base_level_arcsec", 2, level);
  double* axis[] = {&s.frame_axis_elevation_rad, &s.frame_axis_azimuth_rad};
  Pair(root["frame_axis_arcsec"], path, "frame_axis_arcsec", 2, axis);
  double* platform[] = {&s.platform_axis_x_rad, &s.platform_nonorthogonality_rad};
  Pair(root["platform_axis_arcsec"], path, "platform_axis_arcsec", 2, platform);
  double* mount[] = {&s.mounting_rad[0], &s.mounting_rad[1], &s.mounting_rad[2]};
  Pair(root["mounting_arcsec"], path, "mounting_arcsec", 3, mount);
  Stops(root["frame_index_arcsec"], path, "frame_index_arcsec", true, &s.frame_index_rad);
  Stops(root["platform_index_arcsec"], path, "platform_index_arcsec", false, &s.platform_index_rad);
  return s;
}

}  // namespace

KinematicStand ReadKinematicStandYaml(const std::string& path) {
  return ParseKinematicStandYaml(ReadInputFile(path, kStandInput), path);
}

KinematicStand ParseKinematicStandYaml(const std::string& text, const std::string& source) {
  RefuseOtherKind("stand.format", source, text, {"dtg-stand-kinematic/1"});
  const YAML::Node root = LoadConfigYaml(text, source, "stand");
  try {
    return ReadRoot(root, source);
  } catch (const YAML::Exception& e) {
    ThrowBadInput("stand.schema", source + ":" + std::to_string(e.mark.line + 1) + ":" +
                                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

}  // namespace dtg

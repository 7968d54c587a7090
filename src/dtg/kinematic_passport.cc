#include "dtg/kinematic_passport.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/input_file.h"
#include "dtg/json_util.h"
#include "dtg/units.h"

namespace dtg {

namespace {

constexpr double kMaxAngle_arcsec = 3600.0;  // as dtg-stand-kinematic/1 (kinematic_stand.cc)
const char* const kFixedNames[3] = {"base_level_y", "frame_axis_azimuth",
                                    "platform_nonorthogonality"};

// "frame_index[90]" -> 90 (frame) ; returns false when `name` is not an index parameter.
bool IndexStop(const std::string& name, const std::string& prefix, int* stop) {
  if (name.rfind(prefix + "[", 0) != 0 || name.back() != ']') return false;
  const std::string digits = name.substr(prefix.size() + 1, name.size() - prefix.size() - 2);
  try {
    size_t used = 0;
    *stop = std::stoi(digits, &used);
    return used == digits.size();
  } catch (const std::exception&) {
    return false;
  }
}

nlohmann::ordered_json PhysicalJson(const KinematicStand& s) {
  auto as = [](double rad) { return rad * kRadToArcsec; };
  nlohmann::ordered_json j;
  j["base_level_arcsec"] = {as(s.base_level_x_rad), as(s.base_level_y_rad)};
  j["frame_axis_arcsec"] = {as(s.frame_axis_elevation_rad), as(s.frame_axis_azimuth_rad)};
  j["platform_axis_arcsec"] = {as(s.platform_axis_x_rad), as(s.platform_nonorthogonality_rad)};
  nlohmann::ordered_json f = nlohmann::ordered_json::object(), p = f;
  for (const auto& [stop, v] : s.frame_index_rad) f[std::to_string(stop)] = as(v);
  for (const auto& [stop, v] : s.platform_index_rad) p[std::to_string(stop)] = as(v);
  j["frame_index_arcsec"] = f;
  j["platform_index_arcsec"] = p;
  j["mounting_arcsec"] = {as(s.mounting_rad[0]), as(s.mounting_rad[1]), as(s.mounting_rad[2])};
  return j;
}

// The physical sources as PhysicalJson writes them (a stand truth's, in a truth JSON): the same
// document as dtg-stand-kinematic/1, read by its own reader.
KinematicStand PhysicalFromJson(const nlohmann::json& j, const std::string& where) {
  nlohmann::json doc = j;
  doc["format"] = "dtg-stand-kinematic/1";
  return ParseKinematicStandYaml(doc.dump(), where);
}

}  // namespace

KinematicPassportModel KinematicModelFromJson(const nlohmann::json& k, const std::string& path) {
  const std::string where = path + ": /kinematic";
  if (!k.is_object() || !k.contains("parameters") || !k["parameters"].is_array())
    ThrowBadInput("passport.schema", where + ": expected {\"parameters\": [...], ...}");
  KinematicPassportModel m;
  const nlohmann::json& ps = k["parameters"];
  const int n = static_cast<int>(ps.size());
  m.values_rad = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd sigma = Eigen::VectorXd::Zero(n);
  std::set<std::string> seen;
  for (int i = 0; i < n; ++i) {
    const std::string at = where + "/parameters/" + std::to_string(i);
    if (!ps[i].is_object() || !ps[i].contains("name") || !ps[i]["name"].is_string())
      ThrowBadInput("passport.schema", at + ": expected {\"name\", \"value_arcsec\", ...}");
    const std::string name = ps[i]["name"].get<std::string>();
    if (!seen.insert(name).second)
      ThrowBadInput("passport.schema", at + ": parameter '" + Excerpt(name) + "' given twice");
    int stop = 0;
    if (i < 3) {
      if (name != kFixedNames[i])
        ThrowBadInput("passport.schema",
                      at + ": expected \"" + std::string(kFixedNames[i]) + "\" here");
    } else if (IndexStop(name, "frame_index", &stop)) {
      m.parameterization.frame_stops_deg.push_back(FrameStop_deg(stop, at));
    } else if (IndexStop(name, "platform_index", &stop)) {
      m.parameterization.platform_stops_deg.push_back(PlatformStop_deg(stop, at));
    } else {
      ThrowBadInput("passport.schema",
                    at + ": unknown parameter '" + Excerpt(name) +
                        "' (expected frame_index[STOP] or platform_index[STOP] after the first "
                        "three)");
    }
    m.parameterization.names.push_back(name);
    const double v = JsonNumber(ps[i], "value_arcsec", at, "passport.value");
    if (std::fabs(v) > kMaxAngle_arcsec)
      ThrowBadInput("passport.range", at + "/value_arcsec: beyond +-3600 arcsec (1 deg)");
    m.values_rad[i] = v * kArcsecToRad;
    if (ps[i].contains("sigma_arcsec"))
      sigma[i] = JsonNumber(ps[i], "sigma_arcsec", at, "passport.value");
  }
  // Frame stops first, then platform stops, as MinimalKinematicSet writes them.
  const auto& names = m.parameterization.names;
  for (int i = 4; i < n; ++i)
    if (names[i].rfind("frame_index", 0) == 0 && names[i - 1].rfind("platform_index", 0) == 0)
      ThrowBadInput("passport.schema", where + "/parameters/" + std::to_string(i) +
                                           ": frame_index parameters come before platform_index");
  if (k.contains("covariance")) {
    const nlohmann::json& c = k["covariance"];
    if (!c.is_object() || c.value("unit", std::string()) != "arcsec^2" || !c.contains("matrix") ||
        !c["matrix"].is_array() || static_cast<int>(c["matrix"].size()) != n)
      ThrowBadInput("passport.schema", where +
                                           "/covariance: expected {\"unit\": \"arcsec^2\", "
                                           "\"matrix\": [" +
                                           std::to_string(n) + " rows]}");
    Eigen::MatrixXd C(n, n);
    for (int r = 0; r < n; ++r) {
      const nlohmann::json& row = c["matrix"][r];
      if (!row.is_array() || static_cast<int>(row.size()) != n)
        ThrowBadInput("passport.schema", where + "/covariance/matrix/" + std::to_string(r) +
                                             ": expected " + std::to_string(n) + " numbers");
      for (int col = 0; col < n; ++col) {
        if (!row[col].is_number() || !std::isfinite(row[col].get<double>()))
          ThrowBadInput("passport.value", where + "/covariance/matrix/" + std::to_string(r) + "/" +
                                              std::to_string(col) + ": not a finite number");
        C(r, col) = row[col].get<double>() * kArcsecToRad * kArcsecToRad;
      }
    }
    if ((C - C.transpose()).norm() > 1e-9 * C.norm())
      ThrowBadInput("passport.value", where + "/covariance/matrix: not symmetric");
    C = 0.5 * (C + C.transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
    if (eig.eigenvalues().minCoeff() < -1e-9 * std::max(eig.eigenvalues().maxCoeff(), 0.0))
      ThrowBadInput("passport.value", where + "/covariance/matrix: not positive semi-definite");
    m.covariance_rad2 = C;
  }
  if (k.contains("unvisited_index")) {
    const double s = JsonNumber(k["unvisited_index"], "sigma_arcsec", where + "/unvisited_index",
                                "passport.value");
    if (!(s >= 0.0 && s <= kMaxAngle_arcsec))
      ThrowBadInput("passport.range",
                    where + "/unvisited_index/sigma_arcsec: must lie in [0, 3600]");
    m.unvisited_index_sigma_rad = s * kArcsecToRad;
  }
  if (n == 0 && k.contains("physical")) {  // a stand truth: its sources, exact
    m.stand = PhysicalFromJson(k["physical"], where + "/physical");
    return m;
  }
  if (n < 3) ThrowBadInput("passport.schema", where + "/parameters: expected at least the first 3");
  m.stand = m.parameterization.StandOf(m.values_rad);
  return m;
}

nlohmann::ordered_json KinematicModelJson(const KinematicPassportModel& m) {
  nlohmann::ordered_json k;
  nlohmann::ordered_json ps = nlohmann::ordered_json::array();
  const bool cov = m.covariance_rad2.size() > 0;
  for (int i = 0; i < m.parameterization.size(); ++i) {
    nlohmann::ordered_json p;
    p["name"] = m.parameterization.names[i];
    p["value_arcsec"] = m.values_rad[i] * kRadToArcsec;
    if (cov) p["sigma_arcsec"] = std::sqrt(std::max(0.0, m.covariance_rad2(i, i))) * kRadToArcsec;
    ps.push_back(p);
  }
  k["parameters"] = ps;
  if (cov) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int r = 0; r < m.covariance_rad2.rows(); ++r) {
      nlohmann::ordered_json row = nlohmann::ordered_json::array();
      for (int c = 0; c < m.covariance_rad2.cols(); ++c)
        row.push_back(m.covariance_rad2(r, c) * kRadToArcsec * kRadToArcsec);
      rows.push_back(row);
    }
    k["covariance"] = {{"unit", "arcsec^2"}, {"matrix", rows}};
  }
  k["unvisited_index"] = {
      {"value_arcsec", 0.0},
      {"sigma_arcsec", m.unvisited_index_sigma_rad * kRadToArcsec},
      {"assumption",
       "the index error of a stop not in parameters is the mean of its drive's estimated "
       "ones (what every stop shares) plus its own part, taken as 0 with this 1-sigma"}};
  k["physical"] = PhysicalJson(m.stand);
  k["gauge"] = "mean gamma over the source positions = 0 (a common rotation about case z)";
  k["absorbed"] =
      "mounting tilt (common to every position: each start's w0); base level about xi and the "
      "platform axis about the frame's x (in every frame_index); frame axis elevation (in "
      "base_level_y); mounting about z (in every platform_index)";
  return k;
}

namespace {

// The estimated set extended to the stops of `stops` it never visited. An unvisited stop's index
// error is the mean of its drive's estimated ones (what every stop shares: the base level about
// xi and the platform axis about x for the frame, the mounting about z for the platform) plus its
// own part, 0 with the assumption's sigma u, independent of the rest: ext = T [p; u], so
// values T [p; 0] and covariance T blockdiag(Cov, u^2 I) T^T.
struct ExtendedSet {
  KinematicParameterization parameterization;
  Eigen::VectorXd values_rad;
  Eigen::MatrixXd covariance_rad2;
};

ExtendedSet Extend(const KinematicPassportModel& m, const std::vector<StandStop>& stops,
                   const std::string& source) {
  const KinematicParameterization& k = m.parameterization;
  std::vector<int> frames = k.frame_stops_deg, platforms = k.platform_stops_deg;
  std::vector<int> new_frames, new_platforms;
  for (const StandStop& s : stops) {
    const int f = FrameStop_deg(s.theta_deg, source), p = PlatformStop_deg(s.phi_deg, source);
    if (std::find(frames.begin(), frames.end(), f) == frames.end()) {
      frames.push_back(f);
      new_frames.push_back(f);
    }
    if (std::find(platforms.begin(), platforms.end(), p) == platforms.end()) {
      platforms.push_back(p);
      new_platforms.push_back(p);
    }
  }
  ExtendedSet e;
  e.parameterization.frame_stops_deg = frames;
  e.parameterization.platform_stops_deg = platforms;
  e.parameterization.names = {kFixedNames[0], kFixedNames[1], kFixedNames[2]};
  for (int f : frames) e.parameterization.names.push_back("frame_index[" + std::to_string(f) + "]");
  for (int p : platforms)
    e.parameterization.names.push_back("platform_index[" + std::to_string(p) + "]");
  const int known = k.size(), fk = static_cast<int>(k.frame_stops_deg.size());
  const int pk = known - 3 - fk, fn = static_cast<int>(new_frames.size());
  const int pn = static_cast<int>(new_platforms.size()), n = e.parameterization.size();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, known + fn + pn);
  for (int i = 0; i < 3 + fk; ++i) T(i, i) = 1.0;  // fixed, known frames
  for (int j = 0; j < fn; ++j) {                   // new frames
    for (int i = 3; i < 3 + fk; ++i) T(3 + fk + j, i) = 1.0 / fk;
    T(3 + fk + j, known + j) = 1.0;
  }
  for (int j = 0; j < pk; ++j) T(3 + fk + fn + j, 3 + fk + j) = 1.0;  // known platforms
  for (int j = 0; j < pn; ++j) {                                      // new platforms
    for (int i = 3 + fk; i < known; ++i) T(3 + fk + fn + pk + j, i) = 1.0 / pk;
    T(3 + fk + fn + pk + j, known + fn + j) = 1.0;
  }
  Eigen::VectorXd v = Eigen::VectorXd::Zero(known + fn + pn);
  v.head(known) = m.values_rad;
  e.values_rad = T * v;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(known + fn + pn, known + fn + pn);
  if (m.covariance_rad2.size() > 0) C.topLeftCorner(known, known) = m.covariance_rad2;
  const double u2 = m.unvisited_index_sigma_rad * m.unvisited_index_sigma_rad;
  for (int j = known; j < known + fn + pn; ++j) C(j, j) = u2;
  e.covariance_rad2 = T * C * T.transpose();
  return e;
}

}  // namespace

StandPassport PassportForFit(const StandPassport& passport, const std::vector<StandStop>& stops,
                             bool angles_estimated, const std::string& source) {
  if (angles_estimated && !passport.kinematic) return passport;
  return PassportAtPositions(passport, stops, source);
}

StandPassport PassportAtPositions(const StandPassport& passport,
                                  const std::vector<StandStop>& stops, const std::string& source) {
  if (!passport.kinematic) {
    std::vector<std::string> labels;
    for (const StandStop& s : stops) labels.push_back(s.label);
    CheckPassportCovers(passport, labels, source);
    return passport;
  }
  const KinematicPassportModel& m = *passport.kinematic;
  StandPassport out = passport;
  out.positions.clear();
  out.covariance_labels.clear();
  out.covariance_rad2.resize(0, 0);
  std::vector<StandStop> unique;
  for (const StandStop& s : stops) {
    const std::string where = source + ": position " + s.label;
    FrameStop_deg(s.theta_deg, where);
    PlatformStop_deg(s.phi_deg, where);
    if (std::none_of(unique.begin(), unique.end(),
                     [&](const StandStop& u) { return u.label == s.label; }))
      unique.push_back(s);
  }
  if (m.parameterization.size() == 0) {  // a stand truth: its sources, exact, no uncertainty
    for (const StandStop& s : unique) {
      const Eigen::Vector3d a = m.stand.AnglesAt(s.theta_deg, s.phi_deg);
      out.positions[s.label].angles_rad = {a[0], a[1], a[2]};
    }
    return out;
  }
  const ExtendedSet e = Extend(m, unique, source);
  const KinematicStand stand = e.parameterization.StandOf(e.values_rad);
  for (const StandStop& s : unique) {
    const Eigen::Vector3d a = stand.AnglesAt(s.theta_deg, s.phi_deg);
    out.positions[s.label].angles_rad = {a[0], a[1], a[2]};
  }
  if (m.covariance_rad2.size() == 0) return out;
  const Eigen::MatrixXd H = e.parameterization.Jacobian(unique);
  out.covariance_rad2 = H * e.covariance_rad2 * H.transpose();
  for (size_t i = 0; i < unique.size(); ++i) {
    out.covariance_labels.push_back(unique[i].label);
    for (int k = 0; k < 3; ++k) {
      const double v = out.covariance_rad2(3 * int(i) + k, 3 * int(i) + k);
      if (v > 0) out.positions[unique[i].label].sigma_rad[k] = std::sqrt(v);
    }
  }
  return out;
}

StandPassport ReadStandFile(const std::string& path) {
  // A passport (JSON) or a stand truth (YAML): the content says which, else the extension does.
  const std::string ext = std::filesystem::path(path).extension().string();
  const bool yaml_name = ext == ".yaml" || ext == ".yml";
  const std::string text = ReadInputFile(path, yaml_name ? kStandInput : kPassportInput);
  const FileKind kind = SniffFileKind(text);
  RefuseOtherKind(yaml_name ? "stand.format" : "passport.format", path, kind,
                  {"dtg-stand-passport/1", "dtg-stand-kinematic/1"});
  if (kind.tag.empty() ? !yaml_name : kind.tag == "dtg-stand-passport/1")
    return ParsePassportJson(text, path);
  StandPassport p;
  p.model = "kinematic";
  KinematicPassportModel m;
  m.stand = ParseKinematicStandYaml(text, path);
  p.stand = m.stand.stand;
  p.kinematic = m;
  return p;
}

}  // namespace dtg

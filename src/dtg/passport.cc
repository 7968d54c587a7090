#include "dtg/passport.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/json_util.h"
#include "dtg/kinematic_passport.h"
#include "dtg/text_number.h"
#include "dtg/units.h"

namespace dtg {

namespace {
constexpr double kMaxPassportAngle_deg = 30.0;
constexpr double kMinSigma_deg = 1e-9;
const char* const kAngleKeys[3] = {"alpha_deg", "beta_deg", "gamma_deg"};
const char* const kSigmaKeys[3] = {"sigma_alpha_deg", "sigma_beta_deg", "sigma_gamma_deg"};
}  // namespace

std::array<double, 3> StandPassport::AnglesRad(const std::string& label) const {
  const auto it = positions.find(label);
  return it == positions.end() ? std::array<double, 3>{0.0, 0.0, 0.0} : it->second.angles_rad;
}

Eigen::MatrixXd StandPassport::CovarianceOf(const std::vector<std::string>& labels) const {
  const int n = static_cast<int>(labels.size());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  std::map<std::string, int> row;
  for (size_t i = 0; i < covariance_labels.size(); ++i) row[covariance_labels[i]] = 3 * int(i);
  for (int a = 0; a < n; ++a) {
    const auto ra = row.find(labels[a]);
    if (HasCovariance() && ra != row.end()) {
      for (int b = 0; b < n; ++b) {
        const auto rb = row.find(labels[b]);
        if (rb != row.end())
          C.block<3, 3>(3 * a, 3 * b) = covariance_rad2.block<3, 3>(ra->second, rb->second);
      }
      continue;
    }
    const auto e = positions.find(labels[a]);
    if (e == positions.end()) continue;
    for (int k = 0; k < 3; ++k)
      if (e->second.sigma_rad[k])
        C(3 * a + k, 3 * a + k) = *e->second.sigma_rad[k] * *e->second.sigma_rad[k];
  }
  return C;
}

void CheckPassportCovers(const StandPassport& passport, const std::vector<std::string>& labels,
                         const std::string& source) {
  if (passport.positions.empty()) return;
  for (const std::string& label : labels)
    if (!passport.positions.count(label)) {
      std::string listed;
      for (const auto& [l, e] : passport.positions) listed += (listed.empty() ? "" : ", ") + l;
      ThrowBadInput("passport.missing-position",
                    source + ": the passport does not describe position '" + Excerpt(label) +
                        "' of the measurements (it lists " + listed +
                        "); a free passport must list every position it is used for (an ideal "
                        "one with zeros)");
    }
}

namespace {
// /covariance: {"parameters": ["1A.alpha_deg", ...], "unit": "deg^2", "matrix": [[...], ...]},
// three parameters per position in the order alpha, beta, gamma, every position listed.
void ReadCovariance(const nlohmann::json& c, const std::string& path, StandPassport* p) {
  const std::string where = path + ": /covariance";
  if (!c.is_object() || !c.contains("parameters") || !c["parameters"].is_array() ||
      !c.contains("matrix") || !c["matrix"].is_array())
    ThrowBadInput("passport.schema",
                  where + ": expected {\"parameters\": [...], \"matrix\": [[...]]}");
  if (c.value("unit", std::string("deg^2")) != "deg^2")
    ThrowBadInput("passport.schema", where + "/unit: expected \"deg^2\"");
  const nlohmann::json& names = c["parameters"];
  const int n = static_cast<int>(names.size());
  if (n % 3 != 0 || n == 0)
    ThrowBadInput("passport.schema",
                  where + "/parameters: expected 3 per position (alpha, beta, gamma)");
  for (int i = 0; i < n; i += 3) {
    if (!names[i].is_string())
      ThrowBadInput("passport.schema",
                    where + "/parameters/" + std::to_string(i) + ": expected a string");
    const std::string name = names[i].get<std::string>();
    const std::string label = name.substr(0, name.rfind('.'));
    for (int k = 0; k < 3; ++k)
      if (!names[i + k].is_string() || names[i + k] != label + "." + kAngleKeys[k])
        ThrowBadInput("passport.schema", where + "/parameters/" + std::to_string(i + k) +
                                             ": expected \"" + label + "." + kAngleKeys[k] + "\"");
    if (!p->positions.count(label))
      ThrowBadInput("passport.schema", where + "/parameters/" + std::to_string(i) + ": position '" +
                                           label + "' is not in /positions");
    p->covariance_labels.push_back(label);
  }
  const nlohmann::json& m = c["matrix"];
  if (static_cast<int>(m.size()) != n)
    ThrowBadInput("passport.schema", where + "/matrix: expected " + std::to_string(n) + " rows");
  Eigen::MatrixXd C(n, n);
  constexpr double kDeg2ToRad2 = kDegToRad * kDegToRad;
  for (int r = 0; r < n; ++r) {
    if (!m[r].is_array() || static_cast<int>(m[r].size()) != n)
      ThrowBadInput("passport.schema", where + "/matrix/" + std::to_string(r) + ": expected " +
                                           std::to_string(n) + " numbers");
    for (int k = 0; k < n; ++k) {
      if (!m[r][k].is_number() || !std::isfinite(m[r][k].get<double>()))
        ThrowBadInput("passport.value", where + "/matrix/" + std::to_string(r) + "/" +
                                            std::to_string(k) + ": expected a finite number");
      C(r, k) = m[r][k].get<double>() * kDeg2ToRad2;
    }
  }
  if (!C.isApprox(C.transpose(), 1e-9) && (C - C.transpose()).norm() > 1e-12 * C.norm())
    ThrowBadInput("passport.value", where + "/matrix: not symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (C + C.transpose()));
  if (eig.eigenvalues().minCoeff() < -1e-9 * std::max(eig.eigenvalues().maxCoeff(), 0.0))
    ThrowBadInput("passport.value", where + "/matrix: not positive semi-definite");
  p->covariance_rad2 = 0.5 * (C + C.transpose());
}

StandPassport PassportFromJson(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object()) ThrowBadInput("passport.schema", path + ": expected a JSON object");
  RefuseOtherKind("passport.format", path, JsonFileKind(j), {"dtg-stand-passport/1"});
  if (!j.contains("format") || j["format"] != "dtg-stand-passport/1")
    ThrowBadInput("passport.format", path + ": \"format\" must be \"dtg-stand-passport/1\"");
  StandPassport p;
  if (j.contains("stand")) {
    if (!j["stand"].is_string())
      ThrowBadInput("passport.schema", path + ": /stand: expected a string");
    p.stand = j["stand"].get<std::string>();
  }
  if (j.contains("model")) {
    if (!j["model"].is_string() || (j["model"] != "free" && j["model"] != "kinematic"))
      ThrowBadInput("passport.model", path +
                                          ": /model: expected \"free\" (angles per position "
                                          "label) or \"kinematic\" (the stand's error sources)");
    p.model = j["model"].get<std::string>();
  }
  if (j.contains("estimation")) {
    if (!j["estimation"].is_object())
      ThrowBadInput("passport.schema", path + ": /estimation: expected an object");
    p.estimation = j["estimation"];
  }
  if (p.model == "kinematic") {
    // The positions a kinematic passport lists are its predictions at the source positions, for
    // a reader; every use predicts the positions at hand from the model (PassportAtPositions).
    if (!j.contains("kinematic"))
      ThrowBadInput("passport.schema", path + ": /kinematic: required with model \"kinematic\"");
    p.kinematic = KinematicModelFromJson(j["kinematic"], path);
    return p;
  }
  if (!j.contains("positions") || !j["positions"].is_object())
    ThrowBadInput("passport.schema", path + ": /positions: expected an object of position labels");
  for (const auto& [label, e] : j["positions"].items()) {
    const std::string where = path + ": /positions/" + label;
    if (!e.is_object()) ThrowBadInput("passport.schema", where + ": expected an object");
    for (const auto& [key, v] : e.items()) {
      bool known = false;
      for (int k = 0; k < 3; ++k) known = known || key == kAngleKeys[k] || key == kSigmaKeys[k];
      if (!known)
        ThrowBadInput("passport.schema", where + "/" + key +
                                             ": unknown key (expected alpha_deg, beta_deg, "
                                             "gamma_deg and optional sigma_*_deg)");
    }
    PassportEntry entry;
    for (int k = 0; k < 3; ++k) {
      const double a = JsonNumber(e, kAngleKeys[k], where, "passport.value");
      if (std::fabs(a) > kMaxPassportAngle_deg)
        ThrowBadInput("passport.range", where + "/" + kAngleKeys[k] + ": " + FormatDouble(a) +
                                            " deg is beyond +-30 deg");
      entry.angles_rad[k] = a * kDegToRad;
      if (e.contains(kSigmaKeys[k])) {
        const double s = JsonNumber(e, kSigmaKeys[k], where, "passport.value");
        // Above 30 deg a prior says nothing about an angle limited to +-30 deg; below 1e-9 deg
        // (4 microarcsec) its weight overflows the fit.
        if (!(s >= kMinSigma_deg && s <= kMaxPassportAngle_deg))
          ThrowBadInput("passport.range",
                        where + "/" + kSigmaKeys[k] + ": must be positive, in [1e-9, 30] deg");
        entry.sigma_rad[k] = s * kDegToRad;
      }
    }
    p.positions[label] = entry;
  }
  if (j.contains("covariance")) ReadCovariance(j["covariance"], path, &p);
  return p;
}
}  // namespace

StandPassport ReadPassportJson(const std::string& path) {
  return PassportFromJson(ReadJsonFileOfKind(path, kPassportInput, {"dtg-stand-passport/1"}), path);
}

StandPassport ParsePassportJson(const std::string& text, const std::string& source) {
  return PassportFromJson(ParseJsonText(text, source, "passport"), source);
}

std::string FormatPassportJson(const StandPassport& passport) {
  nlohmann::ordered_json j;
  j["format"] = "dtg-stand-passport/1";
  j["stand"] = passport.stand;
  j["model"] = passport.model;
  nlohmann::ordered_json pos = nlohmann::ordered_json::object();
  for (const auto& [label, e] : passport.positions) {
    nlohmann::ordered_json o;
    for (int k = 0; k < 3; ++k) o[kAngleKeys[k]] = e.angles_rad[k] * kRadToDeg;
    for (int k = 0; k < 3; ++k)
      if (e.sigma_rad[k]) o[kSigmaKeys[k]] = *e.sigma_rad[k] * kRadToDeg;
    pos[label] = o;
  }
  j["positions"] = pos;
  if (passport.kinematic) j["kinematic"] = KinematicModelJson(*passport.kinematic);
  if (passport.HasCovariance())
    j["covariance"] = AngleCovarianceJson(passport.covariance_labels, passport.covariance_rad2);
  if (!passport.estimation.empty()) j["estimation"] = passport.estimation;
  return j.dump(2) + "\n";
}

nlohmann::ordered_json AngleCovarianceJson(const std::vector<std::string>& labels,
                                           const Eigen::MatrixXd& covariance_rad2) {
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (const std::string& label : labels)
    for (int k = 0; k < 3; ++k) names.push_back(label + "." + kAngleKeys[k]);
  nlohmann::ordered_json m = nlohmann::ordered_json::array();
  for (int r = 0; r < covariance_rad2.rows(); ++r) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (int c = 0; c < covariance_rad2.cols(); ++c)
      row.push_back(covariance_rad2(r, c) * kRadToDeg * kRadToDeg);
    m.push_back(row);
  }
  return {{"parameters", names}, {"unit", "deg^2"}, {"matrix", m}};
}

void WritePassportJson(const std::string& path, const StandPassport& passport) {
  WriteFileAtomically(path, FormatPassportJson(passport));
}

}  // namespace dtg

#include "dtg/passport.h"

#include <cmath>

#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/json_util.h"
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

namespace {
StandPassport PassportFromJson(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object()) ThrowBadInput("passport.schema", path + ": expected a JSON object");
  if (!j.contains("format") || j["format"] != "dtg-stand-passport/1")
    ThrowBadInput("passport.format", path + ": \"format\" must be \"dtg-stand-passport/1\"");
  StandPassport p;
  if (j.contains("stand")) {
    if (!j["stand"].is_string())
      ThrowBadInput("passport.schema", path + ": /stand: expected a string");
    p.stand = j["stand"].get<std::string>();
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
        ThrowBadInput("passport.range", where + "/" + kAngleKeys[k] + ": " + std::to_string(a) +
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
  return p;
}
}  // namespace

StandPassport ReadPassportJson(const std::string& path) {
  return PassportFromJson(ReadJsonFile(path, kPassportInput), path);
}

StandPassport ParsePassportJson(const std::string& text, const std::string& source) {
  return PassportFromJson(ParseJsonText(text, source, "passport"), source);
}

std::string FormatPassportJson(const StandPassport& passport) {
  nlohmann::ordered_json j;
  j["format"] = "dtg-stand-passport/1";
  j["stand"] = passport.stand;
  nlohmann::ordered_json pos = nlohmann::ordered_json::object();
  for (const auto& [label, e] : passport.positions) {
    nlohmann::ordered_json o;
    for (int k = 0; k < 3; ++k) o[kAngleKeys[k]] = e.angles_rad[k] * kRadToDeg;
    for (int k = 0; k < 3; ++k)
      if (e.sigma_rad[k]) o[kSigmaKeys[k]] = *e.sigma_rad[k] * kRadToDeg;
    pos[label] = o;
  }
  j["positions"] = pos;
  return j.dump(2) + "\n";
}

void WritePassportJson(const std::string& path, const StandPassport& passport) {
  WriteFileAtomically(path, FormatPassportJson(passport));
}

}  // namespace dtg

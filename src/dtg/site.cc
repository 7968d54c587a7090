#include "dtg/site.h"

#include <yaml-cpp/yaml.h>
#include <GeographicLib/Constants.hpp>
#include <GeographicLib/DMS.hpp>
#include <GeographicLib/NormalGravity.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "dtg/error.h"
#include "dtg/units.h"

namespace dtg {

double Site::EarthRateHorizontal_deg_h() const { return kEarthRate_deg_h * std::cos(latitude_rad); }
double Site::EarthRateVertical_deg_h() const { return kEarthRate_deg_h * std::sin(latitude_rad); }
Eigen::Vector3d Site::EarthRate_g_deg_h() const {
  return {0.0, EarthRateHorizontal_deg_h(), EarthRateVertical_deg_h()};
}

double ParseLatitudeDeg(const std::string& text, const std::string& what) {
  if (text.empty()) ThrowBadInput("site.latitude", what + ": empty latitude");
  double value = 0.0;
  try {
    GeographicLib::DMS::flag ind = GeographicLib::DMS::NONE;
    value = GeographicLib::DMS::Decode(text, ind);
    if (ind == GeographicLib::DMS::LONGITUDE)
      ThrowBadInput("site.latitude",
                    what + ": '" + text + "' is a longitude (E/W), not a latitude");
  } catch (const GeographicLib::GeographicErr& e) {
    ThrowBadInput("site.latitude", what + ": cannot read latitude '" + text + "': " + e.what());
  }
  return value;
}

double NormalGravity_mps2(double latitude_deg, double height_m) {
  const GeographicLib::NormalGravity& grav = GeographicLib::NormalGravity::WGS84();
  // Gravity(lat, h, gammay, gammaz) fills the northward and upward components (gammax = 0 by
  // symmetry) and returns the potential, not |g|.
  double gy = 0, gz = 0;
  grav.Gravity(latitude_deg, height_m, gy, gz);
  return std::sqrt(gy * gy + gz * gz);
}

Site MakeSite(double latitude_deg, double height_m, std::optional<double> g_mps2) {
  if (!std::isfinite(latitude_deg) || std::fabs(latitude_deg) > 90.0)
    ThrowBadInput("site.latitude", "latitude " + std::to_string(latitude_deg) +
                                       " deg is outside [-90, 90] or not finite");
  // The stand is on the ground: a few km below sea level to a high-mountain lab.
  if (!std::isfinite(height_m) || height_m < -12000.0 || height_m > 10000.0)
    ThrowBadInput("site.height", "height " + std::to_string(height_m) +
                                     " m is outside [-12000, 10000] or not finite");
  Site s;
  s.latitude_rad = latitude_deg * kDegToRad;
  s.height_m = height_m;
  if (g_mps2) {
    if (!std::isfinite(*g_mps2) || *g_mps2 < 1.0 || *g_mps2 > 30.0)
      ThrowBadInput("site.g", "g " + std::to_string(*g_mps2) +
                                  " m/s^2 is outside [1, 30] or not finite (is it in m/s^2?)");
    s.g_mps2 = *g_mps2;
    s.g_from_user = true;
  } else {
    s.g_mps2 = NormalGravity_mps2(latitude_deg, height_m);
  }
  return s;
}

Site ReadSiteYaml(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowBadInput("site.open", path + ": cannot open site file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseSiteYaml(ss.str(), path);
}

Site ParseSiteYaml(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ThrowBadInput("site.syntax", Where(path, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) ThrowBadInput("site.syntax", path + ": expected a mapping with latitude_deg");
  auto number = [&](const char* key) -> std::optional<double> {
    const YAML::Node n = root[key];
    if (!n) return std::nullopt;
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      ThrowBadInput("site.value", Where(path, n.Mark().line + 1, n.Mark().column + 1) + ": " + key +
                                      " must be a number");
    }
  };
  const YAML::Node lat = root["latitude_deg"];
  if (!lat || !lat.IsScalar())
    ThrowBadInput("site.latitude", path + ": latitude_deg is required (decimal degrees or DMS)");
  const double lat_deg =
      ParseLatitudeDeg(lat.Scalar(), Where(path, lat.Mark().line + 1, lat.Mark().column + 1));
  for (const auto& kv : root) {
    // A mapping or sequence as a key is no key of ours (as<std::string> would throw yaml-cpp's).
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "(not a scalar)";
    if (key != "latitude_deg" && key != "height_m" && key != "g_mps2" && key != "name")
      ThrowBadInput("site.key", Where(path, kv.first.Mark().line + 1, kv.first.Mark().column + 1) +
                                    ": unknown key '" + key +
                                    "' (expected latitude_deg, height_m, g_mps2, name)");
  }
  try {
    return MakeSite(lat_deg, number("height_m").value_or(0.0), number("g_mps2"));
  } catch (const Error& e) {
    ThrowBadInput(e.id(), path + ": " + e.what());
  }
}

}  // namespace dtg

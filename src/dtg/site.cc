#include "dtg/site.h"

#include <yaml-cpp/yaml.h>
#include <GeographicLib/Constants.hpp>
#include <GeographicLib/DMS.hpp>
#include <GeographicLib/NormalGravity.hpp>

#include <cctype>
#include <cmath>
#include <sstream>
#include <vector>

#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/input_file.h"
#include "dtg/request_checks.h"
#include "dtg/text_number.h"
#include "dtg/units.h"
#include "dtg/yaml_util.h"

namespace dtg {

double Site::EarthRateHorizontal_deg_h() const { return kEarthRate_deg_h * std::cos(latitude_rad); }
double Site::EarthRateVertical_deg_h() const { return kEarthRate_deg_h * std::sin(latitude_rad); }
Eigen::Vector3d Site::EarthRate_g_deg_h() const {
  return {0.0, EarthRateHorizontal_deg_h(), EarthRateVertical_deg_h()};
}

namespace {

// "55 45 30 N" / "55 45.5" / "-55 45": whitespace-separated degrees, minutes, seconds and an
// optional hemisphere letter, rewritten in GeographicLib's DMS syntax (55d45'30"N); other text
// is returned unchanged.
std::string SpacedDmsToDms(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> tokens;
  for (std::string t; in >> t;) tokens.push_back(t);
  if (tokens.size() < 2 || tokens.size() > 4) return text;
  std::string hemisphere;
  if (tokens.back().size() == 1 && std::isalpha(static_cast<unsigned char>(tokens.back()[0]))) {
    hemisphere = tokens.back();
    tokens.pop_back();
  }
  if (tokens.empty() || tokens.size() > 3) return text;
  static const char* const kMarks[] = {"d", "'", "\""};
  std::string out;
  for (size_t i = 0; i < tokens.size(); ++i) {
    for (char c : tokens[i])
      if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.' && !(i == 0 && c == '-'))
        return text;
    out += tokens[i] + kMarks[i];
  }
  return out + hemisphere;
}

constexpr const char* kLatitudeForms =
    "accepted forms: 55.75, -33.9, 55d45'N, 55d45'30\"N, 55:45:30, 55 45 30 N, 55\u00b045'30\"N "
    "(North positive, S for South)";

}  // namespace

double ParseLatitudeDeg(const std::string& text, const std::string& what) {
  if (text.empty()) ThrowBadInput("site.latitude", what + ": empty latitude; " + kLatitudeForms);
  double value = 0.0;
  try {
    GeographicLib::DMS::flag ind = GeographicLib::DMS::NONE;
    value = GeographicLib::DMS::Decode(SpacedDmsToDms(text), ind);
    if (ind == GeographicLib::DMS::LONGITUDE)
      ThrowBadInput("site.latitude",
                    what + ": '" + Excerpt(text) + "' is a longitude (E/W), not a latitude");
  } catch (const GeographicLib::GeographicErr& e) {
    ThrowBadInput("site.latitude", what + ": cannot read latitude '" + Excerpt(text) +
                                       "': " + e.what() + "; " + kLatitudeForms);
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
  CheckInRange("site.latitude", "lat_deg", latitude_deg, kLatitudeRange_deg, "deg");
  CheckInRange("site.height", "height_m", height_m, kHeightRange_m, "m");
  Site s;
  s.latitude_rad = latitude_deg * kDegToRad;
  s.height_m = height_m;
  if (g_mps2) {
    CheckInRange("site.g", "g_mps2", *g_mps2, kGravityRange_mps2, "m/s^2");
    s.g_mps2 = *g_mps2;
    s.g_from_user = true;
  } else {
    s.g_mps2 = NormalGravity_mps2(latitude_deg, height_m);
  }
  return s;
}

namespace {

Site ReadSiteRoot(const YAML::Node& root, const std::string& path) {
  if (!root.IsMap()) ThrowBadInput("site.syntax", path + ": expected a mapping with latitude_deg");
  auto number = [&](const char* key) -> std::optional<double> {
    const YAML::Node n = root[key];
    if (!n) return std::nullopt;
    const std::optional<double> v = n.IsScalar() ? ParseFiniteDouble(n.Scalar()) : std::nullopt;
    if (!v) ThrowBadInput("site.value", YamlAt(path, n) + ": " + key + " must be a finite number");
    return v;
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
                                    ": unknown key '" + Excerpt(key) +
                                    "' (expected latitude_deg, height_m, g_mps2, name)");
  }
  try {
    return MakeSite(lat_deg, number("height_m").value_or(0.0), number("g_mps2"));
  } catch (const Error& e) {
    // The file's key, not the request field, names the latitude here.
    ThrowBadInput(e.id(), path + ": " + SpellFields(e.message_template(), [](const FieldRef& r) {
                            return r.field == "lat_deg" ? "latitude_deg" : r.field;
                          }));
  }
}

}  // namespace

Site ReadSiteYaml(const std::string& path) {
  return ParseSiteYaml(ReadInputFile(path, kSiteInput), path);
}

Site ParseSiteYaml(const std::string& text, const std::string& path) {
  RefuseOtherKind("site.format", path, text, {kSiteTag});
  const YAML::Node root = LoadConfigYaml(text, path, "site");
  try {
    return ReadSiteRoot(root, path);
  } catch (const YAML::Exception& e) {  // a key that is not text, a value of the wrong shape
    ThrowBadInput("site.schema", Where(path, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
}

}  // namespace dtg

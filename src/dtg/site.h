// The test site: where the stand stands, and the geophysical references it gives
// (docs/physics.md section 5). Earth rate in the geographic ENU frame is (0, w_r, w_b) with
// w_r = W cos(lat) (horizontal, pointing North) and w_b = W sin(lat) (vertical, Up).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "dtg/request_checks.h"

namespace dtg {

struct Site {
  double latitude_rad = 0.0;  // geodetic latitude, North positive
  double height_m = 0.0;      // height above the WGS84 ellipsoid
  double g_mps2 = 0.0;       // magnitude of local gravity; informational: the model uses units of g
  bool g_from_user = false;  // g_mps2 was given, not computed from WGS84 normal gravity

  double EarthRateHorizontal_deg_h() const;  // w_r
  double EarthRateVertical_deg_h() const;    // w_b
  // Earth rate in the geographic frame ENU, deg/h: (0, w_r, w_b).
  Eigen::Vector3d EarthRate_g_deg_h() const;
};

// Parses a latitude given as decimal degrees ("55.75") or as DMS text ("55d45'30\"N",
// "55:45:30", GeographicLib's DMS syntax). Throws dtg::Error (bad input) naming `what`.
double ParseLatitudeDeg(const std::string& text, const std::string& what);

// The ranges MakeSite accepts. The stand is on the ground: a few km below sea level to a
// high-mountain lab; g in [1, 30] m/s^2 catches a value given in the wrong unit.
inline constexpr Range kLatitudeRange_deg{-90.0, 90.0};
inline constexpr Range kHeightRange_m{-12000.0, 10000.0};
inline constexpr Range kGravityRange_mps2{1.0, 30.0};

// Builds a site; validates |lat| <= 90, height in [-12 km, 10 km], finite values; computes g
// from GeographicLib's WGS84 NormalGravity unless `g_mps2` is given (then it must lie in
// [1, 30] m/s^2, which catches a value given in the wrong unit).
Site MakeSite(double latitude_deg, double height_m, std::optional<double> g_mps2 = std::nullopt);

// |g| of WGS84 normal gravity; NormalGravity::Gravity returns the potential, so the magnitude is
// the norm of the vector it fills.
double NormalGravity_mps2(double latitude_deg, double height_m);

// Reads a site file (YAML): latitude_deg (number or DMS text), height_m, optional g_mps2.
Site ReadSiteYaml(const std::string& path);
// The same for the file's text; `path` names it in messages.
Site ParseSiteYaml(const std::string& text, const std::string& path);

}  // namespace dtg

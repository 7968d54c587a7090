#include "dtg/app/coefficients_kalibr.h"

#include <array>
#include <cmath>
#include <optional>

#include "dtg/app/result_input.h"
#include "dtg/error.h"
#include "dtg/text_number.h"
#include "dtg/units.h"

namespace dtg::app {

namespace {

constexpr double kRadSPerDegH = kDegToRad / kSecondsPerHour;

// One noise term over the series of each axis: the root mean square of its values, and whether
// every one was resolved (else some are upper bounds).
struct AxisTerm {
  double sum_sq = 0.0;
  int n = 0;
  bool all_resolved = true;
};

struct TermOverAxes {
  std::array<AxisTerm, 2> axis;
  bool in_mA = false;
};

// The term `name` of every series, per axis; resolved values only where an axis has any.
std::optional<TermOverAxes> CollectTerm(const nlohmann::json& allan, const std::string& name,
                                        const std::string& source, double* rate_hz) {
  std::array<std::array<AxisTerm, 2>, 2> by_resolved{};  // [resolved?][axis]
  std::optional<bool> in_mA;
  for (const nlohmann::json& s : allan.value("series", nlohmann::json::array())) {
    if (!s.is_object()) continue;
    const std::string unit = s.value("unit", std::string());
    const std::string axis = s.value("axis", std::string());
    if ((unit != "mA" && unit != "deg/h") || (axis != "x" && axis != "y")) continue;
    if (in_mA && *in_mA != (unit == "mA"))
      ThrowBadInput("coefficients.allan",
                    source + ": the series are in mA and in deg/h: give one analysis");
    in_mA = unit == "mA";
    if (s.contains("rate_hz") && s["rate_hz"].is_number())
      *rate_hz = std::max(*rate_hz, s["rate_hz"].get<double>());
    const nlohmann::json terms = s.value("terms", nlohmann::json::object());
    if (!terms.contains(name) || !terms[name].is_object()) continue;
    const nlohmann::json& t = terms[name];
    if (!t.contains("value") || !t["value"].is_number()) continue;
    const double value = t["value"].get<double>();
    if (!std::isfinite(value)) continue;
    const bool resolved = t.value("resolved", false);
    AxisTerm& a = by_resolved[resolved ? 1 : 0][axis == "y" ? 1 : 0];
    a.sum_sq += value * value;
    ++a.n;
  }
  if (!in_mA) return std::nullopt;
  TermOverAxes out;
  out.in_mA = *in_mA;
  for (int k = 0; k < 2; ++k) {
    out.axis[static_cast<std::size_t>(k)] = by_resolved[1][static_cast<std::size_t>(k)].n > 0
                                                ? by_resolved[1][static_cast<std::size_t>(k)]
                                                : by_resolved[0][static_cast<std::size_t>(k)];
    out.axis[static_cast<std::size_t>(k)].all_resolved =
        by_resolved[1][static_cast<std::size_t>(k)].n > 0;
  }
  if (out.axis[0].n == 0 && out.axis[1].n == 0) return std::nullopt;
  return out;
}

// The larger axis' rate noise, in the series' rate unit (deg/h times the term's time unit): a
// current term through K, the axes' currents independent.
double LargerAxisRate(const TermOverAxes& t, const Eigen::Matrix2d& K) {
  Eigen::Vector2d rms;
  for (int k = 0; k < 2; ++k) {
    const AxisTerm& a = t.axis[static_cast<std::size_t>(k)];
    rms(k) = a.n ? std::sqrt(a.sum_sq / a.n) : 0.0;
  }
  if (t.axis[0].n == 0) rms(0) = rms(1);  // one axis analysed: the other taken alike
  if (t.axis[1].n == 0) rms(1) = rms(0);
  if (!t.in_mA) return rms.maxCoeff();
  const double x = std::hypot(K(0, 0) * rms(0), K(0, 1) * rms(1));
  const double y = std::hypot(K(1, 0) * rms(0), K(1, 1) * rms(1));
  return std::max(x, y);
}

std::string Line(const std::string& key, double value, const std::string& comment) {
  return key + ": " + YamlFloat(value) + "    # " + comment + "\n";
}

}  // namespace

std::string KalibrImuYaml(const CalibrationResult& result, const Compensator& c,
                          const CoefficientsValidity& v, const nlohmann::json& allan,
                          const std::string& allan_source) {
  if (!allan.is_object() || allan.value("format", std::string()) != "dtg-allan/1") {
    const std::string kind = DescribeDtgDocument(allan.dump());
    ThrowBadField("coefficients.allan",
                  allan_source + ": this is " +
                      (kind.empty() ? std::string("no Allan analysis") : kind) + "; " +
                      RequestField("allan") + " takes a dtg-allan/1 analysis",
                  {"allan", allan_source, "dtg-allan/1", "", {}});
  }
  double rate_hz = 0.0;
  const std::optional<TermOverAxes> arw =
      CollectTerm(allan, "angle_random_walk", allan_source, &rate_hz);
  if (!arw)
    ThrowBadInput("coefficients.noise",
                  allan_source +
                      ": no series in mA or deg/h with an angle random walk: the "
                      "noise density is unknown");
  const Eigen::Matrix2d K = c.parameters().K();
  const double density_deg_h_rts = LargerAxisRate(*arw, K);
  const bool density_bound = !arw->axis[0].all_resolved || !arw->axis[1].all_resolved;

  double walk_rad_s2_rthz = 0.0;
  std::string walk_source;
  const std::optional<DriftWalkNote>& walk = result.noise.drift_walk;
  if (walk && walk->value_deg_h_rth > 0) {
    walk_rad_s2_rthz = walk->value_deg_h_rth / 60.0 * kRadSPerDegH;
    walk_source = "the result's drift walk (" + std::string(DriftWalkSourceName(walk->source)) +
                  "), " + FormatDouble(walk->value_deg_h_rth) + " deg/h/sqrt(h)";
  } else {
    double unused = 0.0;
    const std::optional<TermOverAxes> rrw =
        CollectTerm(allan, "rate_random_walk", allan_source, &unused);
    if (!rrw)
      ThrowBadInput("coefficients.noise",
                    v.source + ": the result states no drift walk and " + allan_source +
                        " has no rate random walk: the random walk is unknown");
    walk_rad_s2_rthz = LargerAxisRate(*rrw, K) * kRadSPerDegH;
    const bool bound = !rrw->axis[0].all_resolved || !rrw->axis[1].all_resolved;
    walk_source = "the Allan analysis' rate random walk" +
                  std::string(bound ? " (an upper bound: the curves do not reach it)" : "");
  }

  std::string out =
      "# Kalibr imu.yaml, gyroscope keys, for the compensated rates of gyro " + v.gyro +
      " (K J + w0 + Wn n + wh nz n:\n"
      "# the C header or dtgcal apply of the same result). Written by dtgcal coefficients "
      "from\n# " +
      v.source + " and " + allan_source +
      ". A DTG measures two axes, x and y; Kalibr takes one value\n"
      "# per sensor: the larger axis. The accelerometer keys belong to the IMU's "
      "accelerometers,\n# which a gyro calibration does not give: add them before Kalibr reads "
      "this file.\n";
  out += "rostopic: /imu0    # the IMU's topic: set to yours\n";
  if (rate_hz > 0) out += Line("update_rate", rate_hz, "Hz, the samples' rate");
  out += Line("gyroscope_noise_density", density_deg_h_rts * kRadSPerDegH,
              "rad/s/sqrt(Hz): angle random walk " + FormatDouble(density_deg_h_rts) +
                  " deg/h*s^0.5" + (density_bound ? " (an upper bound on some axis)" : ""));
  out += Line("gyroscope_random_walk", walk_rad_s2_rthz, "rad/s^2/sqrt(Hz): " + walk_source);
  return out;
}

}  // namespace dtg::app

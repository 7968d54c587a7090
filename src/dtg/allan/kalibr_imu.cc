#include "dtg/allan/kalibr_imu.h"

#include <algorithm>
#include <cmath>

#include "dtg/allan/datasheet_units.h"
#include "dtg/error.h"
#include "dtg/text_number.h"

namespace dtg::allan {

namespace {

struct AxisValue {
  const PooledSeries* pool = nullptr;
  const NoiseTerm* term = nullptr;
};

const NoiseTerm* TermOf(const PooledSeries& p, TermKind kind) {
  for (const NoiseTerm& t : p.terms)
    if (t.info.kind == kind && std::isfinite(t.value)) return &t;
  return nullptr;
}

std::string Line(const std::string& key, double value, const std::string& comment) {
  return key + ": " + YamlFloat(value) + "    # " + comment + "\n";
}

}  // namespace

std::optional<LargerAxisTerm> LargerAxisOf(const std::vector<PooledSeries>& pools, TermKind kind,
                                           const std::optional<Eigen::Matrix2d>& K) {
  AxisValue axes[2];
  bool in_mA = false;
  for (const PooledSeries& p : pools) {
    if ((p.unit != "mA" && p.unit != "deg/h") || (p.axis != "x" && p.axis != "y")) continue;
    if (p.unit == "mA" && !K) continue;
    const NoiseTerm* t = TermOf(p, kind);
    if (!t) continue;
    AxisValue& a = axes[p.axis == "y" ? 1 : 0];
    if (!a.pool || p.samples > a.pool->samples) a = {&p, t};
    in_mA = p.unit == "mA";
  }
  if (!axes[0].term && !axes[1].term) return std::nullopt;
  for (int k = 0; k < 2; ++k)  // one axis analysed: the other taken alike
    if (!axes[k].term) axes[k] = axes[1 - k];
  LargerAxisTerm out;
  Eigen::Vector2d v;
  for (int k = 0; k < 2; ++k) {
    v(k) = axes[k].term->value;
    out.bound = out.bound || !axes[k].term->resolved;
    out.rate_hz = std::max(out.rate_hz, axes[k].pool->rate_hz);
  }
  if (in_mA) {
    const Eigen::Matrix2d& k = *K;
    v = Eigen::Vector2d(std::hypot(k(0, 0) * v(0), k(0, 1) * v(1)),
                        std::hypot(k(1, 0) * v(0), k(1, 1) * v(1)));
  }
  out.value_deg_h = v.maxCoeff();
  return out;
}

std::string KalibrImuYaml(const KalibrKeys& k) {
  std::string out = k.header;
  out += "rostopic: /imu0    # the IMU's topic: set to yours\n";
  if (k.update_rate_hz > 0) out += Line("update_rate", k.update_rate_hz, "Hz, the samples' rate");
  out += Line("gyroscope_noise_density", k.noise_density_rad_s_rthz,
              "rad/s/sqrt(Hz): " + k.noise_density_note);
  out += Line("gyroscope_random_walk", k.random_walk_rad_s2_rthz,
              "rad/s^2/sqrt(Hz): " + k.random_walk_note);
  return out;
}

KalibrKeys KalibrKeysOfAnalysis(const std::vector<PooledSeries>& pools, const std::string& source) {
  std::vector<PooledSeries> rates;
  for (const PooledSeries& p : pools)
    if (p.unit == "deg/h") rates.push_back(p);
  if (rates.empty())
    ThrowBadInput("allan.kalibr", source +
                                      ": the series are not in deg/h: Kalibr's noise is of "
                                      "rates (give a calibration)");
  const std::optional<LargerAxisTerm> arw =
      LargerAxisOf(rates, TermKind::kAngleRandomWalk, std::nullopt);
  const std::optional<LargerAxisTerm> rrw =
      LargerAxisOf(rates, TermKind::kRateRandomWalk, std::nullopt);
  if (!arw || !rrw)
    ThrowBadInput("allan.kalibr", source + ": no angle random walk or rate random walk read");
  const double f = RadPerSecondPerDegPerHour();
  KalibrKeys k;
  k.header =
      "# Kalibr imu.yaml, gyroscope keys, written by dtgcal's Allan analysis from " + source +
      ":\n# the pooled Allan curve of each axis (every series of the axis); a DTG measures two "
      "axes,\n# x and y, Kalibr takes one value per sensor: the larger axis. The accelerometer "
      "keys\n# belong to the IMU's accelerometers: add them before Kalibr reads this file.\n";
  k.update_rate_hz = std::max(arw->rate_hz, rrw->rate_hz);
  k.noise_density_rad_s_rthz = arw->value_deg_h * f;
  k.noise_density_note = "angle random walk " + FormatDouble(arw->value_deg_h) + " deg/h*s^0.5 (" +
                         FormatDouble(arw->value_deg_h / kRootSecondsPerRootHour) +
                         " deg/sqrt(h))" + (arw->bound ? ", an upper bound on some axis" : "");
  k.random_walk_rad_s2_rthz = rrw->value_deg_h * f;
  k.random_walk_note = "rate random walk " +
                       FormatDouble(rrw->value_deg_h * kRootSecondsPerRootHour) + " deg/h/sqrt(h)" +
                       (rrw->bound ? ", an upper bound (the curves do not reach it)" : "");
  return k;
}

}  // namespace dtg::allan

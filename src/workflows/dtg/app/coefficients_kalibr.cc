#include "dtg/app/coefficients_kalibr.h"

#include <optional>
#include <vector>

#include "dtg/allan/allan_json.h"
#include "dtg/allan/datasheet_units.h"
#include "dtg/allan/kalibr_imu.h"
#include "dtg/allan/pooled_series.h"
#include "dtg/app/result_input.h"
#include "dtg/error.h"
#include "dtg/text_number.h"

namespace dtg::app {

namespace {

// The pools of the document's series (pooled_series.h), as `dtgcal allan --kalibr` reads them;
// refuses an analysis in mA and in deg/h at once.
std::vector<allan::PooledSeries> PoolsOf(const nlohmann::json& allan_doc,
                                         const std::string& source) {
  const std::vector<allan::PooledSeries> pools =
      allan::PoolSeries(allan::SeriesFromAllanJson(allan_doc, source));
  bool mA = false, deg_h = false;
  for (const allan::PooledSeries& p : pools) {
    mA = mA || p.unit == "mA";
    deg_h = deg_h || p.unit == "deg/h";
  }
  if (mA && deg_h)
    ThrowBadInput("coefficients.allan",
                  source + ": the series are in mA and in deg/h: give one analysis");
  return pools;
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
  const std::vector<allan::PooledSeries> pools = PoolsOf(allan, allan_source);
  const Eigen::Matrix2d K = c.parameters().K();
  const std::optional<allan::LargerAxisTerm> arw =
      allan::LargerAxisOf(pools, allan::TermKind::kAngleRandomWalk, K);
  if (!arw)
    ThrowBadInput("coefficients.noise",
                  allan_source +
                      ": no series in mA or deg/h with an angle random walk: the "
                      "noise density is unknown");
  const double f = allan::RadPerSecondPerDegPerHour();
  allan::KalibrKeys k;
  k.update_rate_hz = arw->rate_hz;
  k.noise_density_rad_s_rthz = arw->value_deg_h * f;
  k.noise_density_note = "angle random walk " + FormatDouble(arw->value_deg_h) + " deg/h*s^0.5 (" +
                         FormatDouble(arw->value_deg_h / allan::kRootSecondsPerRootHour) +
                         " deg/sqrt(h))" + (arw->bound ? ", an upper bound on some axis" : "");

  const std::optional<DriftWalkNote>& walk = result.noise.drift_walk;
  if (walk && walk->value_deg_h_rth > 0) {
    k.random_walk_rad_s2_rthz = walk->value_deg_h_rth / allan::kRootSecondsPerRootHour * f;
    k.random_walk_note = "the result's drift walk (" +
                         std::string(DriftWalkSourceName(walk->source)) + "), " +
                         FormatDouble(walk->value_deg_h_rth) + " deg/h/sqrt(h)";
  } else {
    const std::optional<allan::LargerAxisTerm> rrw =
        allan::LargerAxisOf(pools, allan::TermKind::kRateRandomWalk, K);
    if (!rrw)
      ThrowBadInput("coefficients.noise",
                    v.source + ": the result states no drift walk and " + allan_source +
                        " has no rate random walk: the random walk is unknown");
    k.random_walk_rad_s2_rthz = rrw->value_deg_h * f;
    k.random_walk_note =
        "the Allan analysis' rate random walk " +
        FormatDouble(rrw->value_deg_h * allan::kRootSecondsPerRootHour) + " deg/h/sqrt(h)" +
        std::string(rrw->bound ? " (an upper bound: the curves do not reach it)" : "");
  }
  k.header = "# Kalibr imu.yaml, gyroscope keys, for the compensated rates of gyro " + v.gyro +
             " (K J + w0 + Wn n + wh nz n:\n"
             "# the C header or the compensated rates of the same result). Written by dtgcal's "
             "coefficient export from\n# " +
             v.source + " and " + allan_source +
             ": the pooled Allan curve of each axis (as the Allan analysis's\n# Kalibr output "
             "reads it). A "
             "DTG measures two axes, x and y; Kalibr takes one value per sensor:\n# the larger "
             "axis. The accelerometer keys belong to the IMU's accelerometers, which a\n# gyro "
             "calibration does not give: add them before Kalibr reads this file.\n";
  return allan::KalibrImuYaml(k);
}

}  // namespace dtg::app

#include "dtg/allan/datasheet_units.h"

#include "dtg/units.h"

namespace dtg::allan {

namespace {

DatasheetValue Scaled(const NoiseTerm& t, double factor) {
  return {t.value * factor,
          {t.ci68[0] * factor, t.ci68[1] * factor},
          {t.ci95[0] * factor, t.ci95[1] * factor},
          t.resolved};
}

}  // namespace

double RadPerSecondPerDegPerHour() { return kDegToRad / kSecondsPerHour; }

std::optional<DatasheetNoise> DatasheetOf(const std::vector<NoiseTerm>& terms,
                                          const std::string& unit) {
  if (unit != "deg/h") return std::nullopt;
  const double to_rad_s = RadPerSecondPerDegPerHour();
  DatasheetNoise d;
  for (const NoiseTerm& t : terms) {
    switch (t.info.kind) {
      case TermKind::kAngleRandomWalk:
        d.angle_random_walk_deg_rth = Scaled(t, 1.0 / kRootSecondsPerRootHour);
        d.angle_random_walk_rad_s_rthz = Scaled(t, to_rad_s);
        break;
      case TermKind::kBiasInstability:
        d.bias_instability_deg_h = Scaled(t, 1.0);
        break;
      case TermKind::kRateRandomWalk:
        d.rate_random_walk_deg_h_rth = Scaled(t, kRootSecondsPerRootHour);
        d.rate_random_walk_rad_s2_rthz = Scaled(t, to_rad_s);
        break;
      default:
        break;
    }
  }
  return d;
}

}  // namespace dtg::allan

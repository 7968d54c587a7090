#include "dtg/allan/allan_table.h"

#include <fmt/format.h>

#include "dtg/allan/datasheet_units.h"
#include "dtg/allan/dwell_recommendation.h"
#include "dtg/allan/pooled_series.h"

namespace dtg::allan {

namespace {

std::string TermLines(const std::vector<NoiseTerm>& terms, const std::string& unit) {
  std::string out;
  for (const NoiseTerm& t : terms)
    out += fmt::format("  {:<18} {:2}{:<12.6g} [{:.6g}, {:.6g}] {:<10} at tau {:.6g} s\n",
                       t.info.name, t.resolved ? "" : "<=", t.value, t.ci68[0], t.ci68[1],
                       TermUnit(t.info, unit), t.tau_s);
  return out;
}

std::string DatasheetCell(const DatasheetValue& v, const char* unit) {
  return fmt::format("{}{:.4g} {}", v.resolved ? "" : "<= ", v.value, unit);
}

// The terms in datasheet units (datasheet_units.h), for a series in deg/h.
std::string DatasheetLines(const std::vector<NoiseTerm>& terms, const std::string& unit) {
  const std::optional<DatasheetNoise> d = DatasheetOf(terms, unit);
  if (!d) return "";
  return fmt::format("  in datasheet units: ARW {} ({}), bias instability {}, RRW {} ({})\n",
                     DatasheetCell(d->angle_random_walk_deg_rth, "deg/sqrt(h)"),
                     DatasheetCell(d->angle_random_walk_rad_s_rthz, "rad/s/sqrt(Hz)"),
                     DatasheetCell(d->bias_instability_deg_h, "deg/h"),
                     DatasheetCell(d->rate_random_walk_deg_h_rth, "deg/h/sqrt(h)"),
                     DatasheetCell(d->rate_random_walk_rad_s2_rthz, "rad/s^2/sqrt(Hz)"));
}

std::string PooledLines(const std::vector<AllanSeries>& series) {
  std::string out;
  for (const PooledSeries& p : PoolSeries(series)) {
    if (p.series.size() < 2) continue;  // a pool of one is its series
    out += fmt::format("pooled: axis {}, {} series ({} samples at {:.6g} Hz, unit {})\n", p.axis,
                       p.series.size(), p.samples, p.rate_hz, p.unit);
    out += TermLines(p.terms, p.unit);
    out += DatasheetLines(p.terms, p.unit);
    const Homogeneity& h = p.homogeneity;
    if (h.p_value)
      out += fmt::format("  one process? Bartlett p = {:.3g} over {} series at tau {:.6g} s{}\n",
                         *h.p_value, h.series, h.tau_s,
                         *h.p_value < 0.01 ? ": the series differ (see each series' terms)" : "");
    out += "\n";
  }
  return out;
}

}  // namespace

const char* NoiseTypeName(int alpha) {
  switch (alpha) {
    case 2:
      return "white phase (quantization)";
    case 1:
      return "flicker phase";
    case 0:
      return "white rate (ARW)";
    case -1:
      return "flicker rate (bias inst.)";
    case -2:
      return "random-walk rate (RRW)";
  }
  return "?";
}

std::string FormatAllanTable(const std::vector<AllanSeries>& series) {
  std::string out;
  for (const AllanSeries& s : series) {
    out += fmt::format("start {}  position {}  axis {}  ({} samples at {:.6g} Hz, unit {})\n",
                       s.start, s.position, s.axis, s.samples, s.rate_hz, s.unit);
    out += fmt::format("{:>12} {:>8} {:>13} {:>13} {:>13} {:>9}  {}\n", "tau_s", "m", "adev",
                       "ci68_lo", "ci68_hi", "edf", "noise (alpha)");
    for (const AllanPoint& p : s.points)
      out += fmt::format("{:>12.6g} {:>8} {:>13.6g} {:>13.6g} {:>13.6g} {:>9.4g}  {} ({:+d}, {})\n",
                         p.tau_s, p.m, p.adev, p.ci68[0], p.ci68[1], p.edf,
                         NoiseTypeName(p.noise.alpha), p.noise.alpha,
                         p.noise.method == NoiseIdMethod::kLag1Acf ? "lag-1 acf" : "B1");
    out += "  IEEE 952 terms (68.3 % interval; <= : another term dominates, an upper bound):\n";
    out += TermLines(s.terms, s.unit);
    out += DatasheetLines(s.terms, s.unit);
    out += fmt::format("  bottom: adev {:.6g} {} at tau {:.6g} s{}\n\n", s.bottom.adev, s.unit,
                       s.bottom.tau_s, s.bottom.reached ? "" : " (not reached: still falling)");
  }
  out += PooledLines(series);
  if (!series.empty()) {
    const DwellRecommendation d = RecommendDwell(series);
    out += fmt::format("recommended dwell: {}{:.6g} s (series {}{})\n",
                       d.bottom_reached ? "" : ">= ", d.dwell_s, d.series,
                       d.bottom_reached ? ", where its curve bottoms out"
                                        : "; no curve bottoms out within the data");
  }
  return out;
}

}  // namespace dtg::allan

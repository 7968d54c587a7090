#include "dtg/study/worst_pattern.h"

#include <random>

#include "dtg/estimators/seed/eight_position.h"
#include "dtg/estimators/seed/seed_solvers.h"
#include "dtg/rotations.h"
#include "dtg/units.h"

namespace dtg::study {

namespace {

StandPassport PassportOf(const std::vector<LabelledPosition>& positions, std::uint64_t pattern,
                         double eps_deg) {
  StandPassport p;
  int bit = 0;
  for (const LabelledPosition& pos : positions) {
    if (p.positions.count(pos.label)) continue;
    for (int k = 0; k < 3; ++k)
      p.positions[pos.label].angles_rad[k] =
          ((pattern >> bit++) & 1 ? 1 : -1) * eps_deg * kDegToRad;
  }
  return p;
}

double Rho(const std::vector<LabelledPosition>& positions, const GyroParameters& gyro,
           const Site& site, const StandPassport& passport) {
  MeasurementSet set;
  set.source = "worst-pattern search";
  const double w0[2] = {0, 0};
  for (const LabelledPosition& pos : positions) {
    MeasurementRow r;
    r.start = pos.start;
    r.position = pos.label;
    r.theta_deg = pos.theta_deg;
    r.phi_deg = pos.phi_deg;
    const std::array<double, 3> e = passport.AnglesRad(pos.label);
    const CaseInputs<double> in = CaseInputsOf(
        CaseFromGeo(pos.theta_deg * kDegToRad, pos.phi_deg * kDegToRad, 0.0, e[0], e[1], e[2]),
        site.EarthRate_g_deg_h());
    r.J_mA =
        PredictCurrents_mA(gyro.scale_deg_h_mA.data(), gyro.gdrift_deg_h_g.data(), 0.0, w0, in);
    set.rows.push_back(r);
  }
  return IterationSpectralRadius(BuildEightPositionProblem(set, "gyro", passport, site));
}

}  // namespace

std::map<std::string, std::array<int, 3>> WorstSignPattern(
    const std::vector<LabelledPosition>& positions, const GyroParameters& gyro, const Site& site,
    double search_eps_deg) {
  int labels = 0;
  {
    std::map<std::string, int> seen;
    for (const LabelledPosition& p : positions) seen[p.label];
    labels = static_cast<int>(seen.size());
  }
  const int bits = 3 * labels;
  const std::uint64_t mask = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
  std::mt19937_64 rng(5);
  std::uint64_t best = 0;
  double best_rho = -1;
  for (int restart = 0; restart < 12; ++restart) {
    std::uint64_t s = rng() & mask;
    double r = Rho(positions, gyro, site, PassportOf(positions, s, search_eps_deg));
    for (bool improved = true; improved;) {
      improved = false;
      for (int b = 0; b < bits; ++b) {
        const double c =
            Rho(positions, gyro, site, PassportOf(positions, s ^ (1ull << b), search_eps_deg));
        if (c > r) {
          r = c;
          s ^= 1ull << b;
          improved = true;
        }
      }
    }
    if (r > best_rho) {
      best_rho = r;
      best = s;
    }
  }
  std::map<std::string, std::array<int, 3>> signs;
  const StandPassport p = PassportOf(positions, best, 1.0);
  for (const auto& [label, e] : p.positions)
    for (int k = 0; k < 3; ++k) signs[label][k] = e.angles_rad[k] > 0 ? 1 : -1;
  return signs;
}

}  // namespace dtg::study

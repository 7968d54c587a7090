#include "dtg/plan_optimize/order.h"

#include <algorithm>
#include <numeric>

namespace dtg::plan_opt {

namespace {

// The criterion may grow by this much (relative) for a better order.
constexpr double kCriterionSlack = 1e-3;

// Linear first, then the walk (relative tie tolerance 1e-9).
bool Better(const DriftScore& a, const DriftScore& b) {
  if (a.linear < b.linear * (1.0 - 1e-9)) return true;
  if (a.linear > b.linear * (1.0 + 1e-9)) return false;
  return a.walk < b.walk * (1.0 - 1e-9);
}

}  // namespace

DriftScore DesignDrift(const Problem& p, const Design& d) {
  const std::optional<Evaluation> e = p.model->Evaluate(d, true);
  if (!e) return {};
  return DriftOf(*e, p.model->gyro().parameters.K(),
                 p.model->gyro().noise.drift_random_walk_deg_h_per_rth, p.factor);
}

DriftScore OrderAgainstDrift(const Problem& p, Design& d) {
  const double value = Score(p, d);
  DriftScore best = DesignDrift(p, d);
  // A candidate order: within the budget, criterion no worse than 1e-6 relative, better drift.
  auto consider = [&](Design& trial) {
    if (StandTime(trial, p.space, p.rules, p.timing).Total_s() > p.budget_s + 1e-9) return false;
    if (!(Score(p, trial) <= value * (1.0 + kCriterionSlack))) return false;
    const DriftScore s = DesignDrift(p, trial);
    if (!Better(s, best)) return false;
    best = s;
    d = trial;
    return true;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t s = 0; s < d.starts.size(); ++s) {
      const std::size_t k = d.starts[s].visits.size();
      if (k < 2) continue;
      if (k <= 7) {
        std::vector<int> perm(k);
        std::iota(perm.begin(), perm.end(), 0);
        const std::vector<DesignVisit> original = d.starts[s].visits;
        while (std::next_permutation(perm.begin(), perm.end())) {
          Design trial = d;
          for (std::size_t i = 0; i < k; ++i)
            trial.starts[s].visits[i] = original[static_cast<std::size_t>(perm[i])];
          if (trial.starts[s].visits == d.starts[s].visits) continue;
          changed = consider(trial) || changed;
        }
      } else {
        for (bool swapped = true; swapped;) {
          swapped = false;
          for (std::size_t a = 0; a < k; ++a)
            for (std::size_t b = a + 1; b < k; ++b) {
              Design trial = d;
              std::swap(trial.starts[s].visits[a], trial.starts[s].visits[b]);
              if (consider(trial)) swapped = changed = true;
            }
        }
      }
    }
  }
  return best;
}

}  // namespace dtg::plan_opt

#include "dtg/plan_optimize/search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <thread>
#include <tuple>

#include <fmt/format.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "dtg/error.h"
#include "dtg/text_number.h"

namespace dtg::plan_opt {

void SearchOptions::Validate() const {
  CheckInRange("request.restarts", "restarts", restarts, kRestartsRange, "");
  CheckInRange("request.max_starts", "max_starts", max_starts, kMaxStartsRange, "");
  CheckInRange("request.max_positions_per_start", "max_positions_per_start", max_visits_per_start,
               kVisitsPerStartRange, "");
  CheckInRange("request.threads", "threads", threads, kSearchThreadsRange, "");
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

auto StartKey(const DesignStart& s) {
  std::vector<int> z;
  for (const DesignVisit& v : s.visits) z.push_back(v.z);
  return std::make_tuple(s.azimuth, s.xi, z);
}

void Canonicalize(Design& d) {
  for (DesignStart& s : d.starts)
    std::sort(s.visits.begin(), s.visits.end(),
              [](const DesignVisit& a, const DesignVisit& b) { return a.z < b.z; });
  std::sort(d.starts.begin(), d.starts.end(),
            [](const DesignStart& a, const DesignStart& b) { return StartKey(a) < StartKey(b); });
}

bool HasZ(const DesignStart& s, int z) {
  for (const DesignVisit& v : s.visits)
    if (v.z == z) return true;
  return false;
}

// The neighbours of `d` (search.h), not yet refilled.
std::vector<Design> Neighbours(const Problem& p, const SearchOptions& o, const Design& d) {
  std::vector<Design> out;
  const bool canonical = o.canonical;
  const int S = static_cast<int>(d.starts.size());
  for (int s = 0; s < S; ++s) {
    const DesignStart& st = d.starts[static_cast<std::size_t>(s)];
    const int k = static_cast<int>(st.visits.size());
    for (int v = 0; v < k; ++v)
      for (int z : p.space.z) {
        if (HasZ(st, z)) continue;
        Design n = d;
        n.starts[s].visits[v].z = z;
        out.push_back(std::move(n));
      }
    for (int xi : p.space.xi) {
      if (xi == st.xi) continue;
      Design n = d;
      n.starts[s].xi = xi;
      out.push_back(std::move(n));
    }
    for (int a = 0; a < static_cast<int>(p.space.azimuths_deg.size()); ++a) {
      if (a == st.azimuth) continue;
      Design n = d;
      n.starts[s].azimuth = a;
      out.push_back(std::move(n));
    }
    if (k > 1)
      for (int v = 0; v < k; ++v) {
        Design n = d;
        n.starts[s].visits.erase(n.starts[s].visits.begin() + v);
        out.push_back(std::move(n));
      }
    if (k < o.max_visits_per_start)
      for (int z : p.space.z) {
        if (HasZ(st, z)) continue;
        Design n = d;
        n.starts[s].visits.push_back({z, p.rules.min_dwell_units});
        out.push_back(std::move(n));
      }
    if (!canonical) {
      for (int a = 0; a < k; ++a)
        for (int b = a + 1; b < k; ++b) {
          Design n = d;
          std::swap(n.starts[s].visits[a], n.starts[s].visits[b]);
          out.push_back(std::move(n));
        }
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) {
          if (a == b || st.visits[a].units <= p.rules.min_dwell_units) continue;
          Design n = d;
          const int moved = std::max(1, (st.visits[a].units - p.rules.min_dwell_units) / 4);
          n.starts[s].visits[a].units -= moved;
          n.starts[s].visits[b].units += moved;
          out.push_back(std::move(n));
        }
      for (int t = s + 1; t < S; ++t) {
        Design n = d;
        std::swap(n.starts[s], n.starts[t]);
        out.push_back(std::move(n));
      }
    }
    if (S > 1) {
      Design n = d;
      n.starts.erase(n.starts.begin() + s);
      out.push_back(std::move(n));
    }
  }
  if (S < o.max_starts)
    for (int xi : p.space.xi)
      for (int a = 0; a < static_cast<int>(p.space.azimuths_deg.size()); ++a)
        for (int z : p.space.z) {
          const int opposite = (z + 4) % 8;
          if (opposite < z || !std::count(p.space.z.begin(), p.space.z.end(), opposite)) continue;
          Design n = d;
          n.starts.push_back(
              {xi, a, {{z, p.rules.min_dwell_units}, {opposite, p.rules.min_dwell_units}}});
          out.push_back(std::move(n));
        }
  if (canonical)
    for (Design& n : out) Canonicalize(n);
  return out;
}

Design RandomDesign(const Problem& p, const SearchOptions& o, std::mt19937_64& rng) {
  auto pick = [&](int n) {
    return static_cast<int>(std::uniform_int_distribution<int>(0, n - 1)(rng));
  };
  Design d;
  const int S = o.max_starts <= 1 ? 1 : 2 + pick(std::max(1, std::min(o.max_starts, 4) - 1));
  for (int s = 0; s < S; ++s) {
    DesignStart st;
    st.xi = p.space.xi[static_cast<std::size_t>(pick(static_cast<int>(p.space.xi.size())))];
    st.azimuth = pick(static_cast<int>(p.space.azimuths_deg.size()));
    const int k = std::min(o.max_visits_per_start, 2 + pick(3));
    std::vector<int> z = p.space.z;
    std::shuffle(z.begin(), z.end(), rng);
    for (int v = 0; v < k && v < static_cast<int>(z.size()); ++v)
      st.visits.push_back({z[static_cast<std::size_t>(v)], p.rules.min_dwell_units});
    d.starts.push_back(st);
  }
  if (o.canonical) Canonicalize(d);
  return d;
}

}  // namespace

double Score(const Problem& p, const Design& d) {
  if (d.starts.empty()) return kInf;
  const std::optional<Evaluation> e = p.model->Evaluate(d);
  if (!e) return kInf;
  const double v = CriterionValue(p.criterion, e->cov, p.factor);
  return std::isfinite(v) ? v : kInf;
}

double Refill(const Problem& p, Design& d, bool equal_dwell) {
  d.starts.erase(std::remove_if(d.starts.begin(), d.starts.end(),
                                [](const DesignStart& s) { return s.visits.empty(); }),
                 d.starts.end());
  if (d.starts.empty()) return kInf;
  const double unit = p.rules.dwell_unit_s;
  const int min_units = std::max(1, p.rules.min_dwell_units);
  const int V = d.VisitCount();
  const StandTimeSplit t = StandTime(d, p.space, p.rules, p.timing);
  const double overhead = t.Total_s() - t.dwell_s;
  if (equal_dwell) {
    const double u = std::floor((p.budget_s - overhead) / (V * unit) + 1e-9);
    if (u < min_units) return kInf;
    for (DesignStart& s : d.starts)
      for (DesignVisit& v : s.visits) v.units = static_cast<int>(u);
    return Score(p, d);
  }
  std::vector<DesignVisit*> visits;
  long total = 0;
  for (DesignStart& s : d.starts)
    for (DesignVisit& v : s.visits) {
      v.units = std::max(v.units, min_units);
      visits.push_back(&v);
      total += v.units;
    }
  const long available = static_cast<long>(std::floor((p.budget_s - overhead) / unit + 1e-9));
  if (available < static_cast<long>(V) * min_units) return kInf;
  if (total > available) {  // over the budget: shorten the longest dwells
    for (long over = total - available; over > 0; --over)
      (*std::max_element(visits.begin(), visits.end(), [](auto* a, auto* b) {
        return a->units < b->units;
      }))->units -= 1;
  } else if (total < available) {  // spread what is left in proportion, largest remainder
    const long add = available - total;
    std::vector<std::pair<double, DesignVisit*>> rest;
    long given = 0;
    for (DesignVisit* v : visits) {
      const double share = static_cast<double>(add) * v->units / static_cast<double>(total);
      const long whole = static_cast<long>(std::floor(share));
      v->units += static_cast<int>(whole);
      given += whole;
      rest.push_back({share - static_cast<double>(whole), v});
    }
    std::stable_sort(rest.begin(), rest.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t i = 0; given < add; ++i, ++given) rest[i % rest.size()].second->units += 1;
  }
  return Score(p, d);
}

SearchResult ExchangeSearch(const Problem& p, const SearchOptions& o) {
  SearchResult best;
  best.value = kInf;
  best.method = "exchange";
  // Every restart's starting design first, in order: that is the only use of the random stream,
  // so the restarts can then descend in parallel and the answer (the first best in restart
  // order) is the one a sequential search finds, for any number of threads.
  struct Restart {
    Design cur;
    double val = kInf;
    long evaluations = 0;
  };
  std::vector<Restart> runs(static_cast<std::size_t>(std::max(0, o.restarts)));
  std::mt19937_64 rng(o.seed);
  for (Restart& r : runs)
    for (int tries = 0; tries < 50 && !std::isfinite(r.val); ++tries) {
      r.cur = RandomDesign(p, o, rng);
      r.val = Refill(p, r.cur, o.canonical);
      ++r.evaluations;
    }
  std::mutex progress_mutex;
  int done = 0;
  double best_so_far = kInf;
  auto descend = [&](Restart& r) {
    while (std::isfinite(r.val)) {
      double next_val = r.val;
      Design next;
      for (Design& n : Neighbours(p, o, r.cur)) {
        const double v = Refill(p, n, o.canonical);
        ++r.evaluations;
        if (v < next_val * (1.0 - 1e-12)) {
          next_val = v;
          next = std::move(n);
        }
      }
      if (!(next_val < r.val)) break;
      r.cur = std::move(next);
      r.val = next_val;
    }
    if (!o.progress) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    best_so_far = std::min(best_so_far, r.val);
    o.progress(++done, o.restarts, best_so_far);
  };
  const int threads =
      o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  oneapi::tbb::task_arena arena(std::max(1, threads));
  arena.execute([&] {
    oneapi::tbb::parallel_for(std::size_t{0}, runs.size(),
                              [&](std::size_t i) { descend(runs[i]); });
  });
  for (const Restart& r : runs) {
    best.evaluations += r.evaluations;
    if (r.val < best.value) {
      best.value = r.val;
      best.design = r.cur;
    }
  }
  return best;
}

namespace {

struct StartType {
  int azimuth, xi;
  std::vector<int> z;
};

std::vector<StartType> StartTypes(const Problem& p, const SearchOptions& o) {
  std::vector<StartType> types;
  std::vector<int> zs = p.space.z;
  std::sort(zs.begin(), zs.end());
  const int nz = static_cast<int>(zs.size());
  for (int a = 0; a < static_cast<int>(p.space.azimuths_deg.size()); ++a)
    for (int xi : p.space.xi)
      for (int mask = 1; mask < (1 << nz); ++mask) {
        StartType t{a, xi, {}};
        for (int i = 0; i < nz; ++i)
          if (mask & (1 << i)) t.z.push_back(zs[static_cast<std::size_t>(i)]);
        if (static_cast<int>(t.z.size()) <= o.max_visits_per_start) types.push_back(t);
      }
  std::sort(types.begin(), types.end(), [](const StartType& a, const StartType& b) {
    return std::tie(a.azimuth, a.xi, a.z) < std::tie(b.azimuth, b.xi, b.z);
  });
  return types;
}

}  // namespace

long EnumerationSize(const Problem& p, const SearchOptions& o, long limit) {
  const long n = static_cast<long>(StartTypes(p, o).size());
  // Multisets of 1..max_starts types: sum_k C(n + k - 1, k).
  long total = 0;
  for (int k = 1; k <= o.max_starts; ++k) {
    double c = 1;
    for (int i = 0; i < k; ++i) c = c * static_cast<double>(n + i) / (i + 1);
    total += static_cast<long>(std::min(c, static_cast<double>(limit) + 1));
    if (total > limit) return limit + 1;
  }
  return total;
}

SearchResult Enumerate(const Problem& p, const SearchOptions& o) {
  const std::vector<StartType> types = StartTypes(p, o);
  SearchResult best;
  best.value = kInf;
  best.method = "enumeration";
  std::vector<int> chosen;
  std::function<void(int)> walk = [&](int from) {
    if (!chosen.empty()) {
      Design d;
      for (int t : chosen) {
        const StartType& st = types[static_cast<std::size_t>(t)];
        DesignStart s{st.xi, st.azimuth, {}};
        for (int z : st.z) s.visits.push_back({z, 1});
        d.starts.push_back(s);
      }
      const double v = Refill(p, d, true);
      ++best.evaluations;
      if (v < best.value) best.value = v, best.design = d;
    }
    if (static_cast<int>(chosen.size()) == o.max_starts) return;
    for (int t = from; t < static_cast<int>(types.size()); ++t) {
      chosen.push_back(t);
      walk(t);
      chosen.pop_back();
    }
  };
  walk(0);
  return best;
}

SearchResult MinimumTimeSearch(Problem p, const SearchOptions& o, double target, double start_s,
                               double max_s, double* budget_s) {
  long evaluations = 0;
  auto at = [&](double b) {
    p.budget_s = b;
    SearchResult r = ExchangeSearch(p, o);
    evaluations += r.evaluations;
    return r;
  };
  // Bracket the shortest budget: halve from start_s while the targets are met, else double
  // until they are (up to max_s); then bisect to 1 %.
  double lo = 0, hi = std::min(start_s, max_s);
  SearchResult best = at(hi);
  if (best.value <= target) {
    for (double b = hi / 2; b > 60.0; b /= 2) {
      SearchResult r = at(b);
      if (!(r.value <= target)) {
        lo = b;
        break;
      }
      hi = b;
      best = std::move(r);
    }
  } else {
    while (!(best.value <= target)) {
      if (hi >= max_s)
        ThrowUnanswerable("optimize.target",
                          "no plan within " + FormatDouble(max_s / 3600.0) +
                              " h of stand time reaches the " + RequestField("target_sigma") +
                              " values (best: " + fmt::format("{:.3g}", std::sqrt(best.value)) +
                              " times the target); raise " + RequestField("max_stand_time_h"),
                          Reason::kUnobservable, {}, {{"max_stand_time_h", ""}});
      lo = hi;
      hi = std::min(2 * hi, max_s);
      best = at(hi);
    }
  }
  while (hi - lo > 0.01 * hi) {
    const double mid = 0.5 * (lo + hi);
    SearchResult r = at(mid);
    if (r.value <= target) {
      hi = mid;
      best = std::move(r);
    } else {
      lo = mid;
    }
  }
  *budget_s = hi;
  best.evaluations = evaluations;
  return best;
}

}  // namespace dtg::plan_opt

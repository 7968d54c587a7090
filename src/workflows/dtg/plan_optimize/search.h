// Plan search (issue 15): the design the stand can run within a stand-time budget that
// minimises a criterion (criterion.h) of the gyro parameters' Cramér–Rao covariance
// (information.h).
//
// Exchange search (Fedorov type, with restarts): from a random design (random starts, each at a
// random frame stop and base azimuth with a random opposite pair of platform stops, the dwell
// filling the budget), repeatedly take the best of every neighbouring design until none is
// better:
//   - a visit's platform stop exchanged for any other stop of the space,
//   - a start's frame stop or base azimuth exchanged,
//   - a visit removed or added (a new platform stop at the end of a start),
//   - a start removed, or added (an opposite pair at any frame stop and azimuth),
//   - two visits of a start, or two starts, swapped in order (travel),
//   - a quarter of one visit's dwell moved to another.
// After each exchange the dwell is refilled so that the design uses the budget: the time left
// (budget minus the stand time of StandTimeOfSteps) is spread over the visits in proportion
// to their dwell, in whole dwell units; a design over the budget loses units from its longest
// dwells. Every restart ends in a local optimum; the best of them is the answer.
//
// Enumeration: every design of a small space exactly (equal dwell, visits in ascending platform
// stop, starts in ascending (azimuth, frame stop, stops) order, up to max_starts starts). The
// exchange search run on that same restricted space (SearchOptions::canonical) reaches the
// enumeration's optimum, which is how tests/plan_optimize/search_test.cc checks it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "dtg/plan_optimize/criterion.h"
#include "dtg/plan_optimize/design.h"
#include "dtg/plan_optimize/information.h"
#include "dtg/request_checks.h"

namespace dtg::plan_opt {

struct Problem {
  const InformationModel* model = nullptr;
  StandSpace space;
  VisitRules rules;
  StandTiming timing;
  Criterion criterion = Criterion::kMinimax;
  Eigen::VectorXd factor;  // per gyro parameter of the model: w_p / s_p (0: not scored)
  double budget_s = 0.0;
};

// The search's limits: restarts, starts of a plan, visits of one start (a start visits each of
// the 8 platform stops at most once in a canonical design), threads (0: every core).
inline constexpr Range kRestartsRange{1.0, 1000.0};
inline constexpr Range kMaxStartsRange{1.0, 50.0};
inline constexpr Range kVisitsPerStartRange{1.0, 8.0};
inline constexpr Range kSearchThreadsRange{0.0, 1024.0};

struct SearchOptions {
  int restarts = 40;             // kRestartsRange
  int max_starts = 6;            // kMaxStartsRange
  int max_visits_per_start = 8;  // kVisitsPerStartRange (the request's max_positions_per_start)
  std::uint64_t seed = 1;
  // The enumeration's space: equal dwell, visits and starts in canonical order.
  bool canonical = false;
  // Restarts descend in parallel on this many threads (0: every core); the answer does not
  // depend on it (their starting designs are drawn first, in order).
  int threads = 0;
  // Called after each restart (done, of, best criterion value so far), one call at a time, from
  // the thread that finished it.
  std::function<void(int, int, double)> progress;
  // Throws dtg::Error (bad input, request.<field>) for a value out of range.
  void Validate() const;
};

struct SearchResult {
  Design design;
  double value = 0.0;  // criterion
  long evaluations = 0;
  std::string method;  // "exchange" or "enumeration"
};

// The criterion of `d` (after its dwell is refilled to the budget), +inf when infeasible or
// singular. Refill changes d's dwell units.
double Refill(const Problem& p, Design& d, bool equal_dwell);
double Score(const Problem& p, const Design& d);

SearchResult ExchangeSearch(const Problem& p, const SearchOptions& o);

// The number of designs Enumerate visits, saturating at `limit` + 1.
long EnumerationSize(const Problem& p, const SearchOptions& o, long limit);
SearchResult Enumerate(const Problem& p, const SearchOptions& o);

// The shortest stand-time budget at which `p`'s designs reach criterion <= target: bracketed by
// halving or doubling from start_s, then bisected to 1 %, the exchange search at each budget.
// Throws dtg::Error (unanswerable, `optimize.target`) when even max_s does not reach it.
SearchResult MinimumTimeSearch(Problem p, const SearchOptions& o, double target, double start_s,
                               double max_s, double* budget_s);

}  // namespace dtg::plan_opt

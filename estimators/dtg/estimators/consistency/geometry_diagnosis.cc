#include "dtg/estimators/consistency/geometry_diagnosis.h"

#include <fmt/format.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>

#include "dtg/calibration.h"
#include "dtg/estimators/consistency/statistics.h"

namespace dtg {

namespace {

// Set while a diagnosis runs on this thread: a hypothesis' re-fit that fails calls the joint
// fit's error path, which must not diagnose again.
thread_local int active_diagnoses = 0;

struct ActiveDiagnosis {
  ActiveDiagnosis() { ++active_diagnoses; }
  ~ActiveDiagnosis() { --active_diagnoses; }
  ActiveDiagnosis(const ActiveDiagnosis&) = delete;
  ActiveDiagnosis& operator=(const ActiveDiagnosis&) = delete;
};

// Ceres reports every failed Levenberg-Marquardt step (a Cholesky of a nearly singular system)
// as a glog warning on stderr. A hypothesis' re-fit may well fail so (that is its verdict), and a
// library prints nothing (docs/developing.md rule 7): warnings are muted while any diagnosis
// runs, on any thread, and the level restored when the last one ends.
class QuietSolver {
 public:
  QuietSolver() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (depth_++ == 0) {
      saved_ = FLAGS_minloglevel;
      FLAGS_minloglevel = std::max(saved_, static_cast<int>(google::GLOG_ERROR));
    }
  }
  ~QuietSolver() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--depth_ == 0) FLAGS_minloglevel = saved_;
  }
  QuietSolver(const QuietSolver&) = delete;
  QuietSolver& operator=(const QuietSolver&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int depth_ = 0;
  static inline int saved_ = 0;
};

// One stop's angles, read from files written with 17 digits, agree to far better than 1e-9 deg.
bool SameAngle(double a_deg, double b_deg) { return std::abs(a_deg - b_deg) < 1e-9; }

// Items in order of first appearance.
template <typename T>
void AddOnce(std::vector<T>* items, const T& item) {
  if (std::find(items->begin(), items->end(), item) == items->end()) items->push_back(item);
}

std::vector<double> AzimuthsOf(const MeasurementSet& set) {
  std::vector<double> out;
  for (const MeasurementRow& r : set.rows)
    if (std::none_of(out.begin(), out.end(),
                     [&](double a) { return SameAngle(a, r.base_azimuth_deg); }))
      out.push_back(r.base_azimuth_deg);
  return out;
}

// A start's frame angle; nullopt when its rows do not share one (then no frame hypothesis is
// made for it).
struct StartTheta {
  std::string start;
  std::optional<double> theta_deg;
};
std::vector<StartTheta> StartsOf(const MeasurementSet& set) {
  std::vector<StartTheta> out;
  for (const MeasurementRow& r : set.rows) {
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const StartTheta& s) { return s.start == r.start; });
    if (it == out.end()) {
      out.push_back({r.start, r.theta_deg});
    } else if (it->theta_deg && !SameAngle(*it->theta_deg, r.theta_deg)) {
      it->theta_deg.reset();
    }
  }
  return out;
}

// A row moved to another frame angle stands at the stop of the label with that (theta, phi), so
// it takes that label (and its passport angles); where the rows name no such label, a label of
// its own.
void MoveFrame(const std::vector<StandStop>& stops, double theta_deg, MeasurementRow* row) {
  row->theta_deg = theta_deg;
  for (const StandStop& s : stops)
    if (SameAngle(s.theta_deg, theta_deg) && SameAngle(s.phi_deg, row->phi_deg)) {
      row->position = s.label;
      return;
    }
  row->position = row->position + fmt::format("@theta{:g}", theta_deg);
}

// Collects hypotheses, dropping any whose rows equal the original's or an earlier one's.
class HypothesisList {
 public:
  HypothesisList(const MeasurementSet& set, int max) : max_(max) { seen_.insert(Key(set)); }
  bool Full() const { return static_cast<int>(list_.size()) >= max_; }
  void Add(GeometryFault fault, std::string description, MeasurementSet rows) {
    if (Full() || !seen_.insert(Key(rows)).second) return;
    list_.push_back({fault, std::move(description), std::move(rows)});
  }
  std::vector<GeometryHypothesis> Take() { return std::move(list_); }

 private:
  static std::string Key(const MeasurementSet& s) {
    std::string k;
    for (const MeasurementRow& r : s.rows)
      k += fmt::format("{}|{:.12g}|{:.12g}|{:.12g};", r.position, r.theta_deg, r.phi_deg,
                       r.base_azimuth_deg);
    return k;
  }
  int max_;
  std::set<std::string> seen_;
  std::vector<GeometryHypothesis> list_;
};

void BaseHypotheses(const MeasurementSet& set, HypothesisList* out) {
  const std::vector<double> az = AzimuthsOf(set);
  if (az.size() < 2) return;
  MeasurementSet never = set;
  for (MeasurementRow& r : never.rows) r.base_azimuth_deg = az[0];
  out->Add(
      GeometryFault::kBaseNotTurned,
      fmt::format("the base was not turned (every row at base azimuth {:g} deg, the first)", az[0]),
      std::move(never));
  for (size_t k = 1; k < az.size(); ++k) {
    MeasurementSet once = set;
    for (MeasurementRow& r : once.rows)
      if (SameAngle(r.base_azimuth_deg, az[k])) r.base_azimuth_deg = az[k - 1];
    out->Add(GeometryFault::kBaseNotTurned,
             fmt::format("the base was not turned to {:g} deg (those rows at {:g} deg, the "
                         "azimuth before)",
                         az[k], az[k - 1]),
             std::move(once));
  }
}

void FrameHypotheses(const MeasurementSet& set, HypothesisList* out) {
  const std::vector<StartTheta> starts = StartsOf(set);
  const std::vector<StandStop> stops = StandStopsOf(set);
  if (starts.empty() || !starts[0].theta_deg) return;
  bool turns = false;
  for (const MeasurementRow& r : set.rows)
    turns = turns || !SameAngle(r.theta_deg, *starts[0].theta_deg);
  if (!turns) return;
  MeasurementSet never = set;
  for (MeasurementRow& r : never.rows) MoveFrame(stops, *starts[0].theta_deg, &r);
  out->Add(GeometryFault::kFrameNotTurned,
           fmt::format("the frame was not turned (every row at theta {:g} deg, the first start's)",
                       *starts[0].theta_deg),
           std::move(never));
  for (size_t k = 1; k < starts.size(); ++k) {
    const StartTheta &prev = starts[k - 1], &s = starts[k];
    if (!prev.theta_deg || !s.theta_deg || SameAngle(*prev.theta_deg, *s.theta_deg)) continue;
    MeasurementSet stuck = set;
    for (MeasurementRow& r : stuck.rows)
      if (r.start == s.start) MoveFrame(stops, *prev.theta_deg, &r);
    out->Add(GeometryFault::kFrameNotTurned,
             fmt::format("the frame was not turned for start {} (its rows at theta {:g} deg, the "
                         "start before)",
                         s.start, *prev.theta_deg),
             std::move(stuck));
  }
}

// Positions x and y exchanged on the rows `in_scope` selects: each such row of x stood at y's
// stop (y's label, theta and phi) and the other way round.
template <typename Scope>
MeasurementSet Swapped(const MeasurementSet& set, const StandStop& x, const StandStop& y,
                       Scope in_scope) {
  MeasurementSet out = set;
  for (MeasurementRow& r : out.rows) {
    if (!in_scope(r)) continue;
    const StandStop* to = r.position == x.label ? &y : r.position == y.label ? &x : nullptr;
    if (!to) continue;
    r.position = to->label;
    r.theta_deg = to->theta_deg;
    r.phi_deg = to->phi_deg;
  }
  return out;
}

void SwapHypotheses(const MeasurementSet& set, HypothesisList* out) {
  const std::vector<StandStop> stops = StandStopsOf(set);
  std::vector<std::string> starts;
  for (const MeasurementRow& r : set.rows) AddOnce(&starts, r.start.str());
  auto starts_of = [&](const std::string& label) {
    std::vector<std::string> s;
    for (const MeasurementRow& r : set.rows)
      if (r.position == label) AddOnce(&s, r.start.str());
    return s;
  };
  for (size_t i = 0; i < stops.size(); ++i)
    for (size_t j = i + 1; j < stops.size(); ++j) {
      const StandStop &x = stops[i], &y = stops[j];
      if (SameAngle(x.theta_deg, y.theta_deg) && SameAngle(x.phi_deg, y.phi_deg)) continue;
      // Two stops are confused where one start visits both (a platform turned to the wrong
      // stop, a code read one slot off); stops of different starts never share a visit.
      std::vector<std::string> shared;
      const std::vector<std::string> sx = starts_of(x.label), sy = starts_of(y.label);
      for (const std::string& s : sx)
        if (std::find(sy.begin(), sy.end(), s) != sy.end()) shared.push_back(s);
      if (shared.empty()) continue;
      out->Add(GeometryFault::kPositionsSwapped,
               fmt::format("positions {} and {} swapped", x.label, y.label),
               Swapped(set, x, y, [](const MeasurementRow&) { return true; }));
      // One start's swap (a mislabelled visit) differs from the plan's only where the labels
      // are visited in more than one start.
      if (sx.size() < 2 && sy.size() < 2) continue;
      for (const std::string& s : shared)
        out->Add(GeometryFault::kPositionsSwapped,
                 fmt::format("positions {} and {} swapped in start {}", x.label, y.label, s),
                 Swapped(set, x, y, [&](const MeasurementRow& r) { return r.start == s; }));
    }
}

constexpr const char* kNoRedundancy = "no degrees of freedom";

FitVerdict Judge(const Misfit& m, double noise_dof, double alpha) {
  FitVerdict v;
  if (m.dof <= 0) {
    v.failure = kNoRedundancy;
    return v;
  }
  v.fitted = true;
  v.misfit = m;
  v.p_value = FisherUpperTail(m.chi2 / m.dof, m.dof, noise_dof);
  v.consistent = v.p_value >= alpha;
  return v;
}

FitVerdict Refit(const MeasurementSet& rows, const GeometryDiagnosisInput& in, double noise_dof) {
  JointOptions o = in.fit;
  o.allow_unobservable = true;
  o.loss = JointLoss::kNone;
  o.drift_walk_deg_h_rth = 0.0;
  o.walk_K_deg_h_mA.clear();
  o.max_iterations = std::min(o.max_iterations, in.max_iterations);
  FitVerdict v;
  try {
    const CalibrationResult r = JointCalibration(rows, in.passport, in.site, o);
    if (!r.chi2) {
      v.failure = "no chi2";
      return v;
    }
    // Null directions (allowed above) are not fitted parameters: they take no degree of freedom.
    return Judge({*r.chi2, r.dof + r.parameter_count - r.rank}, noise_dof, in.alpha);
  } catch (const Error& e) {
    v.failure = e.id();
  }
  return v;
}

double NoiseDof(const GeometryDiagnosisInput& in) {
  if (in.noise_dof) return *in.noise_dof;
  double smallest = std::numeric_limits<double>::infinity();
  for (const MeasurementRow& r : in.set->rows) {
    if (!r.sigma_dof) return std::numeric_limits<double>::infinity();
    smallest = std::min(smallest, *r.sigma_dof);
  }
  return smallest;
}

std::string FitWords(const FitVerdict& v) {
  if (!v.fitted) return fmt::format("no answer ({})", v.failure);
  return fmt::format("chi2 {:.4g} for {} degrees of freedom (p = {:.2g})", v.misfit.chi2,
                     v.misfit.dof, v.p_value);
}

// The kinds of fault among `tested`, in words.
std::string KindsTested(const std::vector<HypothesisVerdict>& tested) {
  std::vector<std::string> kinds;
  for (const HypothesisVerdict& h : tested)
    AddOnce(&kinds, std::string(h.fault == GeometryFault::kBaseNotTurned    ? "base not turned"
                                : h.fault == GeometryFault::kFrameNotTurned ? "frame not turned"
                                                                            : "two positions "
                                                                              "swapped"));
  return fmt::format("{}", fmt::join(kinds, ", "));
}

std::string Summary(const GeometryDiagnosis& d) {
  const std::string as_labelled = "as labelled, " + FitWords(d.original);
  if (const HypothesisVerdict* c = d.Cause())
    return fmt::format(
        "diagnosis: likely cause: {}. Re-fitted so, the rows give {}; {}. None of the other {} "
        "geometry faults tested ({}) fits.",
        c->description, FitWords(c->fit), as_labelled, d.tested.size() - 1, KindsTested(d.tested));
  if (!d.consistent.empty()) {
    std::string list;
    for (size_t k = 0; k < d.consistent.size() && k < 6; ++k) {
      const HypothesisVerdict& h = d.tested[d.consistent[k]];
      list += fmt::format("\n    {}: {}", h.description, FitWords(h.fit));
    }
    if (d.consistent.size() > 6) list += fmt::format("\n    ... {} in all", d.consistent.size());
    return fmt::format(
        "diagnosis: the data cannot tell which geometry fault it is ({}); each of these makes "
        "the rows consistent:{}",
        as_labelled, list);
  }
  const HypothesisVerdict* best = nullptr;
  for (const HypothesisVerdict& h : d.tested)
    if (h.fit.fitted && (!best || h.fit.misfit.chi2 / h.fit.misfit.dof <
                                      best->fit.misfit.chi2 / best->fit.misfit.dof))
      best = &h;
  std::string out = fmt::format(
      "diagnosis: none of the {} geometry faults tested ({}) makes the rows consistent ({})",
      d.tested.size(), KindsTested(d.tested), as_labelled);
  if (best)
    out += fmt::format("; the closest, {}, gives {}", best->description, FitWords(best->fit));
  return out + ".";
}

}  // namespace

std::vector<GeometryHypothesis> GeometryHypotheses(const MeasurementSet& set, int max_hypotheses) {
  HypothesisList list(set, max_hypotheses);
  BaseHypotheses(set, &list);
  FrameHypotheses(set, &list);
  SwapHypotheses(set, &list);
  return list.Take();
}

const HypothesisVerdict* GeometryDiagnosis::Cause() const {
  if (!ran || original.consistent || consistent.size() != 1) return nullptr;
  return &tested[consistent.front()];
}

GeometryDiagnosis DiagnoseGeometry(const GeometryDiagnosisInput& in) {
  GeometryDiagnosis d;
  if (active_diagnoses > 0 || !in.set || in.set->rows.empty()) return d;
  const ActiveDiagnosis active;
  const MeasurementSet& set = *in.set;
  const double noise_dof = NoiseDof(in);
  if (!set.rows.front().sigma_J_mA) {
    d.summary =
        "diagnosis: the rows carry no sigma columns, so no geometry fault (base or frame not "
        "turned, two positions swapped) can be tested against the noise";
    return d;
  }
  if (in.original) {
    d.original = Judge(*in.original, noise_dof, in.alpha);
    // A consistent stopping point or unobservable fit, or rows with no redundancy to be
    // inconsistent: the failure is the plan's or the solver's, not a fault of the geometry.
    if (d.original.consistent || in.original->dof <= 0) return d;
  }
  if (static_cast<int>(set.rows.size()) > in.max_rows) {
    d.summary = fmt::format(
        "diagnosis: geometry faults not tested ({} rows, more than {}: each would be a full "
        "re-fit)",
        set.rows.size(), in.max_rows);
    return d;
  }
  std::vector<GeometryHypothesis> hypotheses = GeometryHypotheses(set, in.max_hypotheses);
  if (hypotheses.empty()) return d;
  const QuietSolver quiet;
  if (!in.original) {
    d.original = Refit(set, in, noise_dof);
    if (d.original.consistent || d.original.failure == kNoRedundancy) {
      d.summary = fmt::format(
          "diagnosis: a joint re-fit of the rows as labelled gives {}, so no geometry fault can "
          "be told from them",
          FitWords(d.original));
      return d;
    }
  }
  d.ran = true;
  for (GeometryHypothesis& h : hypotheses) {
    HypothesisVerdict v;
    v.fault = h.fault;
    v.description = std::move(h.description);
    v.fit = Refit(h.rows, in, noise_dof);
    if (v.fit.consistent) d.consistent.push_back(static_cast<int>(d.tested.size()));
    d.tested.push_back(std::move(v));
  }
  d.summary = Summary(d);
  return d;
}

Error WithGeometryDiagnosis(const Error& error, const GeometryDiagnosisInput& in) {
  const GeometryDiagnosis d = DiagnoseGeometry(in);
  if (d.summary.empty()) return error;
  return Error(error.kind(), error.id(), error.message_template() + "\n  " + d.summary,
               error.reason(), error.iteration_state(), error.facts());
}

}  // namespace dtg

#include "dtg/study/study_runner.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <mutex>

#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/study/trial_seed.h"
#include "dtg/study/worst_pattern.h"
#include "dtg/units.h"

namespace dtg::study {

namespace {

double Value(const GridPoint& g, const char* axis, double fallback) {
  const auto it = g.values.find(axis);
  return it == g.values.end() ? fallback : it->second;
}

ScoredValues TruthVector(const GyroParameters& g) {
  ScoredValues v{};
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = g.Value(kGyroParameterTable[k]);
  return v;
}

// The worst sign pattern depends only on the plan and the nominal gyro: found once per spec.
const std::map<std::string, std::array<int, 3>>& WorstPatternOf(const StudySpec& spec) {
  static std::mutex mu;
  static std::map<std::string, std::map<std::string, std::array<int, 3>>> cache;
  std::lock_guard<std::mutex> lock(mu);
  const std::string key = spec.plan_path + "|" + spec.gyro_path;
  auto it = cache.find(key);
  if (it == cache.end()) {
    std::vector<LabelledPosition> positions;
    for (const PlannedStart& s : spec.plan.starts)
      for (const PlannedPosition& p : s.positions)
        positions.push_back({p.label, s.id, p.theta_deg, p.phi_deg});
    it = cache
             .emplace(key, WorstSignPattern(positions, spec.gyro.parameters,
                                            MakeSite(spec.latitude_deg, spec.height_m)))
             .first;
  }
  return it->second;
}

void Score(const CalibrationResult& c, const ScoredValues& truth, MethodOutcome* out) {
  const GyroCalibration& g = c.gyros.at(0);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Estimate& e = g.parameters.at(kScoredParameters[k]);
    out->error[k] = e.value - truth[k];
    out->sigma[k] = e.sigma;
  }
}

}  // namespace

std::pair<long, long> ShardRange(long total, int k, int n) {
  return {total * (k - 1) / n, total * k / n};
}

std::vector<PointSetup> PreparePoints(const StudySpec& spec) {
  std::vector<PointSetup> points;
  for (const GridPoint& g : spec.Grid()) {
    PointSetup ps;
    sim::GyroDescription& gyro = ps.gyro;
    gyro = spec.gyro;
    sim::GyroNoise& noise = gyro.noise;
    noise.noise_current_sigma_mA = Value(g, "noise_current_sigma_mA", noise.noise_current_sigma_mA);
    noise.adc_bits = static_cast<int>(Value(g, "adc_bits", noise.adc_bits));
    noise.turn_on_spread_deg_h = Value(g, "turn_on_spread_deg_h", noise.turn_on_spread_deg_h);
    noise.drift_random_walk_deg_h_per_rth =
        Value(g, "drift_random_walk_deg_h_per_rth", noise.drift_random_walk_deg_h_per_rth);
    noise.lock_repeatability_arcsec =
        Value(g, "lock_repeatability_arcsec", noise.lock_repeatability_arcsec);
    TestPlan& plan = ps.plan;
    plan = spec.plan;
    const int repeats = static_cast<int>(Value(g, "repeats", 1));
    if (repeats > 1) {
      std::vector<PlannedStart> all;
      for (int r = 1; r <= repeats; ++r)
        for (PlannedStart s : spec.plan.starts) {
          s.id += "_rep" + std::to_string(r);
          all.push_back(s);
        }
      plan.starts = all;
    }
    ps.azimuth_error_deg = Value(g, "base_azimuth_error_deg", 0.0);
    const double azimuth_known_deg = Value(g, "base_azimuth_deg", 0.0);
    for (PlannedStart& s : plan.starts) {
      // The truth; the file keeps the nominal value, which includes the known turn.
      s.base_azimuth_deg += azimuth_known_deg + ps.azimuth_error_deg;
      for (PlannedPosition& p : s.positions) p.dwell_s = Value(g, "dwell_s", p.dwell_s);
    }
    ps.misalignment_rad = Value(g, "misalignment_deg", 0.0) * kDegToRad;
    ps.passport_sigma_rad = Value(g, "passport_error_deg", 0.0) * kDegToRad;
    ps.site_true = MakeSite(spec.latitude_deg, spec.height_m);
    ps.site_told = MakeSite(spec.latitude_deg + Value(g, "latitude_error_deg", 0.0), spec.height_m);
    points.push_back(std::move(ps));
  }
  return points;
}

TrialRow RunTrial(const StudySpec& spec, const std::vector<PointSetup>& points, long trial,
                  bool sigmas) {
  TrialRow row;
  row.trial = trial;
  row.point = static_cast<int>(trial / spec.trials_per_point);
  const PointSetup& point = points.at(row.point);
  const sim::GyroDescription& gyro = point.gyro;
  const TestPlan& plan = point.plan;
  const double azimuth_error_deg = point.azimuth_error_deg;
  sim::NormalSource rng(TrialSeed(spec.seed, static_cast<std::uint64_t>(trial)));

  // The stand's true orientation errors, and the passport the estimators are given.
  const double m_rad = point.misalignment_rad;
  const double passport_sigma_rad = point.passport_sigma_rad;
  StandPassport truth, known;
  const auto* worst = spec.worst_pattern ? &WorstPatternOf(spec) : nullptr;
  for (const PlannedStart& s : spec.plan.starts)
    for (const PlannedPosition& p : s.positions) {
      if (truth.positions.count(p.label)) continue;
      PassportEntry& t = truth.positions[p.label];
      PassportEntry& k = known.positions[p.label];
      for (int a = 0; a < 3; ++a) {
        // Uniform in [-m, m] from the Gaussian source's engine-independent stream.
        const double u = std::erf(rng.Standard() / std::sqrt(2.0));  // N(0,1) -> U(-1, 1)
        t.angles_rad[a] = worst ? worst->at(p.label)[a] * m_rad : u * m_rad;
        k.angles_rad[a] = t.angles_rad[a] + rng.Gaussian(passport_sigma_rad);
        // Priors for joint-passport: the passport's own uncertainty, at least 10 arcsec.
        k.sigma_rad[a] = std::max(passport_sigma_rad, 10.0 * kArcsecToRad);
      }
    }

  const Site& site_true = point.site_true;
  const Site& site_told = point.site_told;
  sim::StaticSimulationOptions sim_options;
  sim_options.level = sim::StaticSimulationOptions::Level::kMeans;
  sim::StaticSimulation simulation =
      sim::SimulateStatic(plan, gyro, truth, site_true, rng, sim_options);
  MeasurementSet& set = simulation.measurements;
  for (MeasurementRow& r : set.rows) r.base_azimuth_deg -= azimuth_error_deg;
  const ScoredValues truth_vector = TruthVector(gyro.parameters);
  const std::string gyro_id = set.rows.front().gyro;

  for (Method method : spec.methods) {
    MethodOutcome out;
    CalibrationOptions options;
    options.seed_sigmas = sigmas;
    options.analyse_residuals = false;  // studies score the values; the gate is for certificates
    options.propagate_passport = false;
    StandPassport passport = known;
    switch (method) {
      case Method::kAnalyticIdeal:
        passport = StandPassport{};
        options.method = dtg::Method::kAnalytic;
        break;
      case Method::kAnalyticPassport:
        options.method = dtg::Method::kAnalytic;
        break;
      case Method::kIterative:
        options.method = dtg::Method::kIterative;
        break;
      case Method::kJoint:
      case Method::kJointPassport:
        options.method = dtg::Method::kJoint;
        options.joint.estimate_passport = method == Method::kJointPassport;
        options.joint.allow_unobservable = true;
        break;
    }
    try {
      const CalibrationResult c = Calibrate(set, passport, site_told, options);
      Score(c, truth_vector, &out);
      if (options.method == dtg::Method::kIterative) {
        out.iterations = c.details.iterations.value_or(0);
        out.spectral_radius = c.details.spectral_radius.value_or(0.0);
      }
      if (!c.unobservable.empty()) out.status = "unobservable";
    } catch (const Error& e) {
      out.status = e.reason() == Reason::kSingular   ? "singular"
                   : e.reason() == Reason::kDiverged ? "diverged"
                                                     : "failed";
      out.iterations = e.iteration_state().iterations;
      out.spectral_radius = e.iteration_state().spectral_radius;
    }
    row.methods.push_back(out);
  }
  return row;
}

void RunOptions::Validate() const {
  CheckInRange("request.threads", "threads", threads, kStudyThreadsRange, "");
  if (first_trial < 0 || (last_trial >= 0 && first_trial > last_trial))
    ThrowBadInput("study.range", "empty or invalid trial range");
}

std::vector<TrialRow> RunTrials(const StudySpec& spec, const RunOptions& options) {
  options.Validate();
  const long total = spec.TotalTrials();
  const long first = options.first_trial;
  const long last = options.last_trial < 0 ? total : std::min(options.last_trial, total);
  if (first > last) ThrowBadInput("study.range", "empty or invalid trial range");
  if (spec.worst_pattern) WorstPatternOf(spec);  // once, before the workers start
  const std::vector<PointSetup> points = PreparePoints(spec);
  std::vector<TrialRow> rows(static_cast<size_t>(last - first));
  std::atomic<long> done{0};
  auto body = [&](const tbb::blocked_range<long>& r) {
    for (long t = r.begin(); t != r.end(); ++t) {
      rows[static_cast<size_t>(t - first)] = RunTrial(spec, points, t, options.sigmas);
      const long d = ++done;
      if (options.progress) options.progress(d);
    }
  };
  if (options.threads == 1) {
    body(tbb::blocked_range<long>(first, last));
  } else {
    std::unique_ptr<tbb::global_control> limit;
    if (options.threads > 1)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    options.threads);
    tbb::parallel_for(tbb::blocked_range<long>(first, last, 16), body);
  }
  return rows;
}

}  // namespace dtg::study

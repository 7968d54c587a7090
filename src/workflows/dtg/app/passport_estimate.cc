#include "dtg/app/passport_estimate.h"

#include <fmt/format.h>

#include <Eigen/QR>
#include <cmath>
#include <filesystem>

#include "dtg/app/output_paths.h"
#include "dtg/app/session_export.h"
#include "dtg/app/session_sets.h"
#include "dtg/app/session_site.h"
#include "dtg/app/version.h"
#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "dtg/estimators/consistency/statistics.h"
#include "dtg/estimators/joint/gauge_variance.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/measurement_merge.h"
#include "dtg/parameters.h"
#include "dtg/passport_priors.h"
#include "dtg/units.h"

namespace dtg::app {

namespace {

// A column name of the joint fit ("Kx", "Kx[g1]", "w0x[s1]", "alpha[1A]") is a gyro parameter.
bool IsGyroParameter(const std::string& column) {
  const std::string name = column.substr(0, column.find('['));
  for (const ParameterInfo& p : kGyroParameterTable)
    if (name == p.name) return true;
  return false;
}

// The free estimate reduced to the kinematic model (FitKinematicStand): its minimal set with
// covariance, the angles it predicts at the source positions, the reduction's chi2 in the record.
// The stand's stated 1-sigma of its common rotation about case z, 0 when the free fit held
// none: the lab's gauge prior, else the positions' gamma scatter (a kinematic stand's common
// part, the mounting's rotation, is one error source among several of the scatter's size).
double CommonGammaSigma(const CalibrationResult& fit, const GaugeVariance& gauge) {
  for (const InnerConstraint& c : fit.details.inner_constraints) {
    bool gamma_only = true;
    for (const auto& [label, w] : c.weights) gamma_only = gamma_only && !w[0] && !w[1];
    if (gamma_only) return gauge.given ? gauge.sigma_rad.front() : gauge.scatter_rad[kGamma];
  }
  return 0.0;
}

// The source stops of the covariance's labels, in its order, and their angles.
std::vector<StandStop> StopsOfLabels(const MeasurementSet& set, const StandPassport& p,
                                     Eigen::VectorXd* angles_rad) {
  const std::vector<StandStop> all = StandStopsOf(set);
  std::vector<StandStop> stops;
  angles_rad->resize(3 * static_cast<int>(p.covariance_labels.size()));
  for (size_t i = 0; i < p.covariance_labels.size(); ++i) {
    const std::string& label = p.covariance_labels[i];
    for (const StandStop& s : all)
      if (s.label == label) stops.push_back(s);
    for (int k = 0; k < 3; ++k) (*angles_rad)[3 * int(i) + k] = p.positions.at(label).angles_rad[k];
  }
  return stops;
}

void ReduceToKinematic(const MeasurementSet& set, const PassportEstimateRequest& o,
                       double common_gamma_sigma_rad, PassportEstimate* out) {
  StandPassport& p = out->passport;
  Eigen::VectorXd e;
  const std::vector<StandStop> stops = StopsOfLabels(set, p, &e);
  const KinematicFit kf = FitKinematicStand(stops, e, p.covariance_rad2, false);
  KinematicPassportModel m;
  m.parameterization = kf.parameterization;
  m.values_rad = kf.values_rad;
  m.covariance_rad2 = kf.covariance_rad2;
  m.stand = kf.parameterization.StandOf(kf.values_rad);
  if (common_gamma_sigma_rad > 0) {
    // The kinematic set's gauge is the same common rotation (mean gamma of H p = 0, which the
    // reduction fixes): the free passport's stated variance along it carries over, along the
    // p that turns every position's gamma alike.
    const Eigen::MatrixXd H = kf.parameterization.Jacobian(stops);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(H.rows());
    for (Eigen::Index i = kGamma; i < g.size(); i += 3) g[i] = 1.0;
    const Eigen::VectorXd v = H.colPivHouseholderQr().solve(g);
    if ((H * v - g).norm() < 1e-6 * g.norm())
      m.covariance_rad2 += common_gamma_sigma_rad * common_gamma_sigma_rad * v * v.transpose();
  }
  if (o.unvisited_index_sigma_arcsec) {
    m.unvisited_index_sigma_rad = *o.unvisited_index_sigma_arcsec * kArcsecToRad;
  } else {
    // The spread of each drive's index errors about their mean (what an unvisited stop's own
    // part is assumed to scatter like), pooled over both drives; at least the largest sigma.
    const int fk = static_cast<int>(m.parameterization.frame_stops_deg.size());
    const int n = m.parameterization.size();
    double sum2 = 0, largest_sigma = 0;
    int dof = 0;
    for (const auto& [begin, end] : {std::pair<int, int>{3, 3 + fk}, {3 + fk, n}}) {
      if (end <= begin) continue;
      const double mean = kf.values_rad.segment(begin, end - begin).mean();
      for (int i = begin; i < end; ++i) {
        sum2 += (kf.values_rad[i] - mean) * (kf.values_rad[i] - mean);
        largest_sigma = std::max(largest_sigma, std::sqrt(kf.covariance_rad2(i, i)));
      }
      dof += end - begin - 1;
    }
    m.unvisited_index_sigma_rad = std::max(dof > 0 ? std::sqrt(sum2 / dof) : 0.0, largest_sigma);
  }
  p.model = "kinematic";
  p.kinematic = m;
  const StandPassport predicted = PassportAtPositions(p, stops, "passport estimate");
  p.positions = predicted.positions;
  p.covariance_labels.clear();
  p.covariance_rad2.resize(0, 0);
  p.estimation["model"] = "kinematic";
  p.estimation["kinematic_chi2"] = kf.chi2;
  p.estimation["kinematic_dof"] = kf.dof;
  p.estimation["kinematic_p_value"] =
      kf.dof > 0 ? nlohmann::ordered_json(ChiSquaredUpperTail(kf.chi2, kf.dof))
                 : nlohmann::ordered_json();
  out->kinematic = kf;
  // The free fit's weak directions are the free angles'; the kinematic set has none (else the
  // reduction refused), so the passport's are what the kinematic model leaves.
  out->directions.clear();
  p.estimation["weak_directions"] = nlohmann::ordered_json::array();
}

// The directions the fit's inner constraints held get their variance (gauge_variance.h), and the
// entries' sigmas follow the covariance.
GaugeVariance StateGauge(const CalibrationResult& fit, const PassportEstimateRequest& o,
                         HeldDirectionSize size, StandPassport* p) {
  std::vector<std::array<double, 3>> angles;
  for (const std::string& label : p->covariance_labels)
    angles.push_back(p->positions.at(label).angles_rad);
  const std::optional<double> given =
      o.gauge_prior_arcsec ? std::optional<double>(*o.gauge_prior_arcsec * kArcsecToRad)
                           : std::nullopt;
  const GaugeVariance g = AddGaugeVariance(fit.details.inner_constraints, p->covariance_labels,
                                           angles, given, size, &p->covariance_rad2);
  for (size_t i = 0; i < p->covariance_labels.size(); ++i) {
    PassportEntry& e = p->positions.at(p->covariance_labels[i]);
    for (int k = 0; k < 3; ++k) {
      const double v = p->covariance_rad2(3 * int(i) + k, 3 * int(i) + k);
      if (e.sigma_rad[k] && v > 0) e.sigma_rad[k] = std::sqrt(v);
    }
  }
  return g;
}

// The kind of stand the free angles say, for the size of the held directions without a gauge
// prior (gauge_variance.h). Angles some kinematic stand explains (the reduction's chi2 at
// p >= kSharedSourcesAlpha, on the covariance with the held directions at their independent
// size) come from error sources the positions share: one of them, the mounting's rotation
// about z, is as large as the scatter. Angles none explains, or too few to tell, err
// independently. *p_value: the reduction's, when it ran.
constexpr double kSharedSourcesAlpha = 0.01;
HeldDirectionSize KindOfStand(const MeasurementSet& set, const CalibrationResult& fit,
                              const PassportEstimateRequest& o, const StandPassport& free,
                              std::optional<double>* p_value) {
  StandPassport trial = free;
  StateGauge(fit, o, HeldDirectionSize::kIndependent, &trial);
  Eigen::VectorXd e;
  const std::vector<StandStop> stops = StopsOfLabels(set, trial, &e);
  if (stops.size() != trial.covariance_labels.size()) return HeldDirectionSize::kIndependent;
  try {
    const KinematicFit kf = FitKinematicStand(stops, e, trial.covariance_rad2, true);
    if (kf.dof <= 0) return HeldDirectionSize::kIndependent;
    *p_value = ChiSquaredUpperTail(kf.chi2, kf.dof);
  } catch (const Error&) {  // no kinematic stand fits these stops: nothing to tell
    return HeldDirectionSize::kIndependent;
  }
  return **p_value >= kSharedSourcesAlpha ? HeldDirectionSize::kCommon
                                          : HeldDirectionSize::kIndependent;
}

}  // namespace

void PassportEstimateRequest::Validate() const {
  std::vector<NamedPath> inputs;
  for (const std::string& f : files) inputs.push_back({"measurements", f});
  inputs.push_back({"archive", archive});
  inputs.push_back({"site", site_spec.site_file});
  CheckOutputPaths(inputs, {{"out", out}});  // store writes into the archive: meant
  if (files.empty() && sessions.empty())
    ThrowBadField("request.inputs",
                  "passport estimate needs " + RequestField("measurements") + " or " +
                      RequestField("sessions"),
                  {"measurements", "", "", "", {}});
  CheckNeeds("request.archive", "sessions", !sessions.empty(), {{"archive", ""}}, !archive.empty());
  CheckNeeds("request.archive", "store", store, {{"archive", ""}}, !archive.empty());
  CheckOneOf("request.model", "model", model, {"free", "kinematic"});
  if (unvisited_index_sigma_arcsec) {
    CheckInRange("request.unvisited_index_sigma_arcsec", "unvisited_index_sigma_arcsec",
                 *unvisited_index_sigma_arcsec, kUnvisitedIndexSigmaRange_arcsec, "arcsec");
    CheckNeeds("request.model", "unvisited_index_sigma_arcsec", true, {{"model", "kinematic"}},
               model == "kinematic");
  }
  if (gauge_prior_arcsec)
    CheckInRange("request.gauge_prior_arcsec", "gauge_prior_arcsec", *gauge_prior_arcsec,
                 kGaugePriorRange_arcsec, "arcsec");
  if (require_output && out.empty() && !store)
    ThrowBadField("request.output",
                  "give " + RequestField("out") + ", " + RequestField("store", "true") + " (into " +
                      RequestField("archive") + "), or both",
                  {"out", "", "", "", {{"out", ""}, {"store", "true"}}});
  if (store && !hw::IsServerLocation(archive) && !std::filesystem::exists(archive))
    ThrowBadInput("archive.missing", archive + ": no such archive");
  fit.Validate();
}

PassportEstimate EstimatePassport(const PassportEstimateRequest& o) {
  o.Validate();
  const bool spec_given = !o.site_spec.latitude_text.empty() || !o.site_spec.site_file.empty();
  const std::optional<Site> site_given = o.site       ? o.site
                                         : spec_given ? std::optional<Site>(o.site_spec.Resolve())
                                                      : std::nullopt;
  PassportEstimate out;
  std::vector<NamedSet> sets;
  std::optional<Site> site = site_given;
  std::string stand = o.stand;
  double walk_of_sessions = 0.0;
  for (const std::string& f : o.files) {
    if (!site)
      ThrowBadField("request.site",
                    "measurement files need the site: " + RequestField("lat_deg") + " (and " +
                        RequestField("height_m") + ") or " + RequestField("site"),
                    {"lat_deg", "", "", "", {}});
    sets.push_back({SourceStem(f), ReadMeasurementsCsv(f)});
    out.sources.push_back(f);
  }
  if (!o.sessions.empty()) {
    ArchivedSets a = LoadArchivedSessions(o.archive, o.sessions, site);
    site = a.site;
    if (stand.empty()) stand = a.stand;
    walk_of_sessions = a.simulated_drift_walk_deg_h_rth;
    for (NamedSet& s : a.sets) sets.push_back(std::move(s));
    for (const std::string& s : a.sources) out.sources.push_back(s);
  }
  const MeasurementSet set = MergeMeasurementSets(std::move(sets));
  const StandPassport priors = o.fit.WithPriors(StandPassport{}, set);
  CalibrationOptions c;
  o.fit.ApplyTo(&c);
  // The walk not given: the simulated gyro's for sim sessions (as certify takes it), else 0.
  if (!o.fit.drift_walk_deg_h_rth) c.drift_walk_deg_h_rth = walk_of_sessions;
  c.method = Method::kJoint;
  c.joint.estimate_passport = true;
  // The kinematic model may determine what the free angles alone cannot (e.g. the common tilt
  // of each start): its own analysis (FitKinematicStand) decides, on the free fit's information.
  if (o.model == "kinematic") c.joint.allow_unobservable = true;
  c.joint.unobservable_remedies = {
      {"level_prior_arcsec", ""}, {"azimuth_prior_arcsec", ""}, {"model", "kinematic"}};
  out.fit = Calibrate(set, priors, *site, c);
  out.fit.site = ResultSiteOf(*site);

  StandPassport& p = out.passport;
  p.stand = stand.empty() ? "stand" : stand;
  p.model = "free";
  for (const auto& [label, a] : *out.fit.passport_deg) {
    PassportEntry e;
    for (int k = 0; k < 3; ++k) {
      e.angles_rad[k] = a[k].value * kDegToRad;
      if (a[k].sigma) e.sigma_rad[k] = std::max(*a[k].sigma * kDegToRad, 1e-9 * kDegToRad);
    }
    p.positions[label] = e;
  }
  p.covariance_labels = out.fit.passport_labels;
  p.covariance_rad2 = out.fit.passport_covariance_rad2;
  // The kinematic model states the common rotation itself (ReduceToKinematic), the free one by
  // the kind of stand its angles say.
  std::optional<double> kind_p_value;
  const HeldDirectionSize size = o.model == "free" && !o.gauge_prior_arcsec
                                     ? KindOfStand(set, out.fit, o, p, &kind_p_value)
                                     : HeldDirectionSize::kIndependent;
  const GaugeVariance gauge = StateGauge(out.fit, o, size, &p);
  for (const UnobservableDirection& d : out.fit.unobservable) {
    PassportDirection pd;
    pd.parameters = d.parameters;
    pd.weights = d.weights;
    pd.relative_singular_value = d.relative_singular_value;
    pd.harmless = true;
    for (const std::string& name : d.parameters)
      pd.harmless = pd.harmless && !IsGyroParameter(name);
    out.directions.push_back(pd);
  }
  nlohmann::ordered_json est;
  est["created_utc"] = hw::UtcNow();
  est["software"] = kSoftwareVersion;
  est["sources"] = out.sources;
  nlohmann::ordered_json gyros = nlohmann::ordered_json::array();
  for (const GyroCalibration& g : out.fit.gyros) gyros.push_back(g.id);
  est["gyros"] = gyros;
  est["site"] = ResultSiteJson(*out.fit.site);
  est["model"] = "free";
  est["gauge"] = out.fit.details.gauge.empty() ? "priors" : out.fit.details.gauge;
  if (!gauge.sigma_rad.empty()) {
    nlohmann::ordered_json g;
    g["source"] = gauge.given ? "gauge_prior_arcsec" : "scatter of the positions' angles";
    if (!gauge.given) {
      g["size"] = gauge.size == HeldDirectionSize::kCommon ? "common" : "independent";
      if (kind_p_value) g["kinematic_p_value"] = *kind_p_value;
    }
    nlohmann::ordered_json sig = nlohmann::ordered_json::array();
    for (double s : gauge.sigma_rad) sig.push_back(s / kArcsecToRad);
    g["sigma_arcsec"] = sig;
    if (!gauge.given)
      g["scatter_arcsec"] = {gauge.scatter_rad[0] / kArcsecToRad,
                             gauge.scatter_rad[1] / kArcsecToRad,
                             gauge.scatter_rad[2] / kArcsecToRad};
    est["held_directions"] = g;
  }
  if (o.fit.level_prior_arcsec) est["level_prior_arcsec"] = *o.fit.level_prior_arcsec;
  if (o.fit.azimuth_prior_arcsec) est["azimuth_prior_arcsec"] = *o.fit.azimuth_prior_arcsec;
  est["rows"] = static_cast<int>(set.rows.size());
  est["chi2"] = out.fit.chi2 ? nlohmann::ordered_json(*out.fit.chi2) : nlohmann::ordered_json();
  est["dof"] = out.fit.dof;
  est["p_value"] =
      out.fit.p_value ? nlohmann::ordered_json(*out.fit.p_value) : nlohmann::ordered_json();
  est["consistent"] =
      out.fit.consistent ? nlohmann::ordered_json(*out.fit.consistent) : nlohmann::ordered_json();
  est["test"] = out.fit.consistency_test;
  if (out.fit.prior_check) est["prior_check"] = PriorCheckJson(*out.fit.prior_check);
  nlohmann::ordered_json dirs = nlohmann::ordered_json::array();
  for (const PassportDirection& d : out.directions)
    dirs.push_back({{"parameters", d.parameters},
                    {"weights", d.weights},
                    {"relative_singular_value", d.relative_singular_value},
                    {"harmless", d.harmless}});
  est["weak_directions"] = dirs;
  p.estimation = est;
  if (o.model == "kinematic") ReduceToKinematic(set, o, CommonGammaSigma(out.fit, gauge), &out);
  if (!o.out.empty()) WritePassportJson(o.out, out.passport);
  if (o.store) {
    hw::Archive archive(o.archive, false);
    out.stored_version = archive.AppendPassport(out.passport.stand, out.passport.model,
                                                nlohmann::json(out.sources).dump(),
                                                FormatPassportJson(out.passport));
  }
  return out;
}

std::string FormatPassportReport(const PassportEstimate& e) {
  const StandPassport& p = e.passport;
  std::string out =
      fmt::format("stand passport of '{}' (model {}), from {} source(s), {} gyro(s)\n", p.stand,
                  p.model, e.sources.size(), e.fit.gyros.size());
  for (const std::string& s : e.sources) out += "  " + s + "\n";
  out += fmt::format("  {:<10} {:>12} {:>10} {:>12} {:>10} {:>12} {:>10}   (arcsec)\n", "position",
                     "alpha", "sigma", "beta", "sigma", "gamma", "sigma");
  for (const auto& [label, entry] : p.positions) {
    out += fmt::format("  {:<10}", label);
    for (int k = 0; k < 3; ++k)
      out += fmt::format(" {:12.2f} {:>10}", entry.angles_rad[k] * (1.0 / kArcsecToRad),
                         entry.sigma_rad[k]
                             ? fmt::format("{:.2f}", *entry.sigma_rad[k] * (1.0 / kArcsecToRad))
                             : std::string("-"));
    out += "\n";
  }
  out += fmt::format("fit: chi2 {}, dof {}, {}, gauge: {}\n",
                     e.fit.chi2 ? fmt::format("{:.4g}", *e.fit.chi2) : std::string("-"), e.fit.dof,
                     e.fit.p_value
                         ? fmt::format("p = {:.3g} ({})", *e.fit.p_value, e.fit.consistency_test)
                         : std::string("untested"),
                     p.estimation.value("gauge", std::string("priors")));
  if (const auto h = p.estimation.find("held_directions"); h != p.estimation.end()) {
    std::string sig;
    for (const auto& v : (*h)["sigma_arcsec"])
      sig += fmt::format("{}{:.0f}", sig.empty() ? "" : ", ", v.get<double>());
    out += fmt::format(
        "held by the fit (not given by the data): {} direction(s), stated with sigma {} arcsec "
        "({})\n",
        (*h)["sigma_arcsec"].size(), sig, (*h)["source"].get<std::string>());
  }
  if (const std::optional<PriorCheck>& c = e.fit.prior_check)
    out += fmt::format("priors against the data: chi2 {:.4g} for {} dof, p = {:.3g}{}\n", c->chi2,
                       c->dof, c->p_value,
                       c->accepted ? ": CONFLICT, kept as asked (flagged prior_conflict in the "
                                     "passport and every result that uses it)"
                                   : "");
  if (e.kinematic) {
    const KinematicPassportModel& m = *p.kinematic;
    out += "kinematic model: the stand's error sources (arcsec), from the free angles above\n";
    for (int i = 0; i < m.parameterization.size(); ++i)
      out += fmt::format("  {:<28} {:12.2f} +- {:.2f}\n", m.parameterization.names[i],
                         m.values_rad[i] * kRadToArcsec,
                         std::sqrt(std::max(0.0, m.covariance_rad2(i, i))) * kRadToArcsec);
    out += fmt::format(
        "  reduction: chi2 {:.4g}, dof {}{}\n  a stop not listed: the mean index error of its "
        "drive, its own part 0 +- {:.2f} arcsec\n  absorbed: the mounting tilt (each start's w0), "
        "base level about xi and the "
        "platform axis about the frame's x (in every frame_index), the frame axis elevation (in "
        "base_level_y); gauge: mean gamma over these positions = 0\n",
        e.kinematic->chi2, e.kinematic->dof,
        e.kinematic->dof > 0
            ? fmt::format(", p = {:.3g}", ChiSquaredUpperTail(e.kinematic->chi2, e.kinematic->dof))
            : std::string(),
        m.unvisited_index_sigma_rad * kRadToArcsec);
  }
  if (e.directions.empty()) {
    out += "every stand parameter is determined\n";
  } else {
    out += fmt::format("{} weakly determined direction(s):\n", e.directions.size());
    for (const PassportDirection& d : e.directions) {
      std::string names;
      for (size_t i = 0; i < d.parameters.size(); ++i)
        names += fmt::format("{}{} {:+.2f}", i ? ", " : "", d.parameters[i], d.weights[i]);
      out += fmt::format("  {} (relative singular value {:.2g}): {}\n", names,
                         d.relative_singular_value,
                         d.harmless ? "harmless for a later certification whose plan groups "
                                      "these positions into starts the same way (absorbed by w0)"
                                    : "NOT harmless: it moves gyro parameters, so a later "
                                      "certification inherits its uncertainty");
    }
  }
  return out;
}

}  // namespace dtg::app

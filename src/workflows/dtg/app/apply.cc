#include "dtg/app/apply.h"

#include <cmath>
#include <map>

#include "dtg/app/output_paths.h"
#include "dtg/app/result_input.h"
#include "dtg/error.h"
#include "dtg/measurements.h"
#include "dtg/output_set.h"
#include "dtg/plan.h"
#include "dtg/request_checks.h"
#include "dtg/samples_csv.h"
#include "dtg/text_number.h"
#include "dtg/units.h"

namespace dtg::app {

namespace {

constexpr double kRadSPerDegH = kDegToRad / kSecondsPerHour;

// A per-sample field of a series: one entry per sample, or one for all (or, where allowed, none).
void CheckLength(const std::string& field, std::size_t size, std::size_t n, std::size_t per,
                 bool may_be_empty) {
  if ((may_be_empty && size == 0) || size == per || size == per * n) return;
  ThrowBadField("request." + field,
                RequestField(field) + " has " +
                    std::to_string(size / std::max<std::size_t>(per, 1)) + " entries for " +
                    std::to_string(n) + " samples: one per sample, or one for all",
                {field, std::to_string(size), "1 or " + std::to_string(n), "", {}});
}

double At(const std::vector<double>& v, std::size_t i) {
  return v.empty() ? 0.0 : v.size() == 1 ? v[0] : v[i];
}

// The rates file's lines, or the columns in memory, one sample at a time.
class RateSink {
 public:
  RateSink(const ApplyRequest& r, bool with_sigma, OutputWriter* file, RateColumns* columns)
      : factor_(r.unit == "rad/s" ? kRadSPerDegH : 1.0),
        with_sigma_(with_sigma),
        file_(file),
        columns_(columns) {}

  void Header(const std::string& comment, const std::vector<std::string>& names) {
    if (!file_) return;
    std::string text = comment;
    for (std::size_t i = 0; i < names.size(); ++i) text += (i ? "," : "") + names[i];
    file_->Write(text + "\n");
  }

  void Add(const std::string& start, const std::string& position, double t_s,
           const CompensatedRate& rate, const Eigen::Vector3d& n) {
    const Eigen::Vector2d w = rate.w_deg_h * factor_;
    double sx = 0.0, sy = 0.0, corr = 0.0;
    if (with_sigma_) {
      const Eigen::Matrix2d& cov = *rate.cov_deg2_h2;
      sx = std::sqrt(std::max(cov(0, 0), 0.0));
      sy = std::sqrt(std::max(cov(1, 1), 0.0));
      corr = sx > 0 && sy > 0 ? cov(0, 1) / (sx * sy) : 0.0;
      sx *= factor_;
      sy *= factor_;
    }
    if (file_) {
      std::string line = start + "," + position + "," + FormatDouble(t_s) + "," +
                         FormatDouble(w(0)) + "," + FormatDouble(w(1));
      if (with_sigma_)
        line += "," + FormatDouble(sx) + "," + FormatDouble(sy) + "," + FormatDouble(corr);
      line += "," + FormatDouble(n(0)) + "," + FormatDouble(n(1)) + "," + FormatDouble(n(2)) + "\n";
      pending_ += line;
      if (pending_.size() > (1u << 20)) Flush();
    }
    if (!columns_) return;
    columns_->start.push_back(start);
    columns_->position.push_back(position);
    columns_->t_s.push_back(t_s);
    columns_->wx.push_back(w(0));
    columns_->wy.push_back(w(1));
    if (with_sigma_) {
      columns_->sigma_wx.push_back(sx);
      columns_->sigma_wy.push_back(sy);
      columns_->corr_wx_wy.push_back(corr);
    }
    columns_->nx_g.push_back(n(0));
    columns_->ny_g.push_back(n(1));
    columns_->nz_g.push_back(n(2));
  }

  void Flush() {
    if (file_ && !pending_.empty()) file_->Write(pending_);
    pending_.clear();
  }

 private:
  double factor_;
  bool with_sigma_;
  OutputWriter* file_;
  RateColumns* columns_;
  std::string pending_;
};

// The set angles of each position label of a samples file's geometry source.
struct Geometry {
  std::map<std::string, StandStop> stops;
  std::string source;
  StandPassport passport;
  std::string passport_source;  // empty: the ideal stand
};

Geometry ReadGeometry(const ApplyRequest& r) {
  Geometry g;
  std::vector<StandStop> stops;
  if (!r.measurements.empty()) {
    stops = StandStopsOf(ReadMeasurementsCsv(r.measurements));
    g.source = r.measurements;
  } else {
    stops = StandStopsOf(ReadTestPlanYaml(r.plan));
    g.source = r.plan;
  }
  for (const StandStop& s : stops) g.stops[s.label] = s;
  if (!r.passport.empty()) {
    g.passport = PassportAtPositions(ReadStandFile(r.passport), stops, r.passport);
    g.passport_source = r.passport;
  }
  return g;
}

std::string Comment(const ApplyRequest& r, const Compensator& c, const std::string& geometry) {
  const bool mean = r.w0 == "mean";
  std::string s = "# dtg-rates/1\n# compensated rates of gyro " + c.gyro().id +
                  ", w = K J + w0 + Wn n + wh nz n, from " +
                  (r.result.empty() ? std::string("a result") : r.result) + "\n";
  s += mean ? "# w0: the turn-on mean over the result's starts (a new turn-on; its sigma adds "
              "the starts' scatter)\n"
            : "# w0: the w0 the result has for each sample's start\n";
  s += "# sigma, corr: the calibration's uncertainty (covariance: " +
       std::string(ParameterCovarianceSourceName(c.covariance_source())) +
       "), common to the samples of one start; the currents' own noise is not in it\n";
  s += "# specific force n: " + geometry + "\n";
  return s;
}

void CheckSamplesStarts(const std::vector<SampleBlock>& blocks, const Compensator& c,
                        const std::string& source) {
  for (const SampleBlock& b : blocks) {
    try {
      c.StartDrift(b.start);
    } catch (const Error& e) {
      const int line = b.line.empty() ? 0 : b.line.front();
      throw Error(e.kind(), e.id(), Where(source, line, 1) + ": " + e.message_template(),
                  e.reason(), e.iteration_state(), e.facts());
    }
  }
}

void ApplyToFile(const ApplyRequest& r, const Compensator& c, RateSink* sink, ApplyOutcome* out) {
  const Geometry g = ReadGeometry(r);
  const std::vector<SampleBlock> blocks = ReadSamplesCsv(r.samples);
  if (r.w0 == "start") CheckSamplesStarts(blocks, c, r.samples);
  const std::string geometry = "the positions' set angles of " + g.source + ", " +
                               (g.passport_source.empty() ? std::string("the ideal stand")
                                                          : "the passport " + g.passport_source);
  sink->Header(Comment(r, c, geometry),
               RateColumnNames(r.unit, c.covariance_source() != ParameterCovarianceSource::kNone));
  const Compensator::DriftChoice mean = c.MeanDrift();
  for (const SampleBlock& b : blocks) {
    const auto stop = g.stops.find(b.position);
    if (stop == g.stops.end())
      ThrowBadInput("apply.geometry", Where(r.samples, b.line.empty() ? 0 : b.line.front(), 1) +
                                          ": position '" + b.position + "' is not a position of " +
                                          g.source + ": its set angles are unknown");
    const Eigen::Vector3d n = SpecificForceAtPosition_g(stop->second.theta_deg * kDegToRad,
                                                        stop->second.phi_deg * kDegToRad,
                                                        g.passport.AnglesRad(b.position));
    const Compensator::DriftChoice drift = r.w0 == "mean" ? mean : c.StartDrift(b.start);
    for (std::size_t i = 0; i < b.t_s.size(); ++i)
      sink->Add(b.start, b.position, b.t_s[i],
                c.Rate(Eigen::Vector2d(b.Jx_mA[i], b.Jy_mA[i]), n, drift), n);
    out->samples += b.t_s.size();
  }
}

void ApplyToSeries(const ApplyRequest& r, const Compensator& c, RateSink* sink, ApplyOutcome* out) {
  const ApplySeries& s = *r.series;
  const std::size_t n = s.Jx_mA.size();
  const bool by_force = !s.n_c_g.empty();
  sink->Header(Comment(r, c, by_force ? "as given" : "the positions given"),
               RateColumnNames(r.unit, c.covariance_source() != ParameterCovarianceSource::kNone));
  const Compensator::DriftChoice mean = c.MeanDrift();
  std::map<std::string, Compensator::DriftChoice> drifts;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d force;
    if (by_force) {
      const std::size_t k = s.n_c_g.size() == 3 ? 0 : 3 * i;
      force = Eigen::Vector3d(s.n_c_g[k], s.n_c_g[k + 1], s.n_c_g[k + 2]);
    } else {
      force =
          SpecificForceAtPosition_g(At(s.theta_deg, i) * kDegToRad, At(s.phi_deg, i) * kDegToRad,
                                    {At(s.alpha_deg, i) * kDegToRad, At(s.beta_deg, i) * kDegToRad,
                                     At(s.gamma_deg, i) * kDegToRad});
    }
    const std::string start = s.start.empty() ? "" : s.start.size() == 1 ? s.start[0] : s.start[i];
    const Compensator::DriftChoice* drift = &mean;
    if (r.w0 == "start") {
      auto it = drifts.find(start);
      if (it == drifts.end()) it = drifts.emplace(start, c.StartDrift(start)).first;
      drift = &it->second;
    }
    sink->Add(start, "", static_cast<double>(i),
              c.Rate(Eigen::Vector2d(s.Jx_mA[i], s.Jy_mA[i]), force, *drift), force);
  }
  out->samples = n;
}

}  // namespace

std::vector<std::string> RateColumnNames(const std::string& unit, bool with_sigma) {
  const std::string u = unit == "rad/s" ? "rad_s" : "deg_h";
  std::vector<std::string> names = {"start", "position", "t_s", "wx_" + u, "wy_" + u};
  if (with_sigma) names.insert(names.end(), {"sigma_wx_" + u, "sigma_wy_" + u, "corr_wx_wy"});
  names.insert(names.end(), {"nx_g", "ny_g", "nz_g"});
  return names;
}

void ApplyRequest::Validate() const {
  if (result.empty() && !result_value)
    ThrowBadField("request.result",
                  RequestField("result") + " is required: a dtg-calibration/1 result",
                  {"result", "", "", "", {}});
  if (samples.empty() && !series)
    ThrowBadField("request.samples",
                  RequestField("samples") + " is required: a raw-samples file or currents",
                  {"samples", "", "", "", {}});
  CheckOneOf("request.w0", "w0", w0, {"start", "mean"});
  CheckOneOf("request.unit", "unit", unit, {"deg/h", "rad/s"});
  if (!samples.empty()) {
    CheckExclusive("request.measurements", "measurements", !measurements.empty(), "plan",
                   !plan.empty());
    if (measurements.empty() && plan.empty())
      ThrowBadField(
          "request.measurements",
          "the samples' positions need their set angles: " + RequestField("measurements") +
              " (the session's measurements file) or " + RequestField("plan"),
          {"measurements", "", "", "", {{"measurements", ""}, {"plan", ""}}});
  } else {
    const ApplySeries& s = *series;
    const std::size_t n = s.Jx_mA.size();
    if (s.Jy_mA.size() != n)
      ThrowBadField("request.samples",
                    RequestField("samples") + ": Jx_mA has " + std::to_string(n) +
                        " values and Jy_mA " + std::to_string(s.Jy_mA.size()),
                    {"samples", "", "", "mA", {}});
    for (const std::vector<double>* v : {&s.Jx_mA, &s.Jy_mA, &s.n_c_g, &s.theta_deg, &s.phi_deg,
                                         &s.alpha_deg, &s.beta_deg, &s.gamma_deg})
      for (double x : *v)
        if (!std::isfinite(x))
          ThrowBadField("request.samples", RequestField("samples") + ": a value is not finite",
                        {"samples", "", "", "", {}});
    const bool by_force = !s.n_c_g.empty();
    CheckExclusive("request.specific_force_g", "specific_force_g", by_force, "theta_deg",
                   !s.theta_deg.empty() || !s.phi_deg.empty());
    if (by_force) {
      CheckLength("specific_force_g", s.n_c_g.size(), n, 3, false);
    } else {
      if (s.theta_deg.empty() || s.phi_deg.empty())
        ThrowBadField("request.specific_force_g",
                      "the currents need their specific force: " +
                          RequestField("specific_force_g") + " or the positions' " +
                          RequestField("theta_deg") + " and " + RequestField("phi_deg"),
                      {"specific_force_g", "", "", "g", {{"theta_deg", ""}, {"phi_deg", ""}}});
      CheckLength("theta_deg", s.theta_deg.size(), n, 1, false);
      CheckLength("phi_deg", s.phi_deg.size(), n, 1, false);
      CheckLength("alpha_deg", s.alpha_deg.size(), n, 1, true);
      CheckLength("beta_deg", s.beta_deg.size(), n, 1, true);
      CheckLength("gamma_deg", s.gamma_deg.size(), n, 1, true);
    }
    if (w0 == "start" && s.start.empty())
      ThrowBadField("request.start",
                    "the currents' turn-on drift: " + RequestField("start") +
                        " (a start of the result) or " + RequestField("w0", "mean"),
                    {"start", "", "", "", {{"start", ""}, {"w0", "mean"}}});
    CheckLength("start", s.start.size(), n, 1, true);
    CheckExclusive("request.passport", "passport", !passport.empty(), "alpha_deg",
                   !s.alpha_deg.empty() || !s.beta_deg.empty() || !s.gamma_deg.empty());
    if (!measurements.empty() || !plan.empty())
      ThrowBadField("request.measurements",
                    RequestField(!measurements.empty() ? "measurements" : "plan") +
                        " gives a samples file's positions; currents in memory take " +
                        RequestField("specific_force_g") + " or " + RequestField("theta_deg"),
                    {!measurements.empty() ? "measurements" : "plan", "", "", "", {}});
  }
  CheckOutputPaths({{"result", result},
                    {"samples", samples},
                    {"measurements", measurements},
                    {"plan", plan},
                    {"passport", passport}},
                   {{"out", out}});
}

ApplyOutcome Apply(const ApplyRequest& r) {
  r.Validate();
  const CalibrationResult result = RequestResult(r.result, r.result_value, "result");
  const Compensator c(result, r.result.empty() ? "result" : r.result, r.gyro);
  ApplyOutcome out;
  out.gyro = c.gyro().id;
  out.covariance = c.covariance_source();
  if (r.w0 == "mean" && !c.TurnOnScatter_deg2_h2())
    out.notes.push_back(
        "the result has one start: the sigmas of w0=mean leave out the turn-on "
        "spread, which one start cannot show");
  if (result.provenance.passport && r.passport.empty() && !r.series)
    out.notes.push_back(
        "the result was fitted with a stand passport; the specific force here assumes the ideal "
        "stand (give the passport to use its angles)");
  if (out.covariance == ParameterCovarianceSource::kNone)
    out.notes.push_back("the result has no sigmas: the rates have no uncertainty");

  OutputSet files;  // nothing is renamed over the target unless every rate was written
  OutputWriter* file = r.out.empty() ? nullptr : &files.Open(r.out);
  RateSink sink(r, c.covariance_source() != ParameterCovarianceSource::kNone, file,
                r.keep_rates ? &out.rates : nullptr);
  if (r.series)
    ApplyToSeries(r, c, &sink, &out);
  else
    ApplyToFile(r, c, &sink, &out);
  sink.Flush();
  files.Commit();
  return out;
}

}  // namespace dtg::app

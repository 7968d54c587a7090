#include "dtg/allan/allan_json.h"

#include <cmath>

#include "dtg/allan/confidence_interval.h"
#include "dtg/allan/datasheet_units.h"
#include "dtg/allan/dwell_recommendation.h"
#include "dtg/error.h"

namespace dtg::allan {

namespace {

using ordered_json = nlohmann::ordered_json;

ordered_json Pair(const std::array<double, 2>& v) { return ordered_json::array({v[0], v[1]}); }

ordered_json PointJson(const AllanPoint& p) {
  ordered_json jp;
  jp["tau_s"] = p.tau_s;
  jp["m"] = p.m;
  jp["adev"] = p.adev;
  jp["n"] = p.terms;
  jp["edf"] = p.edf;
  jp["ci68"] = Pair(p.ci68);
  jp["ci95"] = Pair(p.ci95);
  return jp;
}

ordered_json TermsJson(const std::vector<NoiseTerm>& terms, const std::string& unit) {
  ordered_json out = ordered_json::object();
  for (const NoiseTerm& t : terms) {
    ordered_json jt;
    jt["value"] = t.value;
    jt["unit"] = TermUnit(t.info, unit);
    jt["ci68"] = Pair(t.ci68);
    jt["ci95"] = Pair(t.ci95);
    jt["tau_s"] = t.tau_s;
    jt["fit_range_s"] = Pair(t.fit_range_s);
    jt["slope"] = t.info.slope;
    jt["local_slope"] = t.local_slope;
    jt["resolved"] = t.resolved;
    out[t.info.name] = jt;
  }
  return out;
}

ordered_json BottomJson(const CurveBottom& b) {
  return {{"tau_s", b.tau_s}, {"adev", b.adev}, {"reached", b.reached}};
}

ordered_json ValueJson(const DatasheetValue& v) {
  return {
      {"value", v.value}, {"ci68", Pair(v.ci68)}, {"ci95", Pair(v.ci95)}, {"resolved", v.resolved}};
}

// The terms in the units datasheets compare (datasheet_units.h); null for a series in mA.
ordered_json DatasheetJson(const std::vector<NoiseTerm>& terms, const std::string& unit) {
  const std::optional<DatasheetNoise> d = DatasheetOf(terms, unit);
  if (!d) return nullptr;
  return {{"angle_random_walk_deg_rth", ValueJson(d->angle_random_walk_deg_rth)},
          {"angle_random_walk_rad_s_rthz", ValueJson(d->angle_random_walk_rad_s_rthz)},
          {"bias_instability_deg_h", ValueJson(d->bias_instability_deg_h)},
          {"rate_random_walk_deg_h_rth", ValueJson(d->rate_random_walk_deg_h_rth)},
          {"rate_random_walk_rad_s2_rthz", ValueJson(d->rate_random_walk_rad_s2_rthz)}};
}

}  // namespace

ordered_json PooledJson(const std::vector<PooledSeries>& pools) {
  ordered_json out = ordered_json::array();
  for (const PooledSeries& p : pools) {
    ordered_json jp;
    jp["axis"] = p.axis;
    jp["unit"] = p.unit;
    jp["rate_hz"] = p.rate_hz;
    jp["series"] = p.series;
    jp["samples"] = p.samples;
    jp["points"] = ordered_json::array();
    for (const PooledPoint& q : p.points) {
      ordered_json point = PointJson(q);
      point["series"] = q.series;
      jp["points"].push_back(point);
    }
    jp["terms"] = TermsJson(p.terms, p.unit);
    jp["datasheet"] = DatasheetJson(p.terms, p.unit);
    jp["bottom"] = BottomJson(p.bottom);
    jp["homogeneity"] = {{"tau_s", p.homogeneity.tau_s},
                         {"series", p.homogeneity.series},
                         {"bartlett_p", p.homogeneity.p_value ? ordered_json(*p.homogeneity.p_value)
                                                              : ordered_json(nullptr)}};
    out.push_back(jp);
  }
  return out;
}

const char* NoiseIdName(NoiseIdMethod method) {
  return method == NoiseIdMethod::kLag1Acf ? "lag1-acf" : "b1";
}

ordered_json AllanJson(const std::vector<AllanSeries>& series, const AllanJsonContext& c) {
  ordered_json j;
  j["format"] = "dtg-allan/1";
  j["source"] = c.source;
  j["taus"] = c.taus;
  j["statistic"] = "overlapping Allan deviation";
  if (!c.calibration.empty()) j["calibration"] = c.calibration;
  j["series"] = ordered_json::array();
  for (const AllanSeries& s : series) {
    ordered_json js;
    js["start"] = s.start;
    js["position"] = s.position;
    js["axis"] = s.axis;
    js["unit"] = s.unit;
    js["rate_hz"] = s.rate_hz;
    js["samples"] = s.samples;
    js["points"] = ordered_json::array();
    for (const AllanPoint& p : s.points) {
      ordered_json jp = PointJson(p);
      jp["noise_alpha"] = p.noise.alpha;
      jp["noise_id"] = NoiseIdName(p.noise.method);
      js["points"].push_back(jp);
    }
    js["terms"] = TermsJson(s.terms, s.unit);
    js["datasheet"] = DatasheetJson(s.terms, s.unit);
    js["bottom"] = BottomJson(s.bottom);
    j["series"].push_back(js);
  }
  j["pooled"] = PooledJson(PoolSeries(series));
  if (!series.empty()) j["dwell"] = DwellJson(RecommendDwell(series));
  return j;
}

namespace {

double Number(const nlohmann::json& obj, const char* key, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key) || !obj[key].is_number() ||
      !std::isfinite(obj[key].get<double>()))
    ThrowBadInput("allan.document", where + "." + key + " is not a finite number");
  return obj[key].get<double>();
}

std::string Text(const nlohmann::json& obj, const char* key, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key) || !obj[key].is_string())
    ThrowBadInput("allan.document", where + "." + key + " is not a string");
  return obj[key].get<std::string>();
}

}  // namespace

std::vector<AllanSeries> SeriesFromAllanJson(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object() || !doc.contains("series") || !doc["series"].is_array())
    ThrowBadInput("allan.document", source + ": no series[] (not a dtg-allan/1 analysis)");
  std::vector<AllanSeries> out;
  for (std::size_t i = 0; i < doc["series"].size(); ++i) {
    const nlohmann::json& js = doc["series"][i];
    const std::string where = source + ": series[" + std::to_string(i) + "]";
    AllanSeries s;
    s.start = Text(js, "start", where);
    s.position = Text(js, "position", where);
    s.axis = Text(js, "axis", where);
    s.unit = Text(js, "unit", where);
    s.rate_hz = Number(js, "rate_hz", where);
    s.samples = static_cast<std::size_t>(Number(js, "samples", where));
    if (!js.contains("points") || !js["points"].is_array() || js["points"].size() < 2)
      ThrowBadInput("allan.document", where + ".points has fewer than two points");
    for (std::size_t k = 0; k < js["points"].size(); ++k) {
      const nlohmann::json& jp = js["points"][k];
      const std::string at = where + ".points[" + std::to_string(k) + "]";
      AllanPoint p;
      p.tau_s = Number(jp, "tau_s", at);
      p.m = static_cast<long>(Number(jp, "m", at));
      p.adev = Number(jp, "adev", at);
      p.terms = static_cast<long>(Number(jp, "n", at));
      p.edf = Number(jp, "edf", at);
      if (!(p.m >= 1 && p.edf > 0.0 && p.adev >= 0.0 && p.tau_s > 0.0))
        ThrowBadInput("allan.document", at + ": m, edf and tau_s must be positive, adev >= 0");
      // The intervals follow from adev and edf alone (confidence_interval.h).
      p.ci68 = DeviationInterval(p.adev, p.edf, kOneSigmaLevel);
      p.ci95 = DeviationInterval(p.adev, p.edf, k95Level);
      s.points.push_back(p);
    }
    s.terms = ReadNoiseTerms(s.points);
    s.bottom = FindBottom(s.points);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace dtg::allan

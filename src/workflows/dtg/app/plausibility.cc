#include "dtg/app/plausibility.h"

#include <fmt/format.h>

#include <map>

#include "dtg/parameters.h"
#include "dtg/text_number.h"

namespace dtg::app {

namespace {

// One fitted value of a gyro, as the check and the causes see it.
struct Value {
  std::string label, parameter;
  double value = 0.0;
  std::optional<double> sigma;
};

// The image of a cause on one parameter: the value had the cause not happened is
// sign * value + wb_multiple * w_b (plausibility.h).
struct Undo {
  const char* parameter;
  double sign;
  double wb_multiple;
};

struct CauseRule {
  ImplausibleCause cause;
  std::vector<Undo> undo;
};

const std::vector<CauseRule>& CauseRules() {
  static const std::vector<CauseRule> rules = {
      {ImplausibleCause::kPolarityX, {{"Kx", -1, 0}, {"Kyx", -1, 0}}},
      {ImplausibleCause::kPolarityY, {{"Ky", -1, 0}, {"Kxy", -1, 0}}},
      {ImplausibleCause::kSpinUpSwapX,
       {{"Kx", -1, 0}, {"Kxy", -1, 0}, {"wkvx", -1, 0}, {"w0x", -1, 0}, {"wgx", -1, 2}}},
      {ImplausibleCause::kSpinUpSwapY,
       {{"Ky", -1, 0}, {"Kyx", -1, 0}, {"wkvy", -1, 0}, {"w0y", -1, 0}, {"wgy", -1, 2}}},
      {ImplausibleCause::kSpinHorizontalSwapX, {{"wgx", -1, 2}, {"wkvy", -1, 0}}},
      {ImplausibleCause::kSpinHorizontalSwapY, {{"wgy", -1, 2}, {"wkvx", -1, 0}}},
      {ImplausibleCause::kHemisphere, {{"wgx", 1, -2}, {"wgy", 1, -2}}},
  };
  return rules;
}

const CauseRule& RuleOf(ImplausibleCause cause) {
  for (const CauseRule& r : CauseRules())
    if (r.cause == cause) return r;
  return CauseRules().front();  // unreachable: every cause has a rule
}

double Undone(const CauseRule& rule, const Value& v, double w_b_deg_h) {
  for (const Undo& u : rule.undo)
    if (v.parameter == u.parameter) return u.sign * v.value + u.wb_multiple * w_b_deg_h;
  return v.value;
}

// The fitted values of one gyro: its parameters in table order, then every start's w0x, w0y.
std::vector<Value> FittedValues(const GyroCalibration& g) {
  std::vector<Value> out;
  for (const ParameterEstimates::ConstEntry& e : g.parameters.Entries())
    if (e.estimate.fitted)
      out.push_back({e.info.name, e.info.name, e.estimate.value, e.estimate.sigma});
  for (const auto& [start, w0] : g.drift_deg_h)
    for (const ParameterInfo& p : kStartDriftTable)
      if (w0[p.index].fitted)
        out.push_back({std::string(p.name) + "[" + start + "]", p.name, w0[p.index].value,
                       w0[p.index].sigma});
  return out;
}

bool AllPlausible(const std::vector<Value>& values, const GyroSpec& spec, const CauseRule* rule,
                  double w_b_deg_h) {
  for (const Value& v : values) {
    const auto it = spec.plausible.find(v.parameter);
    if (it == spec.plausible.end()) continue;
    if (!it->second.Contains(rule ? Undone(*rule, v, w_b_deg_h) : v.value)) return false;
  }
  return true;
}

std::string RangeText(const PlausibleRange& r) {
  return "[" + FormatDouble(r.low) + ", " + FormatDouble(r.high) + "]";
}

// What the cause is, in the operator's terms.
std::string CauseText(ImplausibleCause cause) {
  switch (cause) {
    case ImplausibleCause::kPolarityX:
    case ImplausibleCause::kPolarityY: {
      const char* axis = cause == ImplausibleCause::kPolarityX ? "x" : "y";
      return fmt::format(
          "a polarity: the {} axis' torquer current has the wrong sign (its torquer or pickoff "
          "wired reversed, or the sign lost between the electronics and the file)",
          axis);
    }
    case ImplausibleCause::kSpinUpSwapX:
    case ImplausibleCause::kSpinUpSwapY: {
      const bool x = cause == ImplausibleCause::kSpinUpSwapX;
      return fmt::format(
          "two positions swapped or mislabelled in the plan or the file: the opposite pair of the "
          "start with the spin axis up whose Earth rate lies along {} ({} in the seed's plan, phi "
          "{} deg)",
          x ? "x" : "y", x ? "1B and 1D" : "1A and 1C", x ? "90 and 270" : "0 and 180");
    }
    case ImplausibleCause::kSpinHorizontalSwapX:
    case ImplausibleCause::kSpinHorizontalSwapY: {
      const bool x = cause == ImplausibleCause::kSpinHorizontalSwapX;
      return fmt::format(
          "two positions swapped or mislabelled in the plan or the file: the opposite pair of the "
          "start with the spin axis horizontal whose load lies along {} ({} in the seed's plan)",
          x ? "x" : "y", x ? "2B and 2D" : "2A and 2C");
    }
    case ImplausibleCause::kHemisphere:
      return "the site's latitude in the wrong hemisphere: the vertical Earth rate is absorbed "
             "into wgx and wgy";
  }
  return "";
}

std::string Number(double v) { return fmt::format("{:.6g}", v); }

std::string ValueLine(const ImplausibleValue& v, const std::string& gyro_prefix) {
  const std::string unit = UnitOfParameter(v.parameter);
  return fmt::format("  {}{} = {} ({}) {}, plausible {} {}", gyro_prefix, v.label, Number(v.value),
                     v.sigma ? "sigma " + fmt::format("{:.2g}", *v.sigma) : "no sigma", unit,
                     RangeText(v.range), unit);
}

// One line per cause that explains the values, with the values undone.
// The parameters without a plausible range that some of `causes` change and others do not: a
// range on any of them tells those causes apart.
std::string Telling(const std::vector<ImplausibleCause>& causes, const GyroSpec& spec) {
  std::vector<std::string> all;
  for (const ParameterInfo& p : kGyroParameterTable) all.push_back(p.name);
  for (const ParameterInfo& p : kStartDriftTable) all.push_back(p.name);
  std::string names;
  for (const std::string& name : all) {
    if (spec.plausible.count(name)) continue;
    std::size_t changed = 0;
    for (ImplausibleCause c : causes)
      for (const Undo& u : RuleOf(c).undo) changed += name == u.parameter ? 1 : 0;
    if (changed > 0 && changed < causes.size()) names += (names.empty() ? "" : ", ") + name;
  }
  return names;
}

std::string CauseLines(const GyroPlausibility& g, const std::vector<Value>& values,
                       const GyroSpec& spec, const std::optional<ResultSite>& site) {
  if (g.causes.empty())
    return "\n  likely cause: none that this check can tell from the values (a polarity, two "
           "positions swapped, the latitude's hemisphere each leave another image); check the "
           "gyro's model against the specification, the currents' unit, the plan and the site";
  std::string lines;
  const double w_b = site ? site->earth_rate_vertical_deg_h : 0.0;
  for (std::size_t k = 0; k < g.causes.size(); ++k) {
    const CauseRule& rule = RuleOf(g.causes[k]);
    std::string undone;
    for (const ImplausibleValue& v : g.values)
      for (const Value& f : values)
        if (f.label == v.label)
          undone += (undone.empty() ? "" : ", ") + v.label + " = " + Number(Undone(rule, f, w_b));
    lines += std::string(k == 0 ? "\n  likely cause: " : "\n  or: ") + CauseText(g.causes[k]) +
             "; undone, " + undone;
  }
  const std::string telling = g.causes.size() > 1 ? Telling(g.causes, spec) : "";
  if (!telling.empty()) lines += "\n  A plausible range on " + telling + " tells them apart.";
  // docs/physics.md section 12a: the image of each cause fits the data exactly.
  lines += "\n  The model fits such data as well as the right ones: no consistency test sees it.";
  return lines;
}

}  // namespace

std::vector<GyroPlausibility> FindImplausible(const CalibrationResult& result,
                                              const GyroSpec& spec) {
  std::vector<GyroPlausibility> out;
  if (spec.plausible.empty()) return out;
  for (const GyroCalibration& g : result.gyros) {
    const std::vector<Value> values = FittedValues(g);
    GyroPlausibility found;
    found.gyro = g.id;
    for (const Value& v : values) {
      const auto it = spec.plausible.find(v.parameter);
      if (it != spec.plausible.end() && !it->second.Contains(v.value))
        found.values.push_back({v.label, v.parameter, v.value, v.sigma, it->second});
    }
    if (found.values.empty()) continue;
    // The images that involve w_b need the Earth rate the fit used.
    for (const CauseRule& rule : CauseRules()) {
      bool needs_wb = false;
      for (const Undo& u : rule.undo) needs_wb = needs_wb || u.wb_multiple != 0;
      if (needs_wb && !result.site) continue;
      const double w_b = result.site ? result.site->earth_rate_vertical_deg_h : 0.0;
      if (AllPlausible(values, spec, &rule, w_b)) found.causes.push_back(rule.cause);
    }
    out.push_back(std::move(found));
  }
  return out;
}

void CheckPlausible(const CalibrationResult& result, const GyroSpec& spec,
                    const std::string& spec_field, const std::vector<Remedy>& remedies) {
  const std::vector<GyroPlausibility> found = FindImplausible(result, spec);
  if (found.empty()) return;
  std::size_t count = 0;
  for (const GyroPlausibility& g : found) count += g.values.size();
  std::string msg = fmt::format(
      "the result is implausible for the gyro of {} ({}): {} value{} outside {} "
      "plausible range{}",
      RequestField(spec_field), spec.source, count, count == 1 ? "" : "s",
      count == 1 ? "its" : "their", count == 1 ? "" : "s");
  for (const GyroPlausibility& g : found) {
    const std::string prefix = result.gyros.size() > 1 ? "gyro " + g.gyro + ": " : "";
    for (const ImplausibleValue& v : g.values) msg += "\n" + ValueLine(v, prefix);
    for (const GyroCalibration& c : result.gyros)
      if (c.id == g.gyro) msg += CauseLines(g, FittedValues(c), spec, result.site);
  }
  msg +=
      "\n  Not a specification FAIL (a value outside its tolerance is still a result): values no "
      "gyro of this model has point at the set-up, the data or the specification. No result was "
      "written or stored.";
  ErrorFacts facts;
  facts.field = spec_field;
  facts.value = spec.source;
  facts.remedies = remedies;
  throw Error(ErrorKind::kUnanswerable, "fit.implausible", msg, Reason::kUnspecified, {}, facts);
}

}  // namespace dtg::app

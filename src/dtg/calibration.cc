#include "dtg/calibration.h"

#include "dtg/units.h"

#include <fmt/format.h>

#include <algorithm>

#include <stdexcept>
#include <utility>

#include "dtg/calibration_json.h"

namespace dtg {

const char* UnitOfParameter(const std::string& name) {
  if (const ParameterInfo* p = FindGyroParameter(name)) return p->unit;
  return kStartDriftTable[0].unit;  // w0x[...], w0y[...]
}

namespace {

constexpr std::pair<DriftWalkSource, const char*> kDriftWalkSourceNames[] = {
    {DriftWalkSource::kGiven, "given"},
    {DriftWalkSource::kGyroDescription, "gyro description"},
    {DriftWalkSource::kEstimated, "estimated"},
    {DriftWalkSource::kNone, "none"}};

}  // namespace

const char* DriftWalkSourceName(DriftWalkSource s) {
  for (const auto& [source, name] : kDriftWalkSourceNames)
    if (source == s) return name;
  return "none";
}

std::optional<DriftWalkSource> DriftWalkSourceFromName(std::string_view name) {
  for (const auto& [source, text] : kDriftWalkSourceNames)
    if (name == text) return source;
  return std::nullopt;
}

std::string FormatDriftWalkNote(const DriftWalkNote& n) {
  std::string out;
  switch (n.source) {
    case DriftWalkSource::kGiven:
      out = fmt::format("{:.3g} deg/h/rt(h), given", n.value_deg_h_rth);
      break;
    case DriftWalkSource::kGyroDescription:
      out = fmt::format("{:.3g} deg/h/rt(h), the simulated gyro's description", n.value_deg_h_rth);
      break;
    case DriftWalkSource::kEstimated:
      out = fmt::format("{:.3g} deg/h/rt(h), estimated from the session's samples",
                        n.value_deg_h_rth);
      break;
    case DriftWalkSource::kNone:
      out = "none";
      break;
  }
  if (const auto& e = n.estimate) {
    out += fmt::format(" (estimate {:.3g}", e->value_deg_h_rth);
    if (e->u_deg_h_rth) out += fmt::format(", u {:.2g}, {:.3g} dof", *e->u_deg_h_rth, e->dof);
    out += fmt::format(", 95 % bounds [{:.2g}, {:.2g}], p(no walk) {:.2g}, {} contrasts)",
                       e->lower95_deg_h_rth, e->upper95_deg_h_rth, e->p_value, e->contrasts);
  }
  if (!n.note.empty()) out += ": " + n.note;
  return out;
}

Estimate& ParameterEstimates::operator[](const ParameterInfo& p) {
  std::optional<Estimate>& slot = slots_.at(TablePosition(p));
  if (!slot) slot.emplace();
  return *slot;
}

Estimate& ParameterEstimates::operator[](std::string_view name) {
  const ParameterInfo* p = FindGyroParameter(name);
  if (!p) throw std::out_of_range("no gyro parameter '" + std::string(name) + "' in the table");
  return (*this)[*p];
}

const Estimate* ParameterEstimates::Find(const ParameterInfo& p) const {
  const std::optional<Estimate>& slot = slots_.at(TablePosition(p));
  return slot ? &*slot : nullptr;
}

const Estimate* ParameterEstimates::Find(std::string_view name) const {
  const ParameterInfo* p = FindGyroParameter(name);
  return p ? Find(*p) : nullptr;
}

Estimate* ParameterEstimates::Find(const ParameterInfo& p) {
  return const_cast<Estimate*>(std::as_const(*this).Find(p));
}

Estimate* ParameterEstimates::Find(std::string_view name) {
  return const_cast<Estimate*>(std::as_const(*this).Find(name));
}

const Estimate& ParameterEstimates::at(std::string_view name) const {
  const Estimate* e = Find(name);
  if (!e) throw std::out_of_range("gyro parameter '" + std::string(name) + "' not estimated");
  return *e;
}

std::size_t ParameterEstimates::size() const {
  std::size_t n = 0;
  for (const std::optional<Estimate>& slot : slots_) n += slot ? 1 : 0;
  return n;
}

std::vector<ParameterEstimates::Entry> ParameterEstimates::Entries() {
  std::vector<Entry> out;
  for (const ParameterInfo& info : kGyroParameterTable)
    if (std::optional<Estimate>& slot = slots_[TablePosition(info)]) out.push_back({info, *slot});
  return out;
}

std::vector<ParameterEstimates::ConstEntry> ParameterEstimates::Entries() const {
  std::vector<ConstEntry> out;
  for (const ParameterInfo& info : kGyroParameterTable)
    if (const std::optional<Estimate>& slot = slots_[TablePosition(info)])
      out.push_back({info, *slot});
  return out;
}

ResultSite ResultSiteOf(const Site& site) {
  ResultSite s;
  s.latitude_deg = site.latitude_rad * kRadToDeg;
  s.height_m = site.height_m;
  s.g_mps2 = site.g_mps2;
  s.g_source = site.g_from_user ? "site file" : "WGS84 normal gravity";
  s.earth_rate_horizontal_deg_h = site.EarthRateHorizontal_deg_h();
  s.earth_rate_vertical_deg_h = site.EarthRateVertical_deg_h();
  return s;
}

GyroParameters GyroCalibration::Values() const {
  GyroParameters p;
  for (const ParameterInfo& info : kGyroParameterTable) {
    const Estimate* e = parameters.Find(info);
    p.Value(info) = e ? e->value : 0.0;
  }
  return p;
}

void GyroCalibration::SetValues(const GyroParameters& p) {
  for (const ParameterInfo& info : kGyroParameterTable) parameters[info.name].value = p.Value(info);
}

std::string FormatCalibrationTable(const CalibrationResult& r) {
  std::string out = fmt::format("method: {}\n", MethodName(r.method));
  if (r.site) {
    // The site the Earth rate and g came from: a wrong latitude is a wrong calibration.
    const ResultSite& s = *r.site;
    out += fmt::format("site: latitude {:.6g} deg, height {:g} m", s.latitude_deg, s.height_m);
    out += fmt::format(", g {:.7g} m/s^2 ({})", s.g_mps2, s.g_source);
    out += fmt::format(", Earth rate {:.5g} deg/h horizontal, {:.5g} deg/h vertical",
                       s.earth_rate_horizontal_deg_h, s.earth_rate_vertical_deg_h);
    out += "\n";
  }
  auto row = [&](const std::string& name, const Estimate& e, const std::string& unit) {
    const std::string sigma = e.sigma ? fmt::format("{:12.6f}", *e.sigma)
                                      : std::string(e.fitted ? "           -" : "        held");
    out += fmt::format("  {:<16} {:14.6f} {} {}", name, e.value, sigma, unit);
    // The budget lines where sources were separated: which of them the sigma comes from.
    const UncertaintyBudget& b = e.budget;
    if (b.noise)
      out += fmt::format("  (noise {:.6f}, lock {:.6f}, drift {:.6f}, stand {:.6f})", *b.noise,
                         b.lock.value_or(0.0), b.drift.value_or(0.0), b.stand.value_or(0.0));
    else if (b.stand)
      out += fmt::format("  (measurement {:.6f}, stand {:.6f})", b.measurement.value_or(0.0),
                         *b.stand);
    out += "\n";
  };
  for (const GyroCalibration& g : r.gyros) {
    out += fmt::format("gyro {}\n  {:<16} {:>14} {:>12} {}\n", g.id, "parameter", "value", "sigma",
                       "unit");
    for (const ParameterEstimates::ConstEntry& p : g.parameters.Entries())
      row(p.info.name, p.estimate, p.info.unit);
    for (const auto& [start, w0] : g.drift_deg_h)
      for (const ParameterInfo& info : kStartDriftTable)
        row(std::string(info.name) + "[" + start + "]", w0[info.index], info.unit);
  }
  if (r.passport_deg) {
    out += "passport (estimated)\n";
    for (const auto& [label, a] : *r.passport_deg)
      for (const ParameterInfo& info : kAngleTable)
        row(std::string(info.name) + "[" + label + "]", a[info.index], info.unit);
  }
  out += fmt::format("fit: residual rms {:.6g} deg/h, dof {}", r.residual_rms_deg_h, r.dof);
  if (r.chi2) out += fmt::format(", chi2 {:.4g}", *r.chi2);
  const nlohmann::ordered_json details = FitDetailsJson(r);
  for (const auto& [k, v] : details.items()) out += fmt::format(", {} {}", k, v.dump());
  out += "\n";
  if (r.noise.drift_walk) out += "drift walk: " + FormatDriftWalkNote(*r.noise.drift_walk) + "\n";
  if (!r.consistency_test.empty()) {
    out += fmt::format("consistency: {}", r.consistency_test);
    if (r.p_value) out += fmt::format(", p = {:.3g}", *r.p_value);
    if (r.consistent)
      out += *r.consistent ? ": consistent\n"
                           : ": INCONSISTENT (kept as asked although the gate refused it; not "
                             "a valid calibration)\n";
    else
      out += "\n";
    if (!r.culprit.empty()) out += "  " + r.culprit + "\n";
  }
  if (!r.rows.empty()) out += FormatRowTable(r.rows);
  out += FormatObservability(r);
  return out;
}

std::string FormatRowTable(const std::vector<RowResidual>& rows) {
  std::vector<size_t> order(rows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  const size_t shown = rows.size() <= 16 ? rows.size() : 8;
  if (shown < rows.size())
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return rows[a].MisfitShare() > rows[b].MisfitShare();
    });
  std::string out = fmt::format(
      "rows{}: residual (sigma), leverage\n  {:<10} {:<8} {:>8} {:>8} {:>6} {:>6}\n",
      shown < rows.size() ? fmt::format(" ({} of {}, largest first)", shown, rows.size()) : "",
      "start", "position", "x", "y", "lev x", "lev y");
  for (size_t k = 0; k < shown; ++k) {
    const RowResidual& row = rows[order[k]];
    auto num = [](const std::optional<Eigen::Vector2d>& v, int i, const char* f) {
      return v ? fmt::format(fmt::runtime(f), (*v)(i)) : std::string("-");
    };
    out += fmt::format("  {:<10} {:<8} {:>8} {:>8} {:>6} {:>6}", row.start, row.position,
                       num(row.residual_sigma, 0, "{:+.2f}"), num(row.residual_sigma, 1, "{:+.2f}"),
                       num(row.leverage, 0, "{:.2f}"), num(row.leverage, 1, "{:.2f}"));
    if (row.weight && *row.weight < 1.0)
      out += fmt::format("  down-weighted to {:.3g}", *row.weight);
    out += "\n";
  }
  return out;
}

std::string FormatObservability(const CalibrationResult& r) {
  // Null directions are what the rank lacks; the others in the list are weakly determined
  // (near-unobservable), so the two counts cannot contradict each other.
  const int nulls = r.parameter_count - r.rank;
  const int weak = static_cast<int>(r.unobservable.size()) - std::max(nulls, 0);
  std::string out = fmt::format("observability: rank {} of {}", r.rank, r.parameter_count);
  if (r.unobservable.empty()) return out + ", every parameter determined\n";
  if (nulls > 0) out += fmt::format(", {} unobservable direction(s)", nulls);
  if (weak > 0) out += fmt::format(", {} weakly determined direction(s)", weak);
  out += ":\n";
  for (const UnobservableDirection& d : r.unobservable) {
    out += fmt::format("  (relative singular value {:.2g}) mixes", d.relative_singular_value);
    for (const std::string& p : d.parameters) out += " " + p;
    out += "\n";
  }
  return out;
}

}  // namespace dtg

#include "dtg/calibration.h"

#include "dtg/units.h"

#include <fmt/format.h>

#include <algorithm>

#include "dtg/atomic_file.h"
#include "dtg/passport.h"

namespace dtg {

const char* UnitOfParameter(const std::string& name) {
  if (const ParameterInfo* p = FindGyroParameter(name)) return p->unit;
  return kStartDriftTable[0].unit;  // w0x[...], w0y[...]
}

GyroParameters GyroCalibration::Values() const {
  GyroParameters p;
  for (const ParameterInfo& info : kGyroParameterTable) {
    const auto it = parameters.find(info.name);
    p.Value(info) = it == parameters.end() ? 0.0 : it->second.value;
  }
  return p;
}

void GyroCalibration::SetValues(const GyroParameters& p) {
  for (const ParameterInfo& info : kGyroParameterTable) parameters[info.name].value = p.Value(info);
}

namespace {
nlohmann::ordered_json EstimateJson(const Estimate& e, const char* unit) {
  nlohmann::ordered_json j;
  j["value"] = e.value;
  j["sigma"] = e.sigma ? nlohmann::ordered_json(*e.sigma) : nlohmann::ordered_json(nullptr);
  if (unit) j["unit"] = unit;
  if (!e.fitted) j["fitted"] = false;
  if (e.sigma && e.k95) {
    j["dof"] = e.dof ? nlohmann::ordered_json(*e.dof) : nlohmann::ordered_json("inf");
    j["U95"] = *e.k95 * *e.sigma;  // expanded uncertainty, coverage factor t_0.975(dof)
  }
  if (!e.budget.empty()) j["budget"] = e.budget;
  return j;
}

// The labels, their units and the matrix (row-major); entry (i, j) is in unit_i x unit_j.
nlohmann::ordered_json CovarianceJson(const GyroCalibration& g) {
  nlohmann::ordered_json c;
  c["labels"] = g.covariance_labels;
  c["units"] = nlohmann::ordered_json::array();
  for (const std::string& label : g.covariance_labels)
    c["units"].push_back(UnitOfParameter(label.substr(0, label.find('['))));
  c["entry_unit"] = "unit of the row's label x unit of the column's label";
  c["matrix"] = nlohmann::ordered_json::array();
  for (int i = 0; i < g.covariance.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (int k = 0; k < g.covariance.cols(); ++k) row.push_back(g.covariance(i, k));
    c["matrix"].push_back(row);
  }
  return c;
}

nlohmann::ordered_json Vec2Json(const Eigen::Vector2d& v) { return {v(0), v(1)}; }

nlohmann::ordered_json RowJson(const RowResidual& r) {
  nlohmann::ordered_json j;
  j["gyro"] = r.gyro;
  j["start"] = r.start;
  j["position"] = r.position;
  if (r.line) j["line"] = r.line;
  j["residual_mA"] = Vec2Json(r.residual_mA);
  if (r.residual_sigma) j["residual_sigma"] = Vec2Json(*r.residual_sigma);
  if (r.leverage) j["leverage"] = Vec2Json(*r.leverage);
  if (r.chi2_drop) j["chi2_drop"] = *r.chi2_drop;
  if (r.deleted_residual_mA) j["deleted_residual_mA"] = Vec2Json(*r.deleted_residual_mA);
  if (r.weight) j["weight"] = *r.weight;
  return j;
}

}  // namespace

nlohmann::ordered_json ToJson(const CalibrationResult& r) {
  nlohmann::ordered_json j;
  j["format"] = "dtg-calibration/1";
  j["method"] = r.method;
  if (!r.site.empty()) j["site"] = r.site;
  j["gyros"] = nlohmann::ordered_json::array();
  for (const GyroCalibration& g : r.gyros) {
    nlohmann::ordered_json gj;
    gj["id"] = g.id;
    nlohmann::ordered_json params;
    for (const ParameterInfo& info : kGyroParameterTable) {
      const auto it = g.parameters.find(info.name);
      if (it != g.parameters.end()) params[info.name] = EstimateJson(it->second, info.unit);
    }
    gj["parameters"] = params;
    nlohmann::ordered_json drift = nlohmann::ordered_json::object();
    for (const auto& [start, w0] : g.drift_deg_h) {
      for (const ParameterInfo& info : kStartDriftTable)
        drift[start][info.name] = EstimateJson(w0[info.index], info.unit);
    }
    gj["drift"] = drift;
    if (g.covariance.size() > 0) gj["covariance"] = CovarianceJson(g);
    j["gyros"].push_back(gj);
  }
  if (r.passport_deg) {
    nlohmann::ordered_json p = nlohmann::ordered_json::object();
    for (const auto& [label, a] : *r.passport_deg) {
      for (const ParameterInfo& info : kAngleTable)
        p[label][std::string(info.name) + "_deg"] = EstimateJson(a[info.index], nullptr);
    }
    j["passport"] = p;
    if (r.passport_covariance_rad2.size() > 0)
      j["passport_covariance"] = AngleCovarianceJson(r.passport_labels, r.passport_covariance_rad2);
  }
  j["fit"]["residual_rms_deg_h"] = r.residual_rms_deg_h;
  j["fit"]["dof"] = r.dof;
  j["fit"]["chi2"] = r.chi2 ? nlohmann::ordered_json(*r.chi2) : nlohmann::ordered_json(nullptr);
  if (!r.consistency_test.empty()) {
    j["fit"]["p_value"] =
        r.p_value ? nlohmann::ordered_json(*r.p_value) : nlohmann::ordered_json(nullptr);
    j["fit"]["consistent"] =
        r.consistent ? nlohmann::ordered_json(*r.consistent) : nlohmann::ordered_json(nullptr);
    j["fit"]["test"] = r.consistency_test;
    if (!r.culprit.empty()) j["fit"]["culprit"] = r.culprit;
  }
  for (const auto& [k, v] : r.method_details.items()) j["fit"][k] = v;
  if (!r.noise.empty()) j["noise"] = r.noise;
  if (!r.rows.empty()) {
    j["rows"] = nlohmann::ordered_json::array();
    for (const RowResidual& row : r.rows) j["rows"].push_back(RowJson(row));
  }
  j["observability"]["rank"] = r.rank;
  j["observability"]["parameters"] = r.parameter_count;
  j["observability"]["unobservable"] = nlohmann::ordered_json::array();
  for (const UnobservableDirection& d : r.unobservable) {
    nlohmann::ordered_json dj;
    dj["parameters"] = d.parameters;
    dj["weights"] = d.weights;
    dj["relative_singular_value"] = d.relative_singular_value;
    j["observability"]["unobservable"].push_back(dj);
  }
  return j;
}

void WriteCalibrationJson(const std::string& path, const CalibrationResult& r) {
  WriteFileAtomically(path, ToJson(r).dump(2) + "\n");
}

std::string FormatCalibrationTable(const CalibrationResult& r) {
  std::string out = fmt::format("method: {}\n", r.method);
  if (r.site.contains("latitude_deg")) {
    // The site the Earth rate and g came from: a wrong latitude is a wrong calibration.
    const auto& s = r.site;
    out += fmt::format("site: latitude {:.6g} deg, height {:g} m", s["latitude_deg"].get<double>(),
                       s.value("height_m", 0.0));
    if (s.contains("g_mps2"))
      out += fmt::format(", g {:.7g} m/s^2 ({})", s["g_mps2"].get<double>(),
                         s.value("g_source", std::string("given")));
    if (s.contains("earth_rate_horizontal_deg_h"))
      out += fmt::format(", Earth rate {:.5g} deg/h horizontal, {:.5g} deg/h vertical",
                         s["earth_rate_horizontal_deg_h"].get<double>(),
                         s.value("earth_rate_vertical_deg_h", 0.0));
    out += "\n";
  }
  auto row = [&](const std::string& name, const Estimate& e, const std::string& unit) {
    const std::string sigma = e.sigma ? fmt::format("{:12.6f}", *e.sigma)
                                      : std::string(e.fitted ? "           -" : "        held");
    out += fmt::format("  {:<16} {:14.6f} {} {}", name, e.value, sigma, unit);
    // The budget lines where sources were separated: which of them the sigma comes from.
    if (e.budget.count("noise"))
      out += fmt::format("  (noise {:.6f}, lock {:.6f}, drift {:.6f}, stand {:.6f})",
                         e.budget.at("noise"), e.budget.at("lock"), e.budget.at("drift"),
                         e.budget.at("stand"));
    else if (e.budget.count("stand"))
      out += fmt::format("  (measurement {:.6f}, stand {:.6f})", e.budget.at("measurement"),
                         e.budget.at("stand"));
    out += "\n";
  };
  for (const GyroCalibration& g : r.gyros) {
    out += fmt::format("gyro {}\n  {:<16} {:>14} {:>12} {}\n", g.id, "parameter", "value", "sigma",
                       "unit");
    for (const ParameterInfo& info : kGyroParameterTable) {
      const auto it = g.parameters.find(info.name);
      if (it != g.parameters.end()) row(info.name, it->second, info.unit);
    }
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
  for (const auto& [k, v] : r.method_details.items()) out += fmt::format(", {} {}", k, v.dump());
  out += "\n";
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

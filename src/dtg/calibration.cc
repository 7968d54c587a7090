#include "dtg/calibration.h"

#include <fmt/format.h>

#include "dtg/atomic_file.h"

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
    j["gyros"].push_back(gj);
  }
  if (r.passport_deg) {
    nlohmann::ordered_json p = nlohmann::ordered_json::object();
    for (const auto& [label, a] : *r.passport_deg) {
      for (const ParameterInfo& info : kAngleTable)
        p[label][std::string(info.name) + "_deg"] = EstimateJson(a[info.index], nullptr);
    }
    j["passport"] = p;
  }
  j["fit"]["residual_rms_deg_h"] = r.residual_rms_deg_h;
  j["fit"]["dof"] = r.dof;
  j["fit"]["chi2"] = r.chi2 ? nlohmann::ordered_json(*r.chi2) : nlohmann::ordered_json(nullptr);
  for (const auto& [k, v] : r.method_details.items()) j["fit"][k] = v;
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
  auto row = [&](const std::string& name, const Estimate& e, const std::string& unit) {
    const std::string sigma = e.sigma ? fmt::format("{:12.6f}", *e.sigma)
                                      : std::string(e.fitted ? "           -" : "        held");
    out += fmt::format("  {:<16} {:14.6f} {} {}\n", name, e.value, sigma, unit);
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
  out += fmt::format("\nobservability: rank {} of {}", r.rank, r.parameter_count);
  if (r.unobservable.empty()) {
    out += ", every parameter determined\n";
  } else {
    out += fmt::format(", {} unobservable direction(s):\n", r.unobservable.size());
    for (const UnobservableDirection& d : r.unobservable) {
      out += "  mixes";
      for (const std::string& p : d.parameters) out += " " + p;
      out += "\n";
    }
  }
  return out;
}

}  // namespace dtg

#include "dtg/calibration.h"

#include <fmt/format.h>

#include "dtg/atomic_file.h"

namespace dtg {

const char* UnitOfParameter(const std::string& name) {
  if (name[0] == 'K') return "deg/h/mA";
  if (name == "wh") return "deg/h/g^2";
  if (name.rfind("w0", 0) == 0) return "deg/h";
  return "deg/h/g";
}

GyroParameters GyroCalibration::Values() const {
  GyroParameters p;
  auto v = [&](const char* n) {
    const auto it = parameters.find(n);
    return it == parameters.end() ? 0.0 : it->second.value;
  };
  p.scale_deg_h_mA = {v("Kx"), v("Kxy"), v("Kyx"), v("Ky")};
  p.gdrift_deg_h_g = {v("wgx"), v("wgy"), v("wkvx"), v("wkvy")};
  p.wh_deg_h_g2 = v("wh");
  return p;
}

void GyroCalibration::SetValues(const GyroParameters& p) {
  parameters["Kx"].value = p.scale_deg_h_mA[kKx];
  parameters["Kxy"].value = p.scale_deg_h_mA[kKxy];
  parameters["Kyx"].value = p.scale_deg_h_mA[kKyx];
  parameters["Ky"].value = p.scale_deg_h_mA[kKy];
  parameters["wgx"].value = p.gdrift_deg_h_g[kWgx];
  parameters["wgy"].value = p.gdrift_deg_h_g[kWgy];
  parameters["wkvx"].value = p.gdrift_deg_h_g[kWkvx];
  parameters["wkvy"].value = p.gdrift_deg_h_g[kWkvy];
  parameters["wh"].value = p.wh_deg_h_g2;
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
    for (const char* name : kGyroParameterNames) {
      const auto it = g.parameters.find(name);
      if (it != g.parameters.end()) params[name] = EstimateJson(it->second, UnitOfParameter(name));
    }
    gj["parameters"] = params;
    nlohmann::ordered_json drift = nlohmann::ordered_json::object();
    for (const auto& [start, w0] : g.drift_deg_h) {
      drift[start]["w0x"] = EstimateJson(w0[0], "deg/h");
      drift[start]["w0y"] = EstimateJson(w0[1], "deg/h");
    }
    gj["drift"] = drift;
    j["gyros"].push_back(gj);
  }
  if (r.passport_deg) {
    nlohmann::ordered_json p = nlohmann::ordered_json::object();
    for (const auto& [label, a] : *r.passport_deg) {
      p[label]["alpha_deg"] = EstimateJson(a[0], nullptr);
      p[label]["beta_deg"] = EstimateJson(a[1], nullptr);
      p[label]["gamma_deg"] = EstimateJson(a[2], nullptr);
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
    out += fmt::format("gyro {}\n  {:<16} {:>14} {:>12} {}\n", g.id, "parameter", "value",
                       "sigma", "unit");
    for (const char* name : kGyroParameterNames) {
      const auto it = g.parameters.find(name);
      if (it != g.parameters.end()) row(name, it->second, UnitOfParameter(name));
    }
    for (const auto& [start, w0] : g.drift_deg_h) {
      row("w0x[" + start + "]", w0[0], "deg/h");
      row("w0y[" + start + "]", w0[1], "deg/h");
    }
  }
  if (r.passport_deg) {
    out += "passport (estimated)\n";
    const char* names[3] = {"alpha", "beta", "gamma"};
    for (const auto& [label, a] : *r.passport_deg)
      for (int k = 0; k < 3; ++k) row(std::string(names[k]) + "[" + label + "]", a[k], "deg");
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

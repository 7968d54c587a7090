#include "dtg/study/study_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/input_file.h"
#include "dtg/text_number.h"
#include "dtg/yaml_util.h"

namespace dtg::study {

const std::vector<std::string> kAxisNames = {"misalignment_deg",
                                             "passport_error_deg",
                                             "base_azimuth_error_deg",
                                             "latitude_error_deg",
                                             "noise_current_sigma_mA",
                                             "adc_bits",
                                             "turn_on_spread_deg_h",
                                             "drift_random_walk_deg_h_per_rth",
                                             "lock_repeatability_arcsec",
                                             "dwell_s",
                                             "repeats",
                                             "base_azimuth_deg"};

const char* MethodName(Method m) {
  switch (m) {
    case Method::kAnalyticIdeal:
      return "analytic-ideal";
    case Method::kAnalyticPassport:
      return "analytic-passport";
    case Method::kIterative:
      return "iterative";
    case Method::kJoint:
      return "joint";
    case Method::kJointPassport:
      return "joint-passport";
  }
  return "?";
}

std::vector<GridPoint> StudySpec::Grid() const {
  std::vector<GridPoint> grid(1);
  for (size_t a = 0; a < axes.size(); ++a) {
    std::vector<GridPoint> next;
    for (const GridPoint& g : grid)
      for (double v : axis_values[a]) {
        GridPoint p = g;
        p.values[axes[a]] = v;
        next.push_back(p);
      }
    grid = next;
  }
  return grid;
}

long StudySpec::TotalTrials() const { return static_cast<long>(Grid().size()) * trials_per_point; }

namespace {

std::string At(const std::string& src, const YAML::Node& n) {
  return Where(src, n.Mark().line + 1, n.Mark().column + 1);
}

double Number(const std::string& src, const YAML::Node& n, const std::string& what) {
  const std::optional<double> v = n.IsScalar() ? ParseFiniteDouble(n.Scalar()) : std::nullopt;
  if (!v) ThrowBadInput("study.number", At(src, n) + ": " + what + " must be a finite number");
  return *v;
}

void CheckAxisValue(const std::string& src, const YAML::Node& n, const std::string& axis,
                    double v) {
  auto fail = [&](const std::string& why) {
    ThrowBadInput("study.range", At(src, n) + ": " + axis + " = " + FormatDouble(v) + ": " + why);
  };
  if (axis == "adc_bits" && (v < 0 || v > 32 || v != std::floor(v)))
    fail("a whole number 0..32 (0: ideal)");
  if (axis == "repeats" && (v < 1 || v > 100 || v != std::floor(v))) fail("a whole number 1..100");
  // The same physical limits as the gyro description and the plan (docs/formats.md).
  if (axis == "dwell_s" && !(v >= 0.01 && v <= 1e6)) fail("must lie in [0.01, 1e6] s");
  if (axis == "noise_current_sigma_mA" && v > 1e3) fail("must not exceed 1000 mA");
  if ((axis == "turn_on_spread_deg_h" || axis == "drift_random_walk_deg_h_per_rth") && v > 1e4)
    fail("must not exceed 1e4");
  if (axis == "lock_repeatability_arcsec" && v > 3600) fail("must not exceed 3600 arcsec");
  if (axis == "passport_error_deg" && v > 30) fail("must not exceed 30 deg");
  if (axis == "base_azimuth_error_deg" && std::fabs(v) > 360) fail("must lie in [-360, 360] deg");
  if (axis == "latitude_error_deg" && std::fabs(v) > 90) fail("must lie in [-90, 90] deg");
  if (axis == "misalignment_deg" && (v < 0 || v > 30)) fail("must lie in [0, 30] deg");
  if (axis == "base_azimuth_deg" && std::fabs(v) > 360) fail("must lie in [-360, 360] deg");
  if (axis != "base_azimuth_error_deg" && axis != "latitude_error_deg" &&
      axis != "base_azimuth_deg" && v < 0)
    fail("must not be negative");
}

std::string Resolve(const std::string& study_path, const std::string& rel) {
  namespace fs = std::filesystem;
  const fs::path p(rel);
  if (p.is_absolute()) return rel;
  return (fs::path(study_path).parent_path() / p).lexically_normal().string();
}

// ParseStudySpecText's phases: the methods list, the varied axes and the plot section.

std::vector<Method> ReadMethods(const std::string& path, const YAML::Node& methods) {
  std::vector<Method> out;
  for (const YAML::Node& m : methods) {
    const std::string name = m.as<std::string>();
    bool found = false;
    for (Method k : {Method::kAnalyticIdeal, Method::kAnalyticPassport, Method::kIterative,
                     Method::kJoint, Method::kJointPassport})
      if (name == MethodName(k)) {
        out.push_back(k);
        found = true;
      }
    if (!found)
      ThrowBadInput("study.method", At(path, m) + ": unknown method '" + Excerpt(name) +
                                        "' (analytic-ideal, analytic-passport, iterative, joint, "
                                        "joint-passport)");
  }
  return out;
}

// vary: axis -> a value or a list of values, each within the axis's limits.
void ReadVary(const std::string& path, const YAML::Node& vary, StudySpec& s) {
  if (!vary.IsMap()) ThrowBadInput("study.schema", At(path, vary) + ": vary must be a mapping");
  for (const auto& kv : vary) {
    const std::string axis = kv.first.as<std::string>();
    if (std::find(kAxisNames.begin(), kAxisNames.end(), axis) == kAxisNames.end()) {
      std::string list;
      for (const std::string& a : kAxisNames) list += (list.empty() ? "" : ", ") + a;
      ThrowBadInput("study.axis",
                    At(path, kv.first) + ": unknown axis '" + Excerpt(axis) + "' (" + list + ")");
    }
    std::vector<double> values;
    if (kv.second.IsSequence()) {
      for (const YAML::Node& v : kv.second) values.push_back(Number(path, v, axis));
    } else {
      values.push_back(Number(path, kv.second, axis));
    }
    if (values.empty()) ThrowBadInput("study.schema", At(path, kv.second) + ": empty list");
    for (size_t i = 0; i < values.size(); ++i)
      CheckAxisValue(path, kv.second.IsSequence() ? kv.second[i] : kv.second, axis, values[i]);
    s.axes.push_back(axis);
    s.axis_values.push_back(values);
  }
}

// plot: x (one of the varied axes), parameters, metrics, log_x and a reference line.
void ReadPlot(const std::string& path, const YAML::Node& plot, StudySpec& s) {
  if (plot["x"]) s.plot_x = plot["x"].as<std::string>();
  if (plot["parameters"]) s.plot_parameters = plot["parameters"].as<std::vector<std::string>>();
  if (plot["metric"]) s.plot_metrics = {plot["metric"].as<std::string>()};
  if (plot["metrics"]) s.plot_metrics = plot["metrics"].as<std::vector<std::string>>();
  if (plot["log_x"]) s.plot_log_x = plot["log_x"].as<bool>();
  if (const YAML::Node ref = plot["reference"]) {
    s.reference_title = ref["title"] ? ref["title"].as<std::string>() : "reference";
    if (ref["values"])
      for (const auto& kv : ref["values"])
        s.reference[kv.first.as<std::string>()] = Number(path, kv.second, "reference value");
  }
  if (!s.plot_x.empty() && std::find(s.axes.begin(), s.axes.end(), s.plot_x) == s.axes.end())
    ThrowBadInput("study.plot", At(path, plot["x"]) + ": plot x '" + Excerpt(s.plot_x) +
                                    "' is not one of the varied axes");
  const std::set<std::string> metrics = {"rms",
                                         "scatter",
                                         "bias",
                                         "mean_sigma",
                                         "z2",
                                         "failure_rate",
                                         "convergence_rate",
                                         "predicted_convergence_rate",
                                         "mean_iterations",
                                         "mean_spectral_radius"};
  for (const std::string& m : s.plot_metrics)
    if (!metrics.count(m))
      ThrowBadInput("study.plot", At(path, plot) + ": unknown metric '" + Excerpt(m) +
                                      "' (rms, scatter, bias, mean_sigma, z2, failure_rate, "
                                      "convergence_rate, predicted_convergence_rate, "
                                      "mean_iterations, mean_spectral_radius)");
}

}  // namespace

StudySpec ParseStudySpecText(const std::string& text, const std::string& path);

StudySpec ReadStudySpec(const std::string& path) {
  return ParseStudySpec(ReadInputFile(path, kStudyInput), path);
}

StudySpec ParseStudySpec(const std::string& text, const std::string& path) {
  try {
    return ParseStudySpecText(text, path);
  } catch (const YAML::Exception& e) {
    ThrowBadInput("study.schema", Where(path, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
}

StudySpec ParseStudySpecText(const std::string& text, const std::string& path) {
  StudySpec s;
  s.source = path;
  s.text = text;
  RefuseOtherKind("study.format", path, text, {"dtg-study/1"});
  const YAML::Node root = LoadConfigYaml(s.text, path, "study");
  if (!root.IsMap()) ThrowBadInput("study.syntax", path + ": expected a mapping (dtg-study/1)");
  const std::set<std::string> keys = {"format",
                                      "name",
                                      "description",
                                      "seed",
                                      "trials",
                                      "plan",
                                      "gyro",
                                      "latitude_deg",
                                      "height_m",
                                      "methods",
                                      "misalignment_pattern",
                                      "vary",
                                      "plot"};
  for (const auto& kv : root)
    if (!keys.count(kv.first.as<std::string>()))
      ThrowBadInput("study.key", At(path, kv.first) + ": unknown key '" +
                                     Excerpt(kv.first.as<std::string>()) + "'");
  if (!root["format"] || root["format"].as<std::string>() != "dtg-study/1")
    ThrowBadInput("study.format", path + ": format must be dtg-study/1");
  auto need = [&](const char* key) {
    if (!root[key]) ThrowBadInput("study.key", path + ": '" + Excerpt(key) + "' is required");
    return root[key];
  };
  s.name = root["name"] ? root["name"].as<std::string>() : "study";
  if (root["seed"]) {
    const double seed = Number(path, root["seed"], "seed");
    if (seed < 0 || seed != std::floor(seed) || seed > 9.0e15)
      ThrowBadInput("study.range",
                    At(path, root["seed"]) + ": seed must be a whole number in [0, 9e15]");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  const double trials = Number(path, need("trials"), "trials");
  if (trials < 1 || trials > 1e8 || trials != std::floor(trials))
    ThrowBadInput("study.range",
                  At(path, root["trials"]) + ": trials must be a whole number in [1, 1e8]");
  s.trials_per_point = static_cast<int>(trials);
  s.plan_path = Resolve(path, need("plan").as<std::string>());
  s.gyro_path = Resolve(path, need("gyro").as<std::string>());
  s.plan = ReadTestPlanYaml(s.plan_path);
  s.gyro = sim::ReadGyroDescriptionYaml(s.gyro_path);
  s.latitude_deg = Number(path, need("latitude_deg"), "latitude_deg");
  if (std::fabs(s.latitude_deg) > 90)
    ThrowBadInput("study.range", At(path, root["latitude_deg"]) + ": latitude outside [-90, 90]");
  if (root["height_m"]) s.height_m = Number(path, root["height_m"], "height_m");
  if (s.height_m < -12000 || s.height_m > 10000)  // as the site file
    ThrowBadInput("study.range", At(path, root["height_m"]) + ": height outside [-12000, 10000] m");
  const YAML::Node methods = need("methods");
  if (!methods.IsSequence() || methods.size() == 0)
    ThrowBadInput("study.schema", At(path, methods) + ": methods must be a non-empty list");
  s.methods = ReadMethods(path, methods);
  if (root["misalignment_pattern"]) {
    const std::string p = root["misalignment_pattern"].as<std::string>();
    if (p != "random" && p != "worst")
      ThrowBadInput("study.value", At(path, root["misalignment_pattern"]) +
                                       ": misalignment_pattern is random or worst");
    s.worst_pattern = p == "worst";
  }
  if (const YAML::Node vary = root["vary"]) ReadVary(path, vary, s);
  if (const YAML::Node plot = root["plot"]) ReadPlot(path, plot, s);
  if (s.plot_x.empty() && !s.axes.empty()) s.plot_x = s.axes.front();
  return s;
}

}  // namespace dtg::study

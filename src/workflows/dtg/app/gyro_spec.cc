#include "dtg/app/gyro_spec.h"

#include <cmath>

#include "dtg/error.h"
#include "dtg/input_file.h"
#include "dtg/parameters.h"
#include "dtg/yaml_util.h"

namespace dtg::app {

namespace {

constexpr InputKind kSpecInput{"spec", "gyro specification", 1 * kMiB};

bool KnownParameter(const std::string& name) {
  for (const ParameterInfo& p : kGyroParameterTable)
    if (name == p.name) return true;
  for (const ParameterInfo& p : kStartDriftTable)
    if (name == p.name) return true;
  return false;
}

double FiniteNumber(const YAML::Node& n, const std::string& source, const std::string& what) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    ThrowBadInput("spec.schema", YamlAt(source, n) + ": " + what + " is not a number");
  }
  if (!std::isfinite(v))
    ThrowBadInput("spec.schema", YamlAt(source, n) + ": " + what + " is not finite");
  return v;
}

}  // namespace

GyroSpec ReadGyroSpec(const std::string& path) {
  return ParseGyroSpec(ReadInputFile(path, kSpecInput), path);
}

GyroSpec ParseGyroSpec(const std::string& text, const std::string& source) {
  const YAML::Node root = LoadConfigYaml(text, source, "spec");
  GyroSpec spec;
  spec.source = source;
  try {
    if (!root.IsMap() || !root["format"] || root["format"].as<std::string>() != "dtg-gyro-spec/1")
      ThrowBadInput("spec.format", source +
                                       ": not a gyro specification (expected 'format: "
                                       "dtg-gyro-spec/1')");
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (key != "format" && key != "name" && key != "parameters")
        ThrowBadInput("spec.schema", YamlAt(source, kv.first) + ": unknown key '" + Excerpt(key) +
                                         "' (expected format, name, parameters)");
    }
    if (root["name"]) spec.name = root["name"].as<std::string>();
    const YAML::Node params = root["parameters"];
    if (!params || !params.IsMap() || params.size() == 0)
      ThrowBadInput("spec.schema", source +
                                       ": 'parameters' must map parameter names to "
                                       "{nominal, tolerance}");
    for (const auto& kv : params) {
      const std::string name = kv.first.as<std::string>();
      if (!KnownParameter(name))
        ThrowBadInput("spec.parameter", YamlAt(source, kv.first) + ": '" + Excerpt(name) +
                                            "' is not a gyro parameter (Kx Ky Kxy Kyx wgx wgy "
                                            "wkvx wkvy wh w0x w0y)");
      const YAML::Node& entry = kv.second;
      if (!entry.IsMap() || !entry["nominal"] || !entry["tolerance"])
        ThrowBadInput("spec.schema",
                      YamlAt(source, entry) + ": " + name + " needs {nominal, tolerance}");
      for (const auto& f : entry) {
        const std::string k = f.first.as<std::string>();
        if (k != "nominal" && k != "tolerance")
          ThrowBadInput("spec.schema", YamlAt(source, f.first) + ": unknown key '" + Excerpt(k) +
                                           "' (expected nominal, tolerance)");
      }
      SpecLimit limit;
      limit.nominal = FiniteNumber(entry["nominal"], source, name + ".nominal");
      limit.tolerance = FiniteNumber(entry["tolerance"], source, name + ".tolerance");
      if (limit.tolerance < 0.0)
        ThrowBadInput("spec.schema",
                      YamlAt(source, entry["tolerance"]) + ": " + name + ".tolerance is negative");
      spec.limits[name] = limit;
    }
  } catch (const YAML::Exception& e) {
    ThrowBadInput("spec.schema", Where(source, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
  return spec;
}

}  // namespace dtg::app

#include "dtg/app/gyro_spec.h"

#include <cmath>

#include "dtg/calibration.h"
#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/input_file.h"
#include "dtg/parameters.h"
#include "dtg/text_number.h"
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

// A bound of a plausible range: a number, infinite allowed (a range that bounds the sign only).
double RangeBound(const YAML::Node& n, const std::string& source, const std::string& what) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    ThrowBadInput("spec.schema", YamlAt(source, n) + ": " + what + " is not a number");
  }
  if (std::isnan(v)) ThrowBadInput("spec.schema", YamlAt(source, n) + ": " + what + " is NaN");
  return v;
}

std::string RangeText(double low, double high) {
  return "[" + FormatDouble(low) + ", " + FormatDouble(high) + "]";
}

PlausibleRange ReadPlausible(const YAML::Node& n, const std::string& source,
                             const std::string& name) {
  if (!n.IsSequence() || n.size() != 2)
    ThrowBadInput("spec.schema", YamlAt(source, n) + ": " + name +
                                     ".plausible must be [low, high] in " + UnitOfParameter(name));
  const PlausibleRange r{RangeBound(n[0], source, name + ".plausible low"),
                         RangeBound(n[1], source, name + ".plausible high")};
  if (r.low > r.high)
    ThrowBadInput("spec.schema", YamlAt(source, n) + ": " + name + ".plausible " +
                                     RangeText(r.low, r.high) + " has its low above its high");
  return r;
}

// One entry of `parameters`: {nominal, tolerance}, {plausible} or all three.
void ReadEntry(const std::string& name, const YAML::Node& entry, const std::string& source,
               GyroSpec* spec) {
  if (!entry.IsMap())
    ThrowBadInput("spec.schema", YamlAt(source, entry) + ": " + name +
                                     " needs {nominal, tolerance} and/or plausible");
  for (const auto& f : entry) {
    const std::string k = f.first.as<std::string>();
    if (k != "nominal" && k != "tolerance" && k != "plausible")
      ThrowBadInput("spec.schema", YamlAt(source, f.first) + ": unknown key '" + Excerpt(k) +
                                       "' (expected nominal, tolerance, plausible)");
  }
  const bool has_limit = entry["nominal"] || entry["tolerance"];
  if (!has_limit && !entry["plausible"])
    ThrowBadInput("spec.schema", YamlAt(source, entry) + ": " + name +
                                     " needs {nominal, tolerance} and/or plausible");
  if (has_limit && (!entry["nominal"] || !entry["tolerance"]))
    ThrowBadInput("spec.schema",
                  YamlAt(source, entry) + ": " + name + " needs both nominal and tolerance");
  if (has_limit) {
    SpecLimit limit;
    limit.nominal = FiniteNumber(entry["nominal"], source, name + ".nominal");
    limit.tolerance = FiniteNumber(entry["tolerance"], source, name + ".tolerance");
    if (limit.tolerance < 0.0)
      ThrowBadInput("spec.schema",
                    YamlAt(source, entry["tolerance"]) + ": " + name + ".tolerance is negative");
    spec->limits[name] = limit;
  }
  if (!entry["plausible"]) return;
  const PlausibleRange range = ReadPlausible(entry["plausible"], source, name);
  // A value that passes the specification but is refused as implausible would be a
  // contradiction of the file itself.
  if (has_limit &&
      !(range.Contains(spec->limits[name].low()) && range.Contains(spec->limits[name].high())))
    ThrowBadInput("spec.schema",
                  YamlAt(source, entry["plausible"]) + ": " + name + ": the limits " +
                      RangeText(spec->limits[name].low(), spec->limits[name].high()) +
                      " are not inside the plausible range " + RangeText(range.low, range.high));
  spec->plausible[name] = range;
}

}  // namespace

GyroSpec ReadGyroSpec(const std::string& path) {
  return ParseGyroSpec(ReadInputFile(path, kSpecInput), path);
}

GyroSpec ParseGyroSpec(const std::string& text, const std::string& source) {
  RefuseOtherKind("spec.format", source, text, {"dtg-gyro-spec/1"});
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
                                       "{nominal, tolerance} and/or plausible");
    for (const auto& kv : params) {
      const std::string name = kv.first.as<std::string>();
      if (!KnownParameter(name))
        ThrowBadInput("spec.parameter", YamlAt(source, kv.first) + ": '" + Excerpt(name) +
                                            "' is not a gyro parameter (Kx Ky Kxy Kyx wgx wgy "
                                            "wkvx wkvy wh w0x w0y)");
      ReadEntry(name, kv.second, source, &spec);
    }
  } catch (const YAML::Exception& e) {
    ThrowBadInput("spec.schema", Where(source, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
  return spec;
}

GyroSpec ReadGyroSpecWithLimits(const std::string& path) {
  GyroSpec spec = ReadGyroSpec(path);
  if (spec.limits.empty())
    ThrowBadInput("spec.no-limits", path +
                                        ": the specification has plausible ranges only, no "
                                        "{nominal, tolerance} to decide against or scale by");
  return spec;
}

}  // namespace dtg::app

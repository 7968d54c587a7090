#include "dtg/sim/gyro_description.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <set>

#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/input_file.h"
#include "dtg/text_number.h"
#include "dtg/yaml_util.h"

namespace dtg::sim {

double GyroNoise::AdcStep_mA() const {
  return adc_bits > 0 ? 2.0 * adc_range_mA / std::ldexp(1.0, adc_bits) : 0.0;
}

namespace {

std::string At(const std::string& source, const YAML::Node& n) { return YamlAt(source, n); }

constexpr double kMaxModelValue = 1e4;  // deg/h/mA, deg/h/g, deg/h/g^2, deg/h
constexpr double kMaxCurrentSigma_mA = kSigmaCurrentRange_mA.hi;  // white noise of one sample
constexpr double kMaxCurrent_mA = 1e4;                            // ADC full scale
constexpr double kMaxLock_arcsec = 3600;                          // as --lock-repeatability-arcsec

// Where each numeric key goes; one table so that the reader, the error message listing the
// allowed keys and the documentation cannot drift apart.
std::map<std::string, double*> NumericKeys(GyroDescription& g) {
  std::map<std::string, double*> keys;
  for (const ParameterInfo& info : kGyroParameterTable) keys[info.name] = &g.parameters.Value(info);
  for (const ParameterInfo& info : kStartDriftTable) keys[info.name] = &g.w0_mean_deg_h(info.index);
  keys.insert({{"noise_current_sigma_mA", &g.noise.noise_current_sigma_mA},
               {"turn_on_spread_deg_h", &g.noise.turn_on_spread_deg_h},
               {"drift_random_walk_deg_h_per_rth", &g.noise.drift_random_walk_deg_h_per_rth},
               {"adc_range_mA", &g.noise.adc_range_mA},
               {"lock_repeatability_arcsec", &g.noise.lock_repeatability_arcsec}});
  return keys;
}

GyroDescription ReadRoot(const YAML::Node& root, const std::string& source) {
  if (!root.IsMap())
    ThrowBadInput("gyro.schema", At(source, root) + ": a gyro description must be a mapping");
  GyroDescription g;
  std::map<std::string, double*> numeric = NumericKeys(g);
  bool has_kx = false, has_ky = false;
  std::set<std::string> seen;
  std::map<std::string, std::string> locations;  // key -> file:line:column of its value
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& value = kv.second;
    const std::string where = At(source, value);
    locations[key] = where;
    if (!seen.insert(key).second)
      ThrowBadInput("gyro.duplicate",
                    At(source, kv.first) + ": key '" + Excerpt(key) + "' given twice");
    if (auto it = numeric.find(key); it != numeric.end()) {
      const std::optional<double> v =
          value.IsScalar() ? ParseFiniteDouble(value.Scalar()) : std::nullopt;
      if (!v) ThrowBadInput("gyro.number", where + ": " + key + " must be a finite number");
      *it->second = *v;
      has_kx |= it->second == &g.parameters.scale_deg_h_mA[kKx];
      has_ky |= it->second == &g.parameters.scale_deg_h_mA[kKy];
    } else if (key == "adc_bits") {
      const std::optional<long> v = value.IsScalar() ? ParseLong(value.Scalar()) : std::nullopt;
      // 0 bits is no converter at all: an ideal channel is written by leaving the key out.
      if (!v || *v < 1 || *v > 32)
        ThrowBadInput("gyro.range", where +
                                        ": adc_bits must be a whole number in 1..32 (leave the "
                                        "key out for an ideal, unquantised channel)");
      g.noise.adc_bits = static_cast<int>(*v);
    } else if (key == "id" || key == "description" || key == "format") {
      if (!value.IsScalar() || (key == "id" && value.Scalar().empty()))
        ThrowBadInput("gyro.schema", where + ": " + key + " must be a text");
      if (key == "id") g.id = value.Scalar();
      if (key == "description") g.description = value.Scalar();
      if (key == "format" && value.Scalar() != "dtg-gyro/1")
        ThrowBadInput("gyro.format", where + ": format must be dtg-gyro/1");
    } else {
      std::string list = "id, description, format, adc_bits";
      for (const auto& n : numeric) list += ", " + n.first;
      ThrowBadInput("gyro.key", At(source, kv.first) + ": unknown key '" + Excerpt(key) +
                                    "' in the gyro description (allowed: " + list + ")");
    }
  }
  if (!has_kx || !has_ky)
    ThrowBadInput("gyro.key", At(source, root) + ": Kx and Ky (deg/h/mA) are required");
  ValidateGyroDescription(g, At(source, root), locations);
  return g;
}

}  // namespace

void ValidateGyroDescription(const GyroDescription& g, const std::string& where,
                             const std::map<std::string, std::string>& key_locations) {
  // The key's own line and column where the file gave it, else the description's.
  auto at = [&](const std::string& key) {
    const auto it = key_locations.find(key);
    return it == key_locations.end() ? where : it->second;
  };
  const GyroParameters& p = g.parameters;
  const Eigen::Matrix2d K = p.K();
  if (!(K(0, 0) > 0 && K(1, 1) > 0 && K.determinant() > 0))
    ThrowBadInput("gyro.scale", at("Kx") +
                                    ": the scale matrix K = [[Kx, Kxy], [Kyx, Ky]] must have "
                                    "Kx > 0, Ky > 0 and det K > 0 (a torquer that works)");
  // Physical limits (docs/formats.md, gyro description): a DTG's scale factors are ~10-1000
  // deg/h/mA and its drifts a few deg/h; 1e4 in each unit is beyond any gyro, and larger values
  // overflow the simulator's sums of squares instead of simulating anything.
  for (const ParameterInfo& info : kGyroParameterTable)
    if (!(std::fabs(p.Value(info)) <= kMaxModelValue))
      ThrowBadInput("gyro.range", at(info.name) + ": " + info.name + " = " +
                                      FormatDouble(p.Value(info)) + " " + info.unit +
                                      " is beyond +-1e4");
  for (const ParameterInfo& info : kStartDriftTable)
    if (!(std::fabs(g.w0_mean_deg_h(info.index)) <= kMaxModelValue))
      ThrowBadInput("gyro.range", at(info.name) + ": " + info.name + " is beyond +-1e4 deg/h");
  const GyroNoise& n = g.noise;
  const struct {
    const char* key;
    double value, max;
  } noise[] = {
      {"noise_current_sigma_mA", n.noise_current_sigma_mA, kMaxCurrentSigma_mA},
      {"turn_on_spread_deg_h", n.turn_on_spread_deg_h, kMaxModelValue},
      {"drift_random_walk_deg_h_per_rth", n.drift_random_walk_deg_h_per_rth, kMaxModelValue},
      {"lock_repeatability_arcsec", n.lock_repeatability_arcsec, kMaxLock_arcsec},
      {"adc_range_mA", n.adc_range_mA, kMaxCurrent_mA}};
  for (const auto& k : noise)
    if (!(k.value >= 0 && k.value <= k.max))
      ThrowBadInput("gyro.range", at(k.key) + ": " + k.key + " = " + FormatDouble(k.value) +
                                      ": must be >= 0 and at most " + FormatDouble(k.max));
  if (n.adc_bits < 0 || n.adc_bits > 32)
    ThrowBadInput("gyro.range", where + ": adc_bits must be in 0..32 (0: ideal)");
  if (n.adc_bits > 0 && !(n.adc_range_mA > 0))
    ThrowBadInput("gyro.range", at("adc_range_mA") +
                                    ": adc_bits > 0 needs a positive adc_range_mA (full scale "
                                    "+-range, mA)");
}

GyroDescription ParseGyroDescriptionYaml(const std::string& text, const std::string& source) {
  if (text.find('\0') != std::string::npos)
    ThrowBadInput("gyro.binary", source + ": NUL byte: not a YAML text file");
  RefuseOtherKind("gyro.format", source, text, {kGyroDescriptionTag});
  const YAML::Node root = LoadConfigYaml(text, source, "gyro");
  if (!root || root.IsNull()) ThrowBadInput("gyro.empty", source + ": empty gyro description");
  try {
    return ReadRoot(root, source);
  } catch (const YAML::Exception& e) {
    ThrowBadInput("gyro.schema", Where(source, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
}

GyroDescription ReadGyroDescriptionYaml(const std::string& path) {
  return ParseGyroDescriptionYaml(ReadInputFile(path, kGyroInput), path);
}

}  // namespace dtg::sim

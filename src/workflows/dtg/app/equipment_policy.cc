#include "dtg/app/equipment_policy.h"

#include "dtg/error.h"
#include "dtg/yaml_util.h"

namespace dtg::app {

namespace {

[[noreturn]] void Schema(const std::string& at, const std::string& what) {
  ThrowBadInput("lab.schema", at + ": " + what);
}

}  // namespace

PastDuePolicy ReadEquipmentPolicy(const YAML::Node& root, const std::string& source) {
  if (!root.IsMap() || !root["equipment_policy"]) return PastDuePolicy::kWarn;
  const YAML::Node p = root["equipment_policy"];
  if (!p.IsMap()) Schema(YamlAt(source, p), "'equipment_policy' must be a mapping");
  for (const auto& kv : p) {
    const std::string key = kv.first.as<std::string>();
    if (key != "past_due")
      Schema(YamlAt(source, kv.first),
             "unknown key '" + Excerpt(key) + "' in equipment_policy (expected past_due)");
  }
  if (!p["past_due"]) Schema(YamlAt(source, p), "equipment_policy needs 'past_due'");
  const YAML::Node v = p["past_due"];
  const std::string value = v.IsScalar() ? v.as<std::string>() : std::string();
  if (value == "warn") return PastDuePolicy::kWarn;
  if (value == "refuse") return PastDuePolicy::kRefuse;
  Schema(YamlAt(source, v),
         "equipment_policy.past_due '" + Excerpt(value) + "' is not warn or refuse");
}

}  // namespace dtg::app

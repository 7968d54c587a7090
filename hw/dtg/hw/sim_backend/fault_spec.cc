#include "dtg/hw/sim_backend/fault_spec.h"

#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "dtg/error.h"
#include "dtg/text_number.h"

namespace dtg::hw {

namespace {

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  return parts;
}

double Number(const std::map<std::string, std::string>& keys, const std::string& key,
              const std::string& item) {
  const auto it = keys.find(key);
  if (it == keys.end())
    ThrowBadInput("faults.missing-key", "--faults: '" + item + "' needs " + key + "=VALUE");
  const std::optional<double> v = ParseFiniteDouble(it->second);
  if (!v || *v < 0)
    ThrowBadInput("faults.bad-number",
                  "--faults: '" + item + "': " + key + " must be a non-negative number");
  return *v;
}

}  // namespace

FaultSpec ParseFaultSpec(const std::string& text) {
  FaultSpec spec;
  if (text.empty()) return spec;
  static const std::map<std::string, std::set<std::string>> kKeys = {
      {"link-drop", {"after", "for"}},
      {"garble", {"p", "seed"}},
      {"wrong-code", {"move"}},
      {"stuck", {"move"}},
      {"rotor-stop", {"at"}}};
  for (const std::string& item : Split(text, ',')) {
    const std::vector<std::string> parts = Split(item, ':');
    if (parts.empty() || !kKeys.count(parts[0]))
      ThrowBadInput("faults.unknown", "--faults: unknown fault '" + item +
                                          "' (link-drop, garble, wrong-code, stuck, rotor-stop)");
    std::map<std::string, std::string> keys;
    for (std::size_t i = 1; i < parts.size(); ++i) {
      const std::size_t eq = parts[i].find('=');
      const std::string key = parts[i].substr(0, eq);
      if (eq == std::string::npos || !kKeys.at(parts[0]).count(key))
        ThrowBadInput("faults.unknown-key",
                      "--faults: '" + item + "': unknown key '" + parts[i] + "'");
      keys[key] = parts[i].substr(eq + 1);
    }
    const std::string& kind = parts[0];
    if (kind == "link-drop") {
      spec.link_drop_after_requests = static_cast<long>(Number(keys, "after", item));
      spec.link_drop_for_s = Number(keys, "for", item);
    } else if (kind == "garble") {
      spec.garble_probability = Number(keys, "p", item);
      if (spec.garble_probability > 1)
        ThrowBadInput("faults.bad-number", "--faults: garble p must lie in [0, 1]");
      if (keys.count("seed"))
        spec.garble_seed = static_cast<std::uint64_t>(Number(keys, "seed", item));
    } else if (kind == "wrong-code") {
      spec.wrong_code_move = static_cast<int>(Number(keys, "move", item));
    } else if (kind == "stuck") {
      spec.stuck_move = static_cast<int>(Number(keys, "move", item));
    } else {
      spec.rotor_stop_at_s = Number(keys, "at", item);
    }
  }
  return spec;
}

}  // namespace dtg::hw

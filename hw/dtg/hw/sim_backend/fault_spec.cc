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

// A bad item of the spec: the request field `faults` with the item as its value.
[[noreturn]] void BadItem(const std::string& id, const std::string& item, const std::string& why) {
  ThrowBadField(id, RequestField("faults") + ": '" + item + "'" + why,
                {"faults", item, "", "", {}});
}

double Number(const std::map<std::string, std::string>& keys, const std::string& key,
              const std::string& item, const Range& range = kFaultNumberRange) {
  const auto it = keys.find(key);
  if (it == keys.end()) BadItem("faults.missing-key", item, " needs " + key + "=VALUE");
  const std::optional<double> v = ParseFiniteDouble(it->second);
  if (!v || !range.Contains(*v))
    BadItem("faults.bad-number", item,
            ": " + key +
                (&range == &kFaultNumberRange ? std::string(" must be a non-negative number")
                                              : " must lie in " + range.Text()));
  return *v;
}

void CheckNumber(const char* what, double value, const Range& range) {
  if (range.Contains(value)) return;
  const std::string text = ValueText(value);
  ThrowBadField("faults.bad-number",
                RequestField("faults") + ": " + what + "=" + text + " is outside " + range.Text(),
                {"faults", text, range.Text(), "", {}});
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
      BadItem("faults.unknown", item,
              " is no fault (link-drop, garble, wrong-code, stuck, rotor-stop)");
    std::map<std::string, std::string> keys;
    for (std::size_t i = 1; i < parts.size(); ++i) {
      const std::size_t eq = parts[i].find('=');
      const std::string key = parts[i].substr(0, eq);
      if (eq == std::string::npos || !kKeys.at(parts[0]).count(key))
        BadItem("faults.unknown-key", item, ": unknown key '" + parts[i] + "'");
      keys[key] = parts[i].substr(eq + 1);
    }
    const std::string& kind = parts[0];
    if (kind == "link-drop") {
      spec.link_drop_after_requests = static_cast<long>(Number(keys, "after", item));
      spec.link_drop_for_s = Number(keys, "for", item);
    } else if (kind == "garble") {
      spec.garble_probability = Number(keys, "p", item, kGarbleProbabilityRange);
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
  spec.Validate();
  return spec;
}

void FaultSpec::Validate() const {
  if (link_drop_after_requests)
    CheckNumber("link-drop after", static_cast<double>(*link_drop_after_requests),
                kFaultNumberRange);
  CheckNumber("link-drop for", link_drop_for_s, kFaultNumberRange);
  CheckNumber("garble p", garble_probability, kGarbleProbabilityRange);
  if (wrong_code_move) CheckNumber("wrong-code move", *wrong_code_move, kFaultNumberRange);
  if (stuck_move) CheckNumber("stuck move", *stuck_move, kFaultNumberRange);
  if (rotor_stop_at_s) CheckNumber("rotor-stop at", *rotor_stop_at_s, kFaultNumberRange);
}

}  // namespace dtg::hw

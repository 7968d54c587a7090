#include "dtg/allan/dwell_recommendation.h"

#include <cassert>

#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/json_util.h"

namespace dtg::allan {

DwellRecommendation RecommendDwell(const std::vector<AllanSeries>& series) {
  assert(!series.empty());
  DwellRecommendation d;
  bool any = false;
  for (const AllanSeries& s : series) {
    if (!s.bottom.reached) continue;
    if (!any || s.bottom.tau_s < d.dwell_s) d = {s.bottom.tau_s, true, s.Label()};
    any = true;
  }
  if (any) return d;
  for (const AllanSeries& s : series) {
    const double longest_s = s.points.back().tau_s;
    if (d.series.empty() || longest_s > d.dwell_s) d = {longest_s, false, s.Label()};
  }
  return d;
}

nlohmann::ordered_json DwellJson(const DwellRecommendation& d) {
  nlohmann::ordered_json j;
  j["recommended_s"] = d.dwell_s;
  j["bottom_reached"] = d.bottom_reached;
  j["series"] = d.series;
  return j;
}

DwellRecommendation ReadAllanDwell(const std::string& path) {
  const nlohmann::json j = ReadJsonFileOfKind(path, "allan", {"dtg-allan/1"});
  if (!j.is_object() || !j.contains("format") || j["format"] != "dtg-allan/1")
    ThrowBadInput("allan.format",
                  path + ": not a dtg-allan/1 file (the allan analysis writes one)");
  const auto dwell = j.find("dwell");
  if (dwell == j.end() || !dwell->is_object())
    ThrowBadInput("allan.dwell", path + ": no `dwell` object");
  DwellRecommendation d;
  d.dwell_s = JsonNumber(*dwell, "recommended_s", path + ": dwell", "allan.dwell");
  if (!(d.dwell_s > 0))
    ThrowBadInput("allan.dwell", path + ": dwell.recommended_s must be positive");
  const auto reached = dwell->find("bottom_reached");
  if (reached == dwell->end() || !reached->is_boolean())
    ThrowBadInput("allan.dwell", path + ": dwell.bottom_reached must be true or false");
  d.bottom_reached = reached->get<bool>();
  const auto label = dwell->find("series");
  if (label != dwell->end() && label->is_string()) d.series = label->get<std::string>();
  return d;
}

}  // namespace dtg::allan

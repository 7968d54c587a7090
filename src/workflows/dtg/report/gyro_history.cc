#include "dtg/report/gyro_history.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/parameters.h"
#include "dtg/report/passport_used.h"

namespace dtg::report {

namespace {

nlohmann::ordered_json ValueSigmaJson(const Estimate& e, const char* unit) {
  return {{"value", e.value},
          {"sigma", e.sigma ? nlohmann::ordered_json(*e.sigma) : nullptr},
          {"unit", unit}};
}

// Each start's w0x, w0y as value, sigma, unit.
nlohmann::ordered_json DriftJson(const std::map<std::string, std::array<Estimate, 2>>& drift) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [start, w0] : drift)
    for (const ParameterInfo& p : kStartDriftTable)
      out[start][p.name] = ValueSigmaJson(w0[p.index], p.unit);
  return out;
}

SpreadLine Spread(const std::string& name, const std::string& unit, const std::vector<double>& v) {
  SpreadLine l;
  l.name = name;
  l.unit = unit;
  l.n = static_cast<int>(v.size());
  if (v.empty()) return l;
  for (double x : v) l.mean += x / l.n;
  if (l.n > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - l.mean) * (x - l.mean);
    l.sd = std::sqrt(ss / (l.n - 1));
  }
  return l;
}

nlohmann::ordered_json SpreadJson(const std::vector<SpreadLine>& lines) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const SpreadLine& l : lines)
    j[l.name] = {{"n", l.n},
                 {"mean", l.mean},
                 {"sd", l.sd ? nlohmann::ordered_json(*l.sd) : nullptr},
                 {"unit", l.unit}};
  return j;
}

}  // namespace

Repeatability RepeatabilityOf(const std::vector<HistoryEntry>& entries) {
  Repeatability r;
  std::vector<double> all[kStartDriftSize];
  std::vector<std::pair<std::string, std::array<std::vector<double>, kStartDriftSize>>> starts;
  for (const HistoryEntry& e : entries) {
    for (const auto& [start, w0] : e.drift) {
      auto it = std::find_if(starts.begin(), starts.end(),
                             // Not [&]: C++17 lambdas cannot capture a structured binding
                             // (clang refuses it).
                             [&name = start](const auto& s) { return s.first == name; });
      if (it == starts.end()) it = starts.insert(starts.end(), {start, {}});
      for (const ParameterInfo& p : kStartDriftTable) {
        all[p.index].push_back(w0[p.index].value);
        it->second[p.index].push_back(w0[p.index].value);
      }
    }
  }
  for (const ParameterInfo& p : kStartDriftTable)
    r.turn_on.push_back(Spread(p.name, p.unit, all[p.index]));
  for (const auto& [start, values] : starts) {
    std::vector<SpreadLine> lines;
    for (const ParameterInfo& p : kStartDriftTable)
      lines.push_back(Spread(p.name, p.unit, values[p.index]));
    r.by_start.push_back({start, lines});
  }
  for (const ParameterInfo& p : kGyroParameterTable) {
    std::vector<double> v;
    for (const HistoryEntry& e : entries)
      // A parameter held at its value (wh without fit_wh) is no measurement of the gyro.
      if (const Estimate* x = e.parameters.Find(p); x && x->fitted) v.push_back(x->value);
    if (!v.empty()) r.parameters.push_back(Spread(p.name, p.unit, v));
  }
  return r;
}

std::vector<TrendFlag> TrendTest(const std::vector<HistoryEntry>& entries) {
  std::vector<TrendFlag> flags;
  for (std::size_t i = 1; i < entries.size(); ++i)
    for (const ParameterInfo& p : kGyroParameterTable) {
      const Estimate* e1 = entries[i - 1].parameters.Find(p);
      const Estimate* e2 = entries[i].parameters.Find(p);
      if (!e1 || !e2 || !e1->sigma || !e2->sigma) continue;
      const double u1 = *e1->sigma, u2 = *e2->sigma, change = e2->value - e1->value;
      const double limit = 2.0 * std::sqrt(u1 * u1 + u2 * u2);
      if (std::abs(change) > limit)
        flags.push_back({p.name, entries[i - 1].result_id, entries[i].result_id, change, limit});
    }
  return flags;
}

bool Comparable(const HistoryEntry& a, const HistoryEntry& b) {
  return a.plan == b.plan && a.method == b.method && a.stand == b.stand &&
         (a.backend == "sim") == (b.backend == "sim");
}

GyroHistory ComparableHistory(const GyroHistory& history, std::int64_t result_id, int* left_out) {
  const auto like = std::find_if(history.entries.begin(), history.entries.end(),
                                 [&](const HistoryEntry& e) { return e.result_id == result_id; });
  GyroHistory out;
  for (const HistoryEntry& e : history.entries)
    if (like == history.entries.end() || Comparable(e, *like)) out.entries.push_back(e);
  if (left_out) *left_out = static_cast<int>(history.entries.size() - out.entries.size());
  out.trend = TrendTest(out.entries);
  out.repeatability = RepeatabilityOf(out.entries);
  return out;
}

GyroHistory ReadGyroHistory(const std::string& path, const std::string& gyro) {
  hw::Archive archive(path, hw::OpenMode::kReadOnly);
  // One snapshot for every read: a session written meanwhile is seen whole or not at all.
  hw::ReadSnapshot snapshot(archive.db());
  GyroHistory h;
  std::string calibrated;  // the serials with a result, for the message when `gyro` has none
  for (const hw::SessionRecord& s : archive.Sessions()) {
    if (s.gyro_serial != gyro) {
      const std::string listed = " " + s.gyro_serial + ",";
      if (!s.gyro_serial.empty() && !archive.Results(s.id).empty() &&
          (" " + calibrated + ",").find(listed) == std::string::npos)
        calibrated += (calibrated.empty() ? "" : ", ") + s.gyro_serial;
      continue;
    }
    for (const hw::ResultRecord& r : archive.Results(s.id)) {
      const CalibrationResult result =
          CalibrationFromJsonText(r.json, path + ": result " + std::to_string(r.id));
      HistoryEntry e;
      e.created_utc = r.created_utc;
      e.session = s.name;
      e.method = r.method;
      e.plan = s.plan_name;
      e.stand = s.stand_serial;
      e.backend = s.backend;
      e.result_id = r.id;
      e.passport = PassportUsed(result);
      e.parameters = result.gyros.front().parameters;
      e.drift = result.gyros.front().drift_deg_h;
      e.consistent = result.consistent;
      h.entries.push_back(std::move(e));
    }
  }
  if (h.entries.empty())
    ThrowBadField("history.gyro",
                  path + ": no calibration result for gyro '" + gyro + "' (" +
                      (calibrated.empty() ? std::string("the archive holds none")
                                          : "gyros with results: " + calibrated) +
                      ")",
                  {"gyro", gyro, calibrated, "", {}});
  h.trend = TrendTest(h.entries);
  h.repeatability = RepeatabilityOf(h.entries);
  return h;
}

nlohmann::ordered_json HistoryJson(const GyroHistory& h, const std::string& gyro) {
  nlohmann::ordered_json out;
  out["format"] = "dtg-gyro-history/1";
  out["gyro"] = gyro;
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const HistoryEntry& e : h.entries) {
    nlohmann::ordered_json params = nlohmann::ordered_json::object();
    for (const ParameterEstimates::ConstEntry& p : e.parameters.Entries()) {
      params[p.info.name] = ValueSigmaJson(p.estimate, p.info.unit);
      if (!p.estimate.fitted) params[p.info.name]["fitted"] = false;
    }
    results.push_back(
        {{"result", e.result_id},
         {"created_utc", e.created_utc},
         {"session", e.session},
         {"method", e.method},
         {"plan", e.plan},
         {"stand", e.stand},
         {"backend", e.backend},
         {"passport", e.passport},
         {"consistent", e.consistent ? nlohmann::ordered_json(*e.consistent) : nullptr},
         {"parameters", params},
         {"drift", DriftJson(e.drift)}});
  }
  out["results"] = results;
  nlohmann::ordered_json trend = nlohmann::ordered_json::array();
  for (const TrendFlag& f : h.trend)
    trend.push_back({{"parameter", f.parameter},
                     {"from_result", f.from_result},
                     {"to_result", f.to_result},
                     {"change", f.change},
                     {"limit", f.limit}});
  out["trend"] = trend;
  nlohmann::ordered_json by_start = nlohmann::ordered_json::object();
  for (const auto& [start, lines] : h.repeatability.by_start) by_start[start] = SpreadJson(lines);
  out["repeatability"] = {{"turn_on", SpreadJson(h.repeatability.turn_on)},
                          {"by_start", by_start},
                          {"parameters", SpreadJson(h.repeatability.parameters)}};
  return out;
}

}  // namespace dtg::report

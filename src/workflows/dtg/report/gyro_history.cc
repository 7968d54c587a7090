#include "dtg/report/gyro_history.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/parameters.h"
#include "dtg/report/passport_used.h"

namespace dtg::report {

namespace {

std::optional<double> Field(const nlohmann::json& params, const char* name, const char* key) {
  if (!params.contains(name) || !params[name].is_object()) return std::nullopt;
  const nlohmann::json& e = params[name];
  if (!e.contains(key) || !e[key].is_number()) return std::nullopt;
  return e[key].get<double>();
}

// A parameter held at its value (wh without --fit-wh) is no measurement of the gyro.
bool Fitted(const nlohmann::json& params, const char* name) {
  return !(params.contains(name) && params[name].is_object() &&
           params[name].value("fitted", true) == false);
}

// Each start's w0x, w0y as value, sigma, unit.
nlohmann::ordered_json DriftJson(const nlohmann::json& drift) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  if (!drift.is_object()) return out;
  for (const auto& [start, terms] : drift.items())
    for (const ParameterInfo& p : kStartDriftTable) {
      const auto v = Field(terms, p.name, "value");
      const auto u = Field(terms, p.name, "sigma");
      if (v)
        out[start][p.name] = {
            {"value", *v}, {"sigma", u ? nlohmann::ordered_json(*u) : nullptr}, {"unit", p.unit}};
    }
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
    if (!e.drift.is_object()) continue;
    for (const auto& [start, terms] : e.drift.items()) {
      auto it = std::find_if(starts.begin(), starts.end(),
                             // Not [&]: C++17 lambdas cannot capture a structured binding
                             // (clang refuses it).
                             [&name = start](const auto& s) { return s.first == name; });
      if (it == starts.end()) it = starts.insert(starts.end(), {start, {}});
      for (const ParameterInfo& p : kStartDriftTable)
        if (const auto v = Field(terms, p.name, "value")) {
          all[p.index].push_back(*v);
          it->second[p.index].push_back(*v);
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
      if (const auto x = Field(e.parameters, p.name, "value"); x && Fitted(e.parameters, p.name))
        v.push_back(*x);
    if (!v.empty()) r.parameters.push_back(Spread(p.name, p.unit, v));
  }
  return r;
}

std::vector<TrendFlag> TrendTest(const std::vector<HistoryEntry>& entries) {
  std::vector<TrendFlag> flags;
  for (std::size_t i = 1; i < entries.size(); ++i)
    for (const ParameterInfo& p : kGyroParameterTable) {
      const auto x1 = Field(entries[i - 1].parameters, p.name, "value");
      const auto x2 = Field(entries[i].parameters, p.name, "value");
      const auto u1 = Field(entries[i - 1].parameters, p.name, "sigma");
      const auto u2 = Field(entries[i].parameters, p.name, "sigma");
      if (!x1 || !x2 || !u1 || !u2) continue;
      const double limit = 2.0 * std::sqrt(*u1 * *u1 + *u2 * *u2);
      if (std::abs(*x2 - *x1) > limit)
        flags.push_back({p.name, entries[i - 1].result_id, entries[i].result_id, *x2 - *x1, limit});
    }
  return flags;
}

GyroHistory ReadGyroHistory(const std::string& path, const std::string& gyro) {
  hw::Archive archive(path, hw::OpenMode::kReadOnly);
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
      const nlohmann::json j = nlohmann::json::parse(r.json, nullptr, false);
      if (j.is_discarded() || !j.contains("gyros") || !j["gyros"].is_array() || j["gyros"].empty())
        ThrowBadInput("history.result",
                      path + ": result " + std::to_string(r.id) + " is not dtg-calibration/1 JSON");
      HistoryEntry e;
      e.created_utc = r.created_utc;
      e.session = s.name;
      e.method = r.method;
      e.result_id = r.id;
      e.passport = PassportUsed(j);
      e.parameters = j["gyros"][0].value("parameters", nlohmann::json::object());
      e.drift = j["gyros"][0].value("drift", nlohmann::json::object());
      if (j.contains("fit") && j["fit"].contains("consistent") &&
          j["fit"]["consistent"].is_boolean())
        e.consistent = j["fit"]["consistent"].get<bool>();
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
    for (const ParameterInfo& p : kGyroParameterTable) {
      const auto v = Field(e.parameters, p.name, "value");
      const auto u = Field(e.parameters, p.name, "sigma");
      if (!v) continue;
      params[p.name] = {
          {"value", *v}, {"sigma", u ? nlohmann::ordered_json(*u) : nullptr}, {"unit", p.unit}};
      if (!Fitted(e.parameters, p.name)) params[p.name]["fitted"] = false;
    }
    results.push_back(
        {{"result", e.result_id},
         {"created_utc", e.created_utc},
         {"session", e.session},
         {"method", e.method},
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

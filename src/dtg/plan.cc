#include "dtg/plan.h"

#include <yaml-cpp/yaml.h>
#include <algorithm>

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/input_file.h"
#include "dtg/stand_geometry.h"
#include "dtg/text_number.h"
#include "dtg/yaml_util.h"

namespace dtg {

std::vector<StandStop> StandStopsOf(const TestPlan& plan) {
  std::vector<StandStop> stops;
  for (const PlannedStart& s : plan.starts)
    for (const PlannedPosition& p : s.positions)
      if (std::none_of(stops.begin(), stops.end(),
                       [&](const StandStop& x) { return x.label == p.label; }))
        stops.push_back({p.label, p.theta_deg, p.phi_deg});
  return stops;
}

int TestPlan::PositionCount() const {
  int n = 0;
  for (const PlannedStart& s : starts) n += static_cast<int>(s.positions.size());
  return n;
}

double TestPlan::MeasuringTime_s() const {
  double t = 0;
  for (const PlannedStart& s : starts)
    for (const PlannedPosition& p : s.positions) t += p.dwell_s + p.settle_s;
  return t;
}

namespace {

// Beside the limits of plan.h (kPlan*Range):
constexpr double kMaxSamplesPerPosition = 1e7;  // the simulator holds a position's samples
constexpr double kMaxVisits = 1e5;              // years of stand time

class PlanReader {
 public:
  explicit PlanReader(std::string source) : source_(std::move(source)) {}

  std::string At(const YAML::Node& n) const {
    return Where(source_, n.Mark().line + 1, n.Mark().column + 1);
  }

  void Keys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& what) {
    if (!map.IsMap()) ThrowBadInput("plan.schema", At(map) + ": " + what + " must be a mapping");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        ThrowBadInput("plan.key", At(kv.first) + ": unknown key '" + Excerpt(k) + "' in " + what +
                                      " (allowed: " + list + ")");
      }
    }
  }

  double Number(const YAML::Node& map, const char* key, double fallback, bool required = false) {
    const YAML::Node n = map[key];
    if (!n) {
      if (required) ThrowBadInput("plan.key", At(map) + ": '" + Excerpt(key) + "' is required");
      return fallback;
    }
    const std::optional<double> v = n.IsScalar() ? ParseFiniteDouble(n.Scalar()) : std::nullopt;
    if (!v) ThrowBadInput("plan.number", At(n) + ": " + key + " must be a finite number");
    return *v;
  }

  double Angle(const YAML::Node& map, const char* key, double fallback, bool required) {
    const double v = Number(map, key, fallback, required);
    if (!kPlanAngleRange_deg.Contains(v))
      ThrowBadInput("plan.range", At(map[key]) + ": " + key + " outside [-360, 360] deg");
    return v;
  }

  // A frame or platform angle: the Geneva drives stop every 45 deg only, so a plan with any other
  // angle is refused here, at its line, by every command that reads plans (the simulator too:
  // it would simulate a session no stand can run).
  double StandAngle(const YAML::Node& map, const char* key) {
    const double v = Angle(map, key, 0, true);
    if (!OnStandGrid(v))
      ThrowBadInput("plan.angle-off-grid", At(map[key]) + ": " + key + " = " + FormatDouble(v) +
                                               " deg is not a multiple of 45 deg: the stand's "
                                               "Geneva drive only stops every 45 deg");
    return v;
  }

  // A value in the closed `range` (unit for the message).
  double Bounded(const YAML::Node& map, const char* key, double fallback, const Range& range,
                 const char* unit) {
    const double v = Number(map, key, fallback);
    if (!range.Contains(v))
      ThrowBadInput("plan.range", At(map[key] ? map[key] : map) + ": " + key + " = " +
                                      FormatDouble(v) + " is outside [" + FormatDouble(range.lo) +
                                      ", " + FormatDouble(range.hi) + "] " + unit);
    return v;
  }
  double Dwell(const YAML::Node& map, double fallback) {
    return Bounded(map, "dwell_s", fallback, kPlanDwellRange_s, "s");
  }
  double Settle(const YAML::Node& map, double fallback) {
    return Bounded(map, "settle_s", fallback, kPlanSettleRange_s, "s");
  }

  std::string Text(const YAML::Node& map, const char* key) {
    const YAML::Node n = map[key];
    if (!n) ThrowBadInput("plan.key", At(map) + ": '" + Excerpt(key) + "' is required");
    if (!n.IsScalar() || n.Scalar().empty())
      ThrowBadInput("plan.schema", At(n) + ": " + key + " must be a non-empty text");
    return n.Scalar();
  }

  TestPlan Read(const YAML::Node& root) {
    Keys(root,
         {"format", "name", "sample_rate_hz", "dwell_s", "settle_s", "base_azimuths_deg", "repeats",
          "starts", "description", "order"},
         "the plan");
    if (!root["format"] || !root["format"].IsScalar() ||
        root["format"].Scalar() != "dtg-test-plan/1")
      ThrowBadInput("plan.format", At(root) + ": format must be dtg-test-plan/1");
    TestPlan plan;
    plan.name = root["name"] ? Text(root, "name") : "plan";
    if (const YAML::Node order = root["order"]) {
      const std::string v = order.IsScalar() ? order.Scalar() : "";
      if (v != "as-written" && v != "nearest")
        ThrowBadInput("plan.schema", At(order) + ": order must be 'as-written' or 'nearest'");
      plan.keep_order = v == "as-written";
    }
    plan.sample_rate_hz = Bounded(root, "sample_rate_hz", 100.0, kPlanSampleRateRange_hz, "Hz");
    const double dwell = Dwell(root, 60.0);
    const double settle = Settle(root, 30.0);
    const std::vector<double> azimuths = Azimuths(root);
    const int repeats = Repeats(root);

    const YAML::Node starts = root["starts"];
    if (!starts || !starts.IsSequence() || starts.size() == 0)
      ThrowBadInput("plan.schema", At(root) + ": 'starts' must be a non-empty list of starts");
    std::vector<WrittenStart> written;
    for (const YAML::Node& s : starts)
      written.push_back(Start(s, dwell, settle, plan.sample_rate_hz));
    CheckVisitCount(root, written, azimuths.size(), repeats);
    plan.starts = Expand(written, azimuths, repeats);
    return plan;
  }

 private:
  // A start as the file writes it, before the expansion over base azimuths and repeats; a start
  // with its own base azimuth runs there only, not at each of the plan's list.
  struct WrittenStart {
    PlannedStart start;
    std::optional<double> own_azimuth_deg;
  };

  std::vector<double> Azimuths(const YAML::Node& root) {
    const YAML::Node az = root["base_azimuths_deg"];
    if (!az) return {0.0};
    if (!az.IsSequence() || az.size() == 0)
      ThrowBadInput("plan.schema", At(az) + ": base_azimuths_deg must be a non-empty list");
    std::vector<double> azimuths;
    for (const YAML::Node& a : az) {
      const std::optional<double> v = a.IsScalar() ? ParseFiniteDouble(a.Scalar()) : std::nullopt;
      if (!v || !kPlanAngleRange_deg.Contains(*v))
        ThrowBadInput("plan.range", At(a) + ": base azimuth must be a number in [-360, 360] deg");
      azimuths.push_back(*v);
    }
    return azimuths;
  }

  // Beyond it a plan's rows outgrow what a session is sized for (hours of stand time per row).
  static constexpr int kMaxRepeats = 10000;
  int Repeats(const YAML::Node& root) {
    const double repeats_d = Number(root, "repeats", 1.0);
    if (repeats_d < 1 || repeats_d != std::floor(repeats_d) || repeats_d > kMaxRepeats)
      ThrowBadInput("plan.range", At(root["repeats"]) + ": repeats must be a whole number in [1, " +
                                      std::to_string(kMaxRepeats) + "]");
    return static_cast<int>(repeats_d);
  }

  WrittenStart Start(const YAML::Node& s, double dwell, double settle, double rate_hz) {
    Keys(s, {"id", "positions", "dwell_s", "settle_s", "base_azimuth_deg"}, "a start");
    WrittenStart w;
    PlannedStart& ps = w.start;
    ps.id = Text(s, "id");
    if (!ids_.insert(ps.id).second)
      ThrowBadInput("plan.duplicate",
                    At(s["id"]) + ": start id '" + Excerpt(ps.id) + "' used twice");
    if (s["base_azimuth_deg"]) w.own_azimuth_deg = Angle(s, "base_azimuth_deg", 0, true);
    const double s_dwell = Dwell(s, dwell);
    const double s_settle = Settle(s, settle);
    const YAML::Node positions = s["positions"];
    if (!positions || !positions.IsSequence() || positions.size() == 0)
      ThrowBadInput("plan.schema", At(s) + ": 'positions' must be a non-empty list");
    for (const YAML::Node& p : positions)
      ps.positions.push_back(Position(p, ps, s_dwell, s_settle, rate_hz));
    return w;
  }

  // A position of start `ps` (its positions so far), dwell and settle defaulting to the start's.
  PlannedPosition Position(const YAML::Node& p, const PlannedStart& ps, double dwell, double settle,
                           double rate_hz) {
    Keys(p, {"label", "theta_deg", "phi_deg", "dwell_s", "settle_s"}, "a position");
    PlannedPosition pp;
    pp.label = Text(p, "label");
    pp.theta_deg = StandAngle(p, "theta_deg");
    pp.phi_deg = StandAngle(p, "phi_deg");
    pp.dwell_s = Dwell(p, dwell);
    pp.settle_s = Settle(p, settle);
    const double samples = pp.dwell_s * rate_hz;
    if (samples < 1.0 || samples > kMaxSamplesPerPosition)
      ThrowBadInput("plan.range", At(p) + ": dwell_s x sample_rate_hz = " + FormatDouble(samples) +
                                      " samples at this position, outside [1, 1e7]");
    auto [it, inserted] = label_angles_.emplace(pp.label, std::make_pair(pp.theta_deg, pp.phi_deg));
    if (!inserted && it->second != std::make_pair(pp.theta_deg, pp.phi_deg))
      ThrowBadInput("plan.label-angles", At(p) + ": position '" + Excerpt(pp.label) +
                                             "' was given other angles before: one label "
                                             "is one stand position");
    if (!ps.positions.empty() && ps.positions.front().theta_deg != pp.theta_deg)
      ThrowBadInput("plan.safety",
                    At(p) + ": theta changes inside start '" + Excerpt(ps.id) +
                        "': the gyro must be switched off before the frame (xi) turns, so "
                        "positions with another theta belong to another start");
    return pp;
  }

  // Refused before expanding: positions x base azimuths x repeats beyond kMaxVisits.
  void CheckVisitCount(const YAML::Node& root, const std::vector<WrittenStart>& written,
                       std::size_t azimuth_count, int repeats) {
    double visits = 0;
    for (const WrittenStart& w : written)
      visits += static_cast<double>(w.start.positions.size()) *
                (w.own_azimuth_deg ? 1.0 : static_cast<double>(azimuth_count));
    visits *= repeats;
    if (visits > kMaxVisits)
      ThrowBadInput("plan.range", At(root) + ": the plan expands to " + FormatDouble(visits) +
                                      " position visits (positions x base azimuths x repeats), "
                                      "more than " +
                                      FormatDouble(kMaxVisits));
  }

  // Every repeat, at every base azimuth, every start; ids get _az<deg> and _r<n> when the plan
  // has several of either.
  static std::vector<PlannedStart> Expand(const std::vector<WrittenStart>& written,
                                          const std::vector<double>& azimuths, int repeats) {
    std::vector<PlannedStart> out;
    const bool many = azimuths.size() > 1 || repeats > 1;
    for (int r = 1; r <= repeats; ++r)
      for (std::size_t a = 0; a < azimuths.size(); ++a)
        for (const WrittenStart& w : written) {
          if (w.own_azimuth_deg && a > 0) continue;  // once per repeat, at its own azimuth
          const PlannedStart& s = w.start;
          PlannedStart e = s;
          e.base_azimuth_deg = w.own_azimuth_deg ? *w.own_azimuth_deg : azimuths[a];
          if (many) {
            e.id = s.id;
            if (azimuths.size() > 1 && !w.own_azimuth_deg)
              e.id += "_az" + FormatDouble(azimuths[a]);
            if (repeats > 1) e.id += "_r" + std::to_string(r);
          }
          out.push_back(e);
        }
    return out;
  }

  std::string source_;
  std::set<std::string> ids_;  // start ids so far
  // Label -> (theta, phi) of its first position so far: one label is one stand position.
  std::map<std::string, std::pair<double, double>> label_angles_;
};

}  // namespace

TestPlan ParseTestPlanYaml(const std::string& text, const std::string& source) {
  if (text.find('\0') != std::string::npos)
    ThrowBadInput("plan.binary", source + ": NUL byte: not a YAML text file");
  RefuseOtherKind("plan.format", source, text, {"dtg-test-plan/1"});
  const YAML::Node root = LoadConfigYaml(text, source, "plan");
  if (!root || root.IsNull()) ThrowBadInput("plan.empty", source + ": empty plan");
  try {
    return PlanReader(source).Read(root);
  } catch (const YAML::Exception& e) {
    ThrowBadInput("plan.schema", Where(source, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
}

TestPlan ReadTestPlanYaml(const std::string& path) {
  return ParseTestPlanYaml(ReadInputFile(path, kPlanInput), path);
}

StandVisit VisitOf(const PlannedStart& start, const PlannedPosition& position) {
  StandVisit v;
  v.start_id = start.id;
  v.label = position.label;
  v.theta_deg = position.theta_deg;
  v.phi_deg = position.phi_deg;
  v.base_azimuth_deg = start.base_azimuth_deg;
  v.dwell_s = position.dwell_s;
  v.settle_s = position.settle_s;
  return v;
}

std::vector<StandVisit> VisitsOf(const TestPlan& plan) {
  std::vector<StandVisit> out;
  for (const PlannedStart& s : plan.starts)
    for (const PlannedPosition& p : s.positions) out.push_back(VisitOf(s, p));
  return out;
}

}  // namespace dtg

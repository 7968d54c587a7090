#include "dtg/plan_optimize/plan_svg.h"

#include <fmt/format.h>

#include <map>

#include "dtg/stand_time.h"

namespace dtg::plan_opt {

namespace {

std::string Escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string PlanTimelineSvg(const TestPlan& plan, const StandTiming& timing) {
  using Kind = TimeSegment::Kind;
  const PositionCode home{};
  const double az0 = plan.starts.empty() ? 0.0 : plan.starts.front().base_azimuth_deg;
  const std::vector<ExecutionStep> steps = OrderPlan(plan, home, az0);
  std::vector<TimeSegment> segments;
  const StandTimeSplit t = StandTimeOfSteps(steps, home, az0, timing, &segments);
  std::map<std::string, int> lane;
  for (const ExecutionStep& s : steps) lane.emplace(s.start_id, static_cast<int>(lane.size()));
  const double total_s = std::max(1.0, t.Total_s());
  const double left = 90, width = 900, lane_h = 34, top = 40;
  const int lanes = static_cast<int>(lane.size());
  const double height = top + lanes * lane_h + 60;
  auto x = [&](double t_s) { return left + width * t_s / total_s; };
  const std::map<Kind, std::pair<const char*, const char*>> style = {
      {Kind::kOperator, {"#9467bd", "base turn"}},
      {Kind::kTravel, {"#7f7f7f", "travel"}},
      {Kind::kSpinUp, {"#ff7f0e", "spin-up"}},
      {Kind::kSettle, {"#f2d15c", "settle"}},
      {Kind::kDwell, {"#1f77b4", "dwell"}}};
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n",
      left + width + 20, height);
  svg += fmt::format(
      "<text x=\"{:.0f}\" y=\"18\" font-size=\"13\">{}: {:.0f} s = {:.2f} h (dwell {:.0f} s, "
      "settle {:.0f} s, spin-up {:.0f} s, travel {:.0f} s, operator {:.0f} s)</text>\n",
      left, Escaped(plan.name), t.Total_s(), t.Total_s() / 3600.0, t.dwell_s, t.settle_s,
      t.spin_up_s, t.travel_s, t.operator_s);
  for (const auto& [id, k] : lane) {
    const double y = top + k * lane_h;
    std::string az;
    for (const ExecutionStep& s : steps)
      if (s.start_id == id) az = fmt::format("{:g}", s.base_azimuth_deg);
    svg += fmt::format("<text x=\"4\" y=\"{:.1f}\">{} (az {})</text>\n", y + lane_h / 2 + 4,
                       Escaped(id), az);
  }
  for (const TimeSegment& s : segments) {
    const ExecutionStep& step = steps[s.step];
    const double y = top + lane.at(step.start_id) * lane_h + 6;
    svg += fmt::format(
        "<rect x=\"{:.2f}\" y=\"{:.1f}\" width=\"{:.2f}\" height=\"{:.1f}\" fill=\"{}\"><title>{} "
        "{} {:.0f} s</title></rect>\n",
        x(s.t0_s), y, std::max(0.5, x(s.t0_s + s.duration_s) - x(s.t0_s)), lane_h - 12,
        style.at(s.kind).first, Escaped(step.label), style.at(s.kind).second, s.duration_s);
    if (s.kind == Kind::kDwell)
      svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.1f}\" fill=\"white\">{}</text>\n",
                         x(s.t0_s) + 2, y + lane_h / 2 - 2, Escaped(step.label));
  }
  // Axis (hours) and legend.
  const double axis_y = top + lanes * lane_h + 6;
  svg += fmt::format(
      "<line x1=\"{:.0f}\" y1=\"{:.1f}\" x2=\"{:.0f}\" y2=\"{:.1f}\" stroke=\"black\"/>\n", left,
      axis_y, left + width, axis_y);
  for (int i = 0; i <= 4; ++i) {
    const double ts = total_s * i / 4;
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:.0f} s</text>\n",
                       x(ts), axis_y + 14, ts);
  }
  double lx = left;
  for (const auto& [kind, st] : style) {
    svg += fmt::format(
        "<rect x=\"{:.0f}\" y=\"{:.1f}\" width=\"12\" height=\"10\" fill=\"{}\"/><text "
        "x=\"{:.0f}\" "
        "y=\"{:.1f}\">{}</text>\n",
        lx, axis_y + 26, st.first, lx + 16, axis_y + 35, st.second);
    lx += 110;
  }
  return svg + "</svg>\n";
}

}  // namespace dtg::plan_opt

// dtgcal history A.db --gyro SN [--json OUT]: every calibration result of one gyro in the
// archive, oldest first, with the sigmas, so that a lab sees how its scale factors and drifts
// move from certification to certification; changes larger than twice the combined standard
// uncertainty of two consecutive results are flagged, and the turn-on to turn-on repeatability
// (mean and standard deviation over the starts, as the seed's Table 2) is given
// (dtg/report/gyro_history.h); --plot draws it (dtg/report/history_plot.h). The workflow is
// dtg_report's (dtg/report/history.h); this file fills the request and prints the table.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/parameters.h"
#include "dtg/report/history.h"
#include "hw_cli.h"

namespace dtg::cli {

namespace {

std::string SpreadCell(const report::SpreadLine& l) {
  return l.sd ? fmt::format("{:.4f} +- {:.2g} (n {})", l.mean, *l.sd, l.n)
              : fmt::format("{:.4f} (n {}: no spread)", l.mean, l.n);
}

// Turn-on to turn-on repeatability as the seed's Table 2 gives it: mean +- standard deviation
// over the starts (w0) and over the results (the gyro parameters).
std::string RepeatabilityText(const report::Repeatability& r) {
  std::string out = "turn-on to turn-on repeatability (mean +- standard deviation over starts):\n";
  for (const report::SpreadLine& l : r.turn_on)
    out += fmt::format("  {:<5} every start  {} {}\n", l.name, SpreadCell(l), l.unit);
  for (const auto& [start, lines] : r.by_start)
    for (const report::SpreadLine& l : lines)
      out += fmt::format("  {:<5} start {:<6} {} {}\n", l.name, start, SpreadCell(l), l.unit);
  out += "over the results (mean +- standard deviation):\n";
  for (const report::SpreadLine& l : r.parameters)
    out += fmt::format("  {:<5} {} {}\n", l.name, SpreadCell(l), l.unit);
  return out;
}

std::string Cell(const Estimate* e) {
  if (!e) return fmt::format(" {:>20}", "-");
  return e->sigma ? fmt::format(" {:>10.4f} +-{:<8.2g}", e->value, *e->sigma)
                  : fmt::format(" {:>10.4f} {:<9}", e->value, "");
}

int RunHistory(const report::HistoryRequest& r) {
  const report::HistoryOutcome outcome = report::History(r);
  const report::GyroHistory& h = outcome.history;
  std::string out =
      fmt::format("{:<7} {:<20} {:<32} {:<9}", "result", "result time (UTC)", "session", "method");
  for (const ParameterInfo& p : kGyroParameterTable)
    out += fmt::format(" {:>10} {:<9}", p.name, "+-sigma");
  out += fmt::format(" {:>12} {}\n", "consistent", "passport");
  for (const report::HistoryEntry& e : h.entries) {
    out +=
        fmt::format("{:<7} {:<20} {:<32} {:<9}", e.result_id, e.created_utc, e.session, e.method);
    for (const ParameterInfo& p : kGyroParameterTable) out += Cell(e.parameters.Find(p));
    // A result stored by --accept-inconsistent is not a calibration: flagged on every line.
    out += fmt::format(" {:>12} {}\n",
                       !e.consistent   ? "untested"
                       : *e.consistent ? "yes"
                                       : "NO",
                       e.passport);
  }
  out += "units: K* deg/h/mA, wg*/wkv* deg/h/g, wh deg/h/g^2; +- the standard uncertainty\n";
  if (h.entries.size() > 1) {
    if (h.trend.empty())
      out += "trend: no change between consecutive results exceeds 2 sqrt(u1^2 + u2^2)\n";
    for (const report::TrendFlag& f : h.trend)
      out += fmt::format(
          "trend: {} changed by {:+.4g} from result {} to {} (limit {:.2g}: "
          "2 sqrt(u1^2 + u2^2))\n",
          f.parameter, f.change, f.from_result, f.to_result, f.limit);
  }
  out += RepeatabilityText(h.repeatability);
  TextOut() << out;
  return 0;
}

}  // namespace

void RegisterHistory(CLI::App& app, Action* action);
const CommandRegistration kRegistration("history", &RegisterHistory);

void RegisterHistory(CLI::App& app, Action* action) {
  auto o = std::make_shared<report::HistoryRequest>();
  CLI::App* sub = app.add_subcommand(
      "history",
      "Every calibration result of one gyro in an archive, oldest first, value +- standard "
      "uncertainty (K* deg/h/mA, wg*/wkv* deg/h/g, wh deg/h/g^2), and the trend test: a change "
      "between consecutive results larger than 2 sqrt(u1^2 + u2^2) is flagged.");
  sub->add_option("archive", o->archive, "session archive: a SQLite file or a postgresql:// URI")
      ->required();
  sub->add_option("--gyro", o->gyro, "gyro serial, as 'dtgcal sessions' lists it")->required();
  sub->add_option("--json", o->json,
                  "also write the history as dtg-gyro-history/1 JSON (values, sigmas, trend "
                  "flags, turn-on repeatability) here");
  sub->add_option("--plot", o->plot,
                  "also draw the history here as SVG: every parameter and turn-on drift per "
                  "result with +-U bars (U = 2u)");
  sub->callback([o, action] { *action = [o] { return RunHistory(*o); }; });
}

}  // namespace dtg::cli

// dtgcal sessions A.db [--events]: the sessions workflow (dtg/app/session_list.h), printed.
#include <cstdio>
#include <memory>

#include "dtg/app/session_list.h"
#include "hw_cli.h"

namespace dtg::cli {

namespace {

int RunSessions(const app::SessionListRequest& r) {
  const std::vector<app::SessionListing> sessions = app::ListSessions(r);
  std::printf("%-32s %-12s %-10s %-12s %9s %9s %-20s %s\n", "session", "state", "positions", "gyro",
              "planned", "actual", "created", "backend");
  for (const app::SessionListing& l : sessions) {
    const hw::SessionRecord& s = l.session;
    const std::string counts =
        std::to_string(l.complete_positions) + "/" + std::to_string(l.planned_positions);
    std::printf("%-32s %-12s %-10s %-12s %9s %9s %-20s %s\n", s.name.c_str(), s.state.c_str(),
                counts.c_str(), s.gyro_serial.c_str(), FormatDuration(s.planned_duration_s).c_str(),
                FormatDuration(s.actual_duration_s).c_str(), s.created_utc.c_str(),
                s.backend.c_str());
    if (l.latest)
      std::printf("  %d calibration result(s), last %s (%s)%s\n", l.results,
                  l.latest->created_utc.c_str(), l.latest->method.c_str(),
                  l.latest_inconsistent ? ", INCONSISTENT (stored by --accept-inconsistent)" : "");
    // Where samples the server lacks are: a stand's buffer (its run lost the server).
    for (const hw::BufferState& b : l.buffers) {
      const std::string where = b.place.host + ":" + b.place.path;
      if (b.waiting)
        std::printf(
            "  buffered: %lld write(s) not on the server (%lld measurement(s), %lld sample(s), "
            "since %s) wait in %s; dtgcal run --resume %s --archive ARCHIVE on %s uploads them\n",
            static_cast<long long>(b.waiting->writes),
            static_cast<long long>(b.waiting->measurements),
            static_cast<long long>(b.waiting->samples), b.waiting->created_utc.c_str(),
            where.c_str(), s.name.c_str(), b.place.host.c_str());
      else
        std::printf(
            "  buffer: writes that did not reach the server may wait in %s (a resume on %s "
            "uploads them)\n",
            where.c_str(), b.place.host.c_str());
    }
    for (const hw::EventRecord& e : l.events)
      std::printf("  %s %-9s %s\n", e.time_utc.c_str(), e.kind.c_str(), e.message.c_str());
  }
  return 0;
}

}  // namespace

void RegisterSessions(CLI::App& app, Action* action);
const CommandRegistration kRegistration("sessions", &RegisterSessions);

void RegisterSessions(CLI::App& app, Action* action) {
  auto r = std::make_shared<app::SessionListRequest>();
  CLI::App* sub = app.add_subcommand(
      "sessions",
      "List the sessions of an archive: state, complete/planned positions, gyro, "
      "planned and actual device time, calibration results.");
  sub->add_option("archive", r->archive, "session archive: a SQLite file or a postgresql:// URI")
      ->required();
  sub->add_flag("--events", r->events, "also list every event (faults, retries, operator actions)");
  sub->callback([r, action] { *action = [r] { return RunSessions(*r); }; });
}

}  // namespace dtg::cli

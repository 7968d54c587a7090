// dtgcal sessions A.db
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "hw_cli.h"

namespace dtg::cli {

namespace {

int RunSessions(const std::string& path, bool events) {
  hw::Archive archive(path, hw::OpenMode::kReadOnly);
  const std::vector<hw::SessionRecord> sessions = archive.Sessions();
  std::printf("%-32s %-12s %-10s %-12s %9s %9s %-20s %s\n", "session", "state", "positions", "gyro",
              "planned", "actual", "created", "backend");
  for (const hw::SessionRecord& s : sessions) {
    int complete = 0;
    const std::vector<hw::PositionRecord> positions = archive.Positions(s.id);
    for (const hw::PositionRecord& p : positions)
      if (archive.CompleteMeasurementOf(p.id)) ++complete;
    const std::string counts = std::to_string(complete) + "/" + std::to_string(positions.size());
    std::printf("%-32s %-12s %-10s %-12s %9s %9s %-20s %s\n", s.name.c_str(), s.state.c_str(),
                counts.c_str(), s.gyro_serial.c_str(), FormatDuration(s.planned_duration_s).c_str(),
                FormatDuration(s.actual_duration_s).c_str(), s.created_utc.c_str(),
                s.backend.c_str());
    const std::vector<hw::ResultRecord> results = archive.Results(s.id);
    if (!results.empty()) {
      const nlohmann::json last = nlohmann::json::parse(results.back().json, nullptr, false);
      const bool flagged =
          last.is_object() && last.contains("fit") && last["fit"].contains("consistent") &&
          last["fit"]["consistent"].is_boolean() && !last["fit"]["consistent"].get<bool>();
      std::printf("  %zu calibration result(s), last %s (%s)%s\n", results.size(),
                  results.back().created_utc.c_str(), results.back().method.c_str(),
                  flagged ? ", INCONSISTENT (stored by --accept-inconsistent)" : "");
    }
    if (events)
      for (const hw::EventRecord& e : archive.Events(s.id))
        std::printf("  %s %-9s %s\n", e.time_utc.c_str(), e.kind.c_str(), e.message.c_str());
  }
  return 0;
}

}  // namespace

void RegisterSessions(CLI::App& app, Action* action);
const CommandRegistration kRegistration("sessions", &RegisterSessions);

void RegisterSessions(CLI::App& app, Action* action) {
  auto archive = std::make_shared<std::string>();
  auto events = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "sessions",
      "List the sessions of an archive: state, complete/planned positions, gyro, "
      "planned and actual device time, calibration results.");
  sub->add_option("archive", *archive, "session archive (SQLite)")->required();
  sub->add_flag("--events", *events, "also list every event (faults, retries, operator actions)");
  sub->callback([archive, events, action] {
    *action = [archive, events] { return RunSessions(*archive, *events); };
  });
}

}  // namespace dtg::cli

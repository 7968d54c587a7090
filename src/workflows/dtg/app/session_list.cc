#include "dtg/app/session_list.h"

#include <nlohmann/json.hpp>

#include "dtg/app/output_paths.h"

namespace dtg::app {

void SessionListRequest::Validate() const { RequireField("archive", !archive.empty()); }

std::vector<SessionListing> ListSessions(const SessionListRequest& r) {
  r.Validate();
  hw::Archive archive(r.archive, hw::OpenMode::kReadOnly);
  // One snapshot for every read: a session written meanwhile is seen whole or not at all.
  hw::ReadSnapshot snapshot(archive.db());
  std::vector<SessionListing> out;
  for (hw::SessionRecord& s : archive.Sessions()) {
    SessionListing l;
    const std::vector<hw::PositionRecord> positions = archive.Positions(s.id);
    l.planned_positions = static_cast<int>(positions.size());
    for (const hw::PositionRecord& p : positions)
      if (archive.CompleteMeasurementOf(p.id)) ++l.complete_positions;
    const std::vector<hw::ResultRecord> results = archive.Results(s.id);
    l.results = static_cast<int>(results.size());
    if (!results.empty()) {
      l.latest = results.back();
      const nlohmann::json last = nlohmann::json::parse(results.back().json, nullptr, false);
      l.latest_inconsistent =
          last.is_object() && last.contains("fit") && last["fit"].contains("consistent") &&
          last["fit"]["consistent"].is_boolean() && !last["fit"]["consistent"].get<bool>();
    }
    if (r.events) l.events = archive.Events(s.id);
    l.buffers = hw::SessionBufferStates(archive, s);
    l.session = std::move(s);
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace dtg::app

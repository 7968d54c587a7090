#include "dtg/app/session_samples.h"

#include <algorithm>

#include "dtg/app/session_export.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"

namespace dtg::app {

SessionSamples ReadSessionSamples(const std::string& archive_path, const std::string& name,
                                  const std::vector<std::string>& positions) {
  hw::Archive archive(archive_path, hw::OpenMode::kReadOnly);
  // One snapshot for every read: a session written meanwhile is seen whole or not at all.
  hw::ReadSnapshot snapshot(archive.db());
  const hw::SessionRecord session = RequireStoredSession(archive, archive_path, name);
  const std::vector<hw::PositionRecord> planned = archive.Positions(session.id);
  for (const std::string& label : positions)
    if (std::none_of(planned.begin(), planned.end(),
                     [&](const hw::PositionRecord& p) { return p.label == label; })) {
      std::string labels;
      for (const hw::PositionRecord& p : planned)
        if (labels.find(" " + p.label + ",") == std::string::npos) labels += " " + p.label + ",";
      if (!labels.empty()) labels.pop_back();
      ThrowBadInput("archive.no-position", archive_path + ": session '" + name +
                                               "' has no position '" + label +
                                               "' (positions:" + labels + ")");
    }
  SessionSamples out;
  out.source = archive_path + ":" + name;
  out.gyro_serial = session.gyro_serial;
  for (const hw::PositionRecord& p : planned) {
    if (!positions.empty() &&
        std::find(positions.begin(), positions.end(), p.label) == positions.end())
      continue;
    const std::optional<hw::MeasurementRecord> m = archive.CompleteMeasurementOf(p.id);
    if (!m) {
      out.missing.push_back(p.label);
      continue;
    }
    SampleBlock b;
    b.start = m->turn_on;
    b.position = p.label;
    const std::vector<hw::CurrentSample> samples = archive.Samples(m->id);
    b.t_s.reserve(samples.size());
    b.Jx_mA.reserve(samples.size());
    b.Jy_mA.reserve(samples.size());
    for (const hw::CurrentSample& s : samples) {
      b.t_s.push_back(s.t_s);
      b.Jx_mA.push_back(s.Jx_mA);
      b.Jy_mA.push_back(s.Jy_mA);
    }
    out.blocks.push_back(std::move(b));
  }
  if (out.blocks.empty())
    ThrowUnanswerable("export.empty",
                      "session '" + name + "' has no completely measured " +
                          (positions.empty() ? "position" : "position of those asked") + " yet");
  const std::vector<hw::ResultRecord> results = archive.Results(session.id);
  if (!results.empty()) out.result_json = results.back().json;
  return out;
}

}  // namespace dtg::app

#include "dtg/app/session_pick.h"

#include <optional>
#include <set>

#include "dtg/error.h"

namespace dtg::app {

namespace {

// The gyros that have sessions (or results), for the message that names none.
std::string Listed(const std::set<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + Excerpt(n);
  return list;
}

}  // namespace

std::string ResolveSessionName(hw::Archive& archive, const std::string& archive_path,
                               const std::string& name, const std::string& gyro,
                               const std::string& gyro_field) {
  if (name != kLatestSession) {
    const std::optional<hw::SessionRecord> named =
        gyro.empty() ? std::nullopt : archive.FindSession(name);
    if (named && named->gyro_serial != gyro)
      ThrowBadField("request." + gyro_field,
                    archive_path + ": session '" + Excerpt(name) + "' measured gyro '" +
                        Excerpt(named->gyro_serial) + "', not " + RequestField(gyro_field) + " '" +
                        Excerpt(gyro) + "'",
                    {gyro_field, gyro, named->gyro_serial, "", {}});
    return name;
  }
  std::optional<hw::SessionRecord> newest;
  std::set<std::string> gyros;
  for (hw::SessionRecord& s : archive.Sessions()) {
    gyros.insert(s.gyro_serial);
    if (!gyro.empty() && s.gyro_serial != gyro) continue;
    // created_utc is ISO 8601 UTC to the second: its text order is its time order.
    if (!newest || s.created_utc > newest->created_utc ||
        (s.created_utc == newest->created_utc && s.id > newest->id))
      newest = std::move(s);
  }
  if (newest) return newest->name;
  if (gyro.empty())
    ThrowBadInput("archive.no-session",
                  archive_path + ": no session for 'latest' (the archive has no sessions)");
  ThrowBadInput("archive.no-session",
                archive_path + ": no session of gyro '" + Excerpt(gyro) + "' for 'latest' (" +
                    (gyros.empty() ? std::string("the archive has no sessions")
                                   : "gyros with sessions: " + Listed(gyros)) +
                    ")");
}

std::string ResolveSessionName(const std::string& archive_path, const std::string& name,
                               const std::string& gyro) {
  if (name != kLatestSession && gyro.empty()) return name;
  hw::Archive archive(archive_path, hw::OpenMode::kReadOnly);
  return ResolveSessionName(archive, archive_path, name, gyro);
}

std::string SessionOfLatestResult(hw::Archive& archive, const std::string& archive_path,
                                  const std::string& gyro) {
  std::int64_t newest_result = 0;
  std::string session;
  std::set<std::string> calibrated;
  for (const hw::SessionRecord& s : archive.Sessions()) {
    const std::vector<hw::ResultRecord> results = archive.Results(s.id);
    if (results.empty()) continue;
    calibrated.insert(s.gyro_serial);
    if (s.gyro_serial == gyro && results.back().id > newest_result) {
      newest_result = results.back().id;
      session = s.name;
    }
  }
  if (!session.empty()) return session;
  ThrowBadField("history.gyro",
                archive_path + ": no calibration result for gyro '" + Excerpt(gyro) + "' (" +
                    (calibrated.empty() ? std::string("the archive holds none")
                                        : "gyros with results: " + Listed(calibrated)) +
                    ")",
                {"gyro", gyro, Listed(calibrated), "", {}});
}

void RefuseReservedSessionName(const std::string& field, const std::string& name) {
  if (name == kLatestSession)
    ThrowBadField("request." + field,
                  RequestField(field) + " '" + name +
                      "' is reserved: it names the archive's newest session where a session is "
                      "read; choose another name",
                  {field, name, "any name but 'latest'", "", {}});
}

}  // namespace dtg::app

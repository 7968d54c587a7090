// The site and stand facts stored with a session: written when the session is created
// (SiteJson into SessionRecord::site_json, the lock repeatability into backend_options_json) and
// read back for its export.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/export.h"
#include "dtg/site.h"

namespace dtg::app {

// docs/physics.md section 2: the stand locks each axis with "30 arcsec or better" repeatability.
constexpr double kStandLockRepeatability_arcsec = 30.0;

// The site as stored with a session and in a calibration result (docs/formats.md): latitude_deg,
// height_m, g_mps2, g_source, and the Earth-rate components it implies.
nlohmann::ordered_json SiteJson(const Site& site);

// The site a session was created with (its SiteJson in the archive).
// An unreadable stored value throws dtg::Error "archive.corrupt" (bad input), as below.
Site SessionSite(const hw::SessionRecord& session);
// The site stored with a stand: that of its latest session on a real backend in the archive (the
// simulator's sessions do not say where a stand is), or none.
std::optional<hw::SessionRecord> LatestSessionOfStand(hw::Archive& archive,
                                                      const std::string& stand_serial);
// The backend options stored with a session (a JSON object whose gyro_file, passport_file,
// faults, sim_model, seed and lock_repeatability_arcsec, where present, have their types).
nlohmann::json SessionBackendOptions(const hw::SessionRecord& session);
// The stand's locking repeatability recorded with a session (run --lock-repeatability-arcsec),
// else kStandLockRepeatability_arcsec for sessions recorded before it was.
double SessionLockRepeatability_arcsec(const hw::SessionRecord& session);
// The drift walk the simulated gyro of a sim session has (its description's
// drift_random_walk_deg_h_per_rth, deg/h per root hour): the estimators' row covariance for a
// sim session; 0 for a real stand (certify then estimates it from the session's rows; solve and
// passport estimate take it as given).
double SimulatedDriftWalk(const hw::SessionRecord& session);
// The export options of a session: its site and lock repeatability (override >= 0 wins).
hw::ExportOptions SessionExportOptions(const hw::SessionRecord& session, int batches,
                                       double lock_override_arcsec);

}  // namespace dtg::app

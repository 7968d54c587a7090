// Sessions named by what the lab knows instead of their names: `latest`, the archive's newest
// session (optionally of one gyro), and a gyro's latest calibration result. Every workflow that
// reads a stored session resolves its name here first, so that its messages, exports and
// fingerprints carry the session's own name.
#pragma once

#include <string>

#include "dtg/hw/archive/archive.h"

namespace dtg::app {

// The keyword, reserved: no new session may be named so.
inline constexpr const char* kLatestSession = "latest";

// `name`, or for `latest` the archive's newest session: the latest creation time, on a tie the
// later created (the larger id); only sessions of `gyro` when it is not empty. Throws dtg::Error
// (bad input, archive.no-session) when there is none (listing the gyros that have sessions), and
// (request.<gyro_field>, the request field that gave `gyro`) when a session named with a gyro
// measured another.
std::string ResolveSessionName(hw::Archive& archive, const std::string& archive_path,
                               const std::string& name, const std::string& gyro = "",
                               const std::string& gyro_field = "gyro");
// The same, opening the archive read-only only when `name` is `latest` or a gyro is given.
std::string ResolveSessionName(const std::string& archive_path, const std::string& name,
                               const std::string& gyro = "");

// The session that holds gyro `gyro`'s newest stored calibration result (results are
// append-only, so the newest is the one appended last). Throws dtg::Error (bad input,
// history.gyro, listing the gyros with results) when the gyro has none.
std::string SessionOfLatestResult(hw::Archive& archive, const std::string& archive_path,
                                  const std::string& gyro);

// Throws dtg::Error (bad input, request.<field>) when a new session would be named `latest`.
void RefuseReservedSessionName(const std::string& field, const std::string& name);

}  // namespace dtg::app

// Priors on the stand's angles given with a request (level_prior_arcsec,
// azimuth_prior_arcsec): an inclinometer's or an autocollimator's 1-sigma on alpha and beta
// (level) or gamma (azimuth) of every listed position, centred on the passport's angles (0 for a
// position it lacks). A passport sigma already present is kept: the passport's own calibration is
// the better prior.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/passport.h"
#include "dtg/request_checks.h"

namespace dtg {

// The prior's 1-sigma as given by a user: (0, 36000] arcsec (10 degrees: beyond that the
// small-angle model of the stand's errors no longer holds, physics.md section 12).
inline constexpr Range kAnglePriorRange_arcsec{0.0, 36000.0, true, false};
// `arcsec` checked against it; `field` names the request field for the message (request.prior,
// bad input).
double CheckedPriorArcsec(double arcsec, const std::string& field);

StandPassport WithAnglePriors(const StandPassport& passport, const std::vector<std::string>& labels,
                              std::optional<double> level_sigma_rad,
                              std::optional<double> azimuth_sigma_rad);

}  // namespace dtg

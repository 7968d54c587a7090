// The range of the relative singular values that mark a direction unobservable or weakly
// determined (sigma_i / sigma_max of the column-scaled Jacobian): bounded by the joint fit's
// options and by the Jacobian analysis' own, written once here.
#pragma once

#include "dtg/request_checks.h"

namespace dtg {

inline constexpr Range kThresholdRange{0.0, 1.0, true, true};  // relative singular value

}  // namespace dtg

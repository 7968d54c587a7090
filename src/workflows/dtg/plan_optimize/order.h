// Order against drift (issue 15, item 3), a post-pass of plan search: inside each start, the
// order of the visits is chosen to minimise the drift score of drift.h (the worst scaled bias of
// a linear drift of w0; the random walk's worst scaled sigma breaks ties), among the orders
// that keep the design within the stand-time budget and its criterion within 0.1 % of the
// search's (the criterion depends on the order only through the walk term of the row
// variances). Every permutation is tried for a start of up to 7 visits, pairwise swaps until
// none helps beyond that. Starts are improved one after the other until a pass changes nothing.
#pragma once

#include "dtg/plan_optimize/drift.h"
#include "dtg/plan_optimize/search.h"

namespace dtg::plan_opt {

// Drift score of `d` as it stands (no refill).
DriftScore DesignDrift(const Problem& p, const Design& d);

// Reorders the visits of `d`'s starts; returns the drift score of the result.
DriftScore OrderAgainstDrift(const Problem& p, Design& d);

}  // namespace dtg::plan_opt

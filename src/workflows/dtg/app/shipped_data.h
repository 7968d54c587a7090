// Where dtgcal finds the data it ships (data/plans/, data/gyros/): one lookup for every command.
#pragma once

#include <string>

namespace dtg::app {

// The shipped file `relative` to the data directory (e.g. "plans/eight-position.yaml",
// "gyros/table2.yaml"), looked up in order in:
//   1. $DTGCAL_DATA_DIR, when set;
//   2. the installed data directory (${CMAKE_INSTALL_PREFIX}/share/dtgcal/data), when it exists;
//   3. share/dtgcal/data beside the executable's bin/ (PREFIX/bin/dtgcal ->
//      PREFIX/share/dtgcal/data): an installed tree that was moved, e.g. the .deb (prefix /usr)
//      of a build configured for /usr/local, or one unpacked with dpkg -x;
//   4. the source tree, when run from the build tree: data/ beside the executable's directory
//      (build/dtgcal -> build/../data), then beside the executable and two levels up
//      (build/tests/X -> build/tests/../../data).
// Returns "" when not found; callers then use their embedded copy (the eight-position plan, the
// Table 2 gyro) where they have one.
std::string FindShippedData(const std::string& relative);

}  // namespace dtg::app

// The software version recorded with every session: "dtgcal X.Y.Z", from the CMake project
// version (the one place it is written).
#pragma once

namespace dtg::app {

extern const char* const kSoftwareVersion;

}  // namespace dtg::app

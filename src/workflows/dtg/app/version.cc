#include "dtg/app/version.h"

namespace dtg::app {

const char* const kSoftwareVersion = "dtgcal " DTG_VERSION;  // src/CMakeLists.txt

}  // namespace dtg::app

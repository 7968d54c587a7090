#include "dtg/hw/hw_error.h"

namespace dtg::hw {

void ThrowHardware(const std::string& id, const std::string& message) {
  throw dtg::Error(dtg::ErrorKind::kHardware, id, message);
}

bool IsLinkError(const dtg::Error& e) {
  return e.kind() == dtg::ErrorKind::kHardware && e.id().rfind("link.", 0) == 0;
}

}  // namespace dtg::hw

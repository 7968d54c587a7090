// Hardware and link failures (docs/formats.md: exit 4). The id is stable and greppable, e.g.
// "hw.position-code", "hw.link-lost"; library code throws, the CLI maps the kind to the exit
// status.
#pragma once

#include <string>

#include "dtg/error.h"

namespace dtg::hw {

[[noreturn]] void ThrowHardware(const std::string& id, const std::string& message);

// True for the errors a reconnection may cure (the link went away, a reply was garbled), as
// opposed to the device reporting a fault of the stand or the gyro.
bool IsLinkError(const dtg::Error& e);

}  // namespace dtg::hw

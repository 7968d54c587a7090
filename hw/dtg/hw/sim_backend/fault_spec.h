// Faults to inject into the simulator and the emulator (the request field `faults`, issue 5).
//
// SPEC is a comma-separated list of items KIND[:KEY=VALUE]...:
//   link-drop:after=N:for=S   after N requests the emulator drops the link for S wall seconds
//                             (TCP: closes the connection and refuses new ones; pty: goes silent)
//   garble:p=P[:seed=N]       each reply of the emulator is garbled with probability P
//   wrong-code:move=K         after the K-th move (1-based) the microswitches report the
//                             neighbouring platform code
//   stuck:move=K              the K-th move's motor stalls (the device reports it after 5 s)
//   rotor-stop:at=T           at device time T s the rotor hits its stop (gyro lost)
// The spec is the request field `faults` (dtg/error.h); errors name it.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "dtg/request_checks.h"

namespace dtg::hw {

// A count or a time of a fault (requests, moves, s): [0, inf).
inline constexpr Range kFaultNumberRange{0.0, std::numeric_limits<double>::infinity(), false, true};
// garble's p, a probability: [0, 1].
inline constexpr Range kGarbleProbabilityRange{0.0, 1.0};

struct FaultSpec {
  std::optional<long> link_drop_after_requests;
  double link_drop_for_s = 0.0;
  double garble_probability = 0.0;
  std::uint64_t garble_seed = 1;
  std::optional<int> wrong_code_move;
  std::optional<int> stuck_move;
  std::optional<double> rotor_stop_at_s;
  // Throws dtg::Error (bad input, faults.bad-number, naming `faults`) for a number outside its
  // range; ParseFaultSpec and the SimRig call it.
  void Validate() const;
};

// Throws dtg::Error (bad input, faults.*, naming the request field `faults`) on unknown kinds or
// keys and bad numbers.
FaultSpec ParseFaultSpec(const std::string& text);

}  // namespace dtg::hw

// Faults to inject into the simulator and the emulator (`--faults SPEC`, issue 5).
//
// SPEC is a comma-separated list of items KIND[:KEY=VALUE]...:
//   link-drop:after=N:for=S   after N requests the emulator drops the link for S wall seconds
//                             (TCP: closes the connection and refuses new ones; pty: goes silent)
//   garble:p=P[:seed=N]       each reply of the emulator is garbled with probability P
//   wrong-code:move=K         after the K-th move (1-based) the microswitches report the
//                             neighbouring platform code
//   stuck:move=K              the K-th move's motor stalls (the device reports it after 5 s)
//   rotor-stop:at=T           at device time T s the rotor hits its stop (gyro lost)
// Throws dtg::Error (bad input) on unknown kinds or keys and bad numbers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace dtg::hw {

struct FaultSpec {
  std::optional<long> link_drop_after_requests;
  double link_drop_for_s = 0.0;
  double garble_probability = 0.0;
  std::uint64_t garble_seed = 1;
  std::optional<int> wrong_code_move;
  std::optional<int> stuck_move;
  std::optional<double> rotor_stop_at_s;
};

FaultSpec ParseFaultSpec(const std::string& text);

}  // namespace dtg::hw

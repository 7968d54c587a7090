// `dtgcal emulator`: serves the stand protocol (docs/protocol.md) of a simulated stand and gyro
// over TCP on the loopback interface or over a pseudo-terminal, one client at a time, with the
// link faults of the fault spec (drop for N s, garbled replies). The device keeps its state
// across client connections, as real hardware would when the host program dies.
#pragma once

#include <memory>
#include <random>
#include <string>

#include "dtg/hw/protocol/device_firmware.h"
#include "dtg/hw/sim_backend/fault_spec.h"
#include "dtg/hw/sim_backend/sim_rig.h"

namespace dtg::hw::protocol {

class EmulatorServer {
 public:
  // `base_command` as in DeviceFirmware (false: a real stand's base, turned by hand).
  EmulatorServer(std::unique_ptr<SimRig> rig, FaultSpec faults, bool base_command = true);
  ~EmulatorServer();

  // Binds "HOST:PORT" (HOST must be a loopback address; port 0 picks a free one) and returns the
  // address actually bound, "127.0.0.1:41234". Throws dtg::Error (bad input / hardware).
  std::string ListenTcp(const std::string& address);
  // Opens a pseudo-terminal and returns the path of its slave side ("/dev/pts/5").
  std::string OpenPty();
  // Serves until the process is stopped.
  void Serve();

 private:
  std::string Reply(const std::string& line);  // firmware + garbling
  bool DropNow();                              // true when this request starts a link drop
  void ServeTcp();
  void ServePty();

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<SimRig> rig_;
  DeviceFirmware firmware_;
  FaultSpec faults_;
  std::mt19937_64 garble_rng_;
  long requests_ = 0;
  bool dropped_ = false;
};

}  // namespace dtg::hw::protocol

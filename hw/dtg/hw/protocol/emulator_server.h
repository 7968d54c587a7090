// The emulator: serves the stand protocol (docs/protocol.md) of a simulated stand and gyro
// over TCP on the loopback interface or over a pseudo-terminal, with the link faults of the fault
// spec (drop for N s, garbled replies). The device keeps its state across client connections, as
// real hardware would when the host program dies.
//
// Hardening (issue 14): one client drives the stand at a time; a second TCP client gets the busy
// reply (codec.h kBusyPayload) and is closed instead of waiting unseen in a backlog of 1; a
// client that sends nothing and reads nothing for the idle timeout is dropped, so a dead or idle
// host cannot block the stand; a command line longer than kMaxCommandLine is answered with -223
// and discarded (line_assembler.h), so memory stays bounded whatever a client sends.
// Issue 29: a client that connects after the previous one hung up is not a second client: it
// waits until that session's last replies are written and is served then, never told busy.
#pragma once

#include <memory>
#include <random>
#include <string>

#include "dtg/hw/protocol/device_firmware.h"
#include "dtg/hw/protocol/protocol_device.h"
#include "dtg/hw/sim_backend/fault_spec.h"
#include "dtg/hw/sim_backend/sim_rig.h"
#include "dtg/request_checks.h"

namespace dtg::hw::protocol {

class EmulatorServer {
 public:
  // `base_command` as in DeviceFirmware (false: a real stand's base, turned by hand).
  // `idle_timeout_s` (TCP only; 0: never): below the host's default link timeout of 30 s, so a
  // host that reconnects after a half-open connection still gets in.
  EmulatorServer(std::unique_ptr<SimRig> rig, FaultSpec faults, bool base_command = true,
                 double idle_timeout_s = kDefaultIdleTimeout_s);
  // Serves another device (the reference firmware on a simulated chip, hw/hil), with the link
  // faults of `faults` (the device's own are the device's).
  EmulatorServer(std::unique_ptr<ProtocolDevice> device, FaultSpec faults,
                 double idle_timeout_s = kDefaultIdleTimeout_s);
  static constexpr double kDefaultIdleTimeout_s = 20.0;
  // The idle timeout's range, s: [0, 1 day] (0: never).
  static constexpr Range kIdleTimeoutRange_s{0.0, 86400.0};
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

  struct Client;
  void AcceptNext();
  void Activate(const std::shared_ptr<Client>& client);  // the client that drives the stand now
  void Refuse(std::shared_ptr<Client> client);
  void ArmIdle(const std::shared_ptr<Client>& client);
  void ReadMore(const std::shared_ptr<Client>& client);
  void Process(const std::shared_ptr<Client>& client);
  void Close(const std::shared_ptr<Client>& client);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<SimRig> rig_;  // the sim backend behind DeviceFirmware; null for another device
  std::unique_ptr<ProtocolDevice> device_;
  FaultSpec faults_;
  std::mt19937_64 garble_rng_;
  double idle_timeout_s_;
  long requests_ = 0;
  bool dropped_ = false;
};

}  // namespace dtg::hw::protocol

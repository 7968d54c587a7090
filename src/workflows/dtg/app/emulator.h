// The `emulator` workflow: a simulated stand and gyro (the sim backend, backend.h) served over the
// stand protocol (docs/protocol.md) on a loopback TCP port or a pseudo-terminal. The CLI fills an
// EmulatorRequest from its options, opens the emulator, prints where it listens and serves.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "dtg/app/site_spec.h"
#include "dtg/hw/protocol/emulator_server.h"

namespace dtg::app {

// Request fields (dtg/error.h): address, pty, firmware, gyro, stand_passport, plan, time_scale,
// faults, sim_model, manual_base, sample_rate_hz, idle_timeout_s, seed and the site's (lat_deg,
// height_m, site).
struct EmulatorRequest {
  std::string address;  // listen on this loopback HOST:PORT (port 0 picks a free port)
  bool pty = false;     // instead: serve on a new pseudo-terminal
  // The reference firmware's ELF (hw/firmware/avr): it is the device, on a simulated ATmega2560
  // wired to the physics model (hw/hil, simavr); empty: the reference device of
  // device_firmware.cc. With it the stand's base is turned by hand (-113), the sample rate is the
  // firmware's, and only the link faults (link-drop, garble) apply.
  std::string firmware;
  std::string gyro;  // gyro description YAML; empty: the shipped Table 2 gyro
  // Orientation errors of the simulated stand (passport JSON or kinematic stand truth .yaml);
  // its labels are `plan`'s.
  std::string stand_passport;
  std::string plan;                   // maps the passport's labels to position codes; empty: none
  std::string time_scale = "max";     // simulated seconds per wall second, or max
  std::string faults;                 // hw::ParseFaultSpec
  std::string sim_model = "physics";  // physics | first-order
  bool manual_base = false;           // as a real stand: no STAND:BASE, the operator turns it
  double sample_rate_hz = 100.0;      // hw::kSampleRateRange_hz
  // TCP: drop a silent client after this long (hw::protocol::EmulatorServer::kIdleTimeoutRange_s;
  // 0: never).
  double idle_timeout_s = hw::protocol::EmulatorServer::kDefaultIdleTimeout_s;
  long seed = 1;  // of every random draw
  SiteSpec site;  // neither lat_deg nor site: kDefaultLatitude, height 0
  // Throws dtg::Error (bad input, request.<field>; `sim.model`, faults.* as the sim backend
  // checks them): exactly one of address and pty, the site, the ranges, what a firmware allows.
  // OpenEmulator calls it.
  void Validate() const;
};

struct OpenedEmulator {
  std::string address;  // bound: "127.0.0.1:41234", or the pseudo-terminal's "/dev/pts/5"
  std::unique_ptr<hw::protocol::EmulatorServer> server;  // Serve() serves until the process ends
};

// Builds the simulated stand and binds its address. `note` receives what the simulated device
// tells its operator (a message with request-field tokens, dtg/error.h); empty: nobody. Throws
// dtg::Error: bad input (the request, the files), hardware (the address cannot be bound).
OpenedEmulator OpenEmulator(const EmulatorRequest& request,
                            std::function<void(const std::string&)> note = {});

}  // namespace dtg::app

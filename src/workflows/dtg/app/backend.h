// A backend spec as the request field `backend` names it (sim | serial:DEV | tcp:HOST:PORT),
// parsed and turned into a rig (dtg/hw/rig.h): the in-process simulator or the stand protocol
// over a link.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "dtg/hw/rig.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/plan.h"
#include "dtg/request_checks.h"
#include "dtg/site.h"

namespace dtg::app {

struct BackendSpec {
  enum class Kind { kSim, kSerial, kTcp };
  Kind kind = Kind::kSim;
  std::string serial_device;       // kSerial: e.g. /dev/ttyUSB0
  std::string tcp_host, tcp_port;  // kTcp: HOST and PORT of tcp:HOST:PORT (the last ':' splits)
  // Throws dtg::Error (bad input, request.backend): a serial device, or a TCP host and port, as
  // the kind needs. ParseBackendSpec calls it.
  void Validate() const;
};

// Throws dtg::Error (bad input, request.backend, naming the field) for anything but "sim",
// "serial:DEV" with a non-empty DEV, or "tcp:HOST:PORT" with a non-empty HOST and PORT.
BackendSpec ParseBackendSpec(const std::string& spec);

// The how-manieth run of a session: [0, 1e9].
inline constexpr Range kRunNumberRange{0.0, 1e9};

// What the rig is built with besides the spec. Request fields (dtg/error.h): gyro,
// stand_passport, seed, sim_model, time_scale, faults, reply_timeout_s, link_timeout_s.
struct BackendOptions {
  // sim
  std::string gyro_file;      // gyro description YAML; empty: the built-in Table 2 gyro
  std::string passport_file;  // the simulated stand's orientation errors; empty: ideal stand
  std::uint64_t seed = 1;     // the session's seed
  // The how-manieth run of the session (0: the first); a resumed run is a new stretch of time,
  // so its draws come from seed + 1000003 * run_number and do not replay the first run's noise.
  int run_number = 0;
  std::string sim_model = "physics";  // physics | first-order
  std::string time_scale = "max";     // simulated seconds per wall second, or max
  std::string faults;                 // hw::ParseFaultSpec
  // What the simulated device tells its operator (hw::SimRigOptions::note); empty: nobody.
  std::function<void(const std::string&)> note;
  // protocol
  double reply_timeout_s = 10.0;  // one reply
  double link_timeout_s = 30.0;   // how long to keep reconnecting
  // Throws dtg::Error (bad input): `sim.model`, request.time_scale, faults.* and
  // request.<timeout>, as the sim backend's and the protocol's options check them.
  void Validate() const;
};

// The sim backend's options from the backend options (run/certify, and the emulator's simulator).
hw::SimBackendOptions SimBackendOptionsOf(const BackendOptions& options, const Site& site);

// Builds the rig of `spec` (parsed by ParseBackendSpec). sim: the simulated stand at `site`,
// whose passport labels map to `plan`'s positions; protocol: connects (bounded by
// link_timeout_s). Throws dtg::Error for a bad spec, time scale or fault spec and for a backend
// that cannot be reached.
std::unique_ptr<hw::Rig> MakeRig(const std::string& spec, const BackendOptions& options,
                                 const TestPlan& plan, const Site& site);

// The simulator's gyro: `gyro_file`, else the shipped gyros/table2.yaml (FindShippedData), else ""
// (then the sim backend's built-in copy of the Table 2 gyro, dtg/hw/sim_backend/sim_backend.h).
std::string DefaultSimGyroFile(const std::string& gyro_file);

}  // namespace dtg::app

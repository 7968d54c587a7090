#include "dtg/app/backend.h"

#include "dtg/app/shipped_data.h"
#include "dtg/error.h"
#include "dtg/hw/protocol/protocol_rig.h"
#include "dtg/hw/sim_backend/sim_backend.h"

namespace dtg::app {

BackendSpec ParseBackendSpec(const std::string& spec) {
  BackendSpec b;
  if (spec == "sim") {
    b.kind = BackendSpec::Kind::kSim;
  } else if (spec.rfind("tcp:", 0) == 0) {
    const std::string rest = spec.substr(4);
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0)
      ThrowBadInput("cli.backend", "--backend tcp:HOST:PORT, not '" + spec + "'");
    b.kind = BackendSpec::Kind::kTcp;
    b.tcp_host = rest.substr(0, colon);
    b.tcp_port = rest.substr(colon + 1);
  } else if (spec.rfind("serial:", 0) == 0 && spec.size() > 7) {
    b.kind = BackendSpec::Kind::kSerial;
    b.serial_device = spec.substr(7);
  } else {
    ThrowBadInput("cli.backend",
                  "--backend must be sim, serial:DEV or tcp:HOST:PORT, not '" + spec + "'");
  }
  return b;
}

hw::SimBackendOptions SimBackendOptionsOf(const BackendOptions& o, const Site& site) {
  hw::SimBackendOptions s;
  s.gyro_file = o.gyro_file;
  s.passport_file = o.passport_file;
  s.seed = o.seed + 1000003ULL * static_cast<std::uint64_t>(o.run_number);
  s.site = site;
  s.model = o.sim_model;
  s.rig.time_scale = hw::ParseTimeScale(o.time_scale);
  s.rig.faults = hw::ParseFaultSpec(o.faults);
  return s;
}

std::unique_ptr<hw::Rig> MakeRig(const std::string& spec, const BackendOptions& o,
                                 const TestPlan& plan, const Site& site) {
  const BackendSpec b = ParseBackendSpec(spec);
  if (b.kind == BackendSpec::Kind::kSim) return hw::MakeSimRig(SimBackendOptionsOf(o, site), plan);
  hw::ProtocolRigOptions p;
  p.reply_timeout_s = o.reply_timeout_s;
  p.link_timeout_s = o.link_timeout_s;
  p.tcp_host = b.tcp_host;
  p.tcp_port = b.tcp_port;
  p.serial_device = b.serial_device;
  return hw::MakeProtocolRig(p);
}

std::string DefaultSimGyroFile(const std::string& gyro_file) {
  return gyro_file.empty() ? FindShippedData("gyros/table2.yaml") : gyro_file;
}

}  // namespace dtg::app

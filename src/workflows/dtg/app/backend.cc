#include "dtg/app/backend.h"

#include "dtg/app/shipped_data.h"
#include "dtg/error.h"
#include "dtg/hw/protocol/protocol_rig.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/request_checks.h"

namespace dtg::app {

namespace {

[[noreturn]] void BadBackend(const std::string& spec, const std::string& why) {
  ThrowBadField("request.backend", RequestField("backend") + " '" + spec + "'" + why,
                {"backend", spec, "sim, serial:DEV, tcp:HOST:PORT", "", {}});
}

}  // namespace

void BackendSpec::Validate() const {
  if (kind == Kind::kSerial && serial_device.empty())
    BadBackend("serial:", ": serial:DEV needs the device");
  if (kind == Kind::kTcp && (tcp_host.empty() || tcp_port.empty()))
    BadBackend("tcp:" + tcp_host + ":" + tcp_port, ": tcp:HOST:PORT needs a host and a port");
}

BackendSpec ParseBackendSpec(const std::string& spec) {
  BackendSpec b;
  if (spec == "sim") {
    b.kind = BackendSpec::Kind::kSim;
  } else if (spec.rfind("tcp:", 0) == 0) {
    const std::string rest = spec.substr(4);
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0)
      BadBackend(spec, ": tcp:HOST:PORT needs a host and a port");
    b.kind = BackendSpec::Kind::kTcp;
    b.tcp_host = rest.substr(0, colon);
    b.tcp_port = rest.substr(colon + 1);
  } else if (spec.rfind("serial:", 0) == 0 && spec.size() > 7) {
    b.kind = BackendSpec::Kind::kSerial;
    b.serial_device = spec.substr(7);
  } else {
    BadBackend(spec, " is not one of sim, serial:DEV, tcp:HOST:PORT");
  }
  b.Validate();
  return b;
}

void BackendOptions::Validate() const {
  // Through the options the libraries below check, so that each range is written once.
  hw::SimBackendOptions sim;
  sim.model = sim_model;
  sim.rig.time_scale = hw::ParseTimeScale(time_scale);
  sim.rig.faults = hw::ParseFaultSpec(faults);
  sim.Validate();
  CheckInRange("request.reply_timeout_s", "reply_timeout_s", reply_timeout_s, hw::kTimeoutRange_s,
               "s");
  CheckInRange("request.link_timeout_s", "link_timeout_s", link_timeout_s, hw::kTimeoutRange_s,
               "s");
  CheckInRange("request.run_number", "run_number", run_number, kRunNumberRange, "");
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
  s.rig.note = o.note;
  return s;
}

std::unique_ptr<hw::Rig> MakeRig(const std::string& spec, const BackendOptions& o,
                                 const TestPlan& plan, const Site& site) {
  const BackendSpec b = ParseBackendSpec(spec);
  o.Validate();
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

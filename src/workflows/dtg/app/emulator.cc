#include "dtg/app/emulator.h"

#include "dtg/app/backend.h"
#include "dtg/app/plan_source.h"
#include "dtg/app/session_run.h"
#include "dtg/error.h"
#include "dtg/hw/protocol/firmware_device.h"
#include "dtg/hw/sim_backend/fault_spec.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/plan.h"
#include "dtg/request_checks.h"

namespace dtg::app {

namespace {

BackendOptions SimOptionsOf(const EmulatorRequest& r) {
  BackendOptions b;
  b.gyro_file = DefaultSimGyroFile(r.gyro);
  b.passport_file = r.stand_passport;
  b.seed = static_cast<std::uint64_t>(r.seed);
  b.sim_model = r.sim_model;
  b.time_scale = r.time_scale;
  b.faults = r.faults;
  return b;
}

SiteSpec SiteOf(const EmulatorRequest& r) {
  SiteSpec site = r.site;
  if (site.latitude_text.empty() && site.site_file.empty()) site.latitude_text = kDefaultLatitude;
  return site;
}

}  // namespace

void EmulatorRequest::Validate() const {
  CheckExclusive("request.address", "address", !address.empty(), "pty", pty);
  if (address.empty() && !pty)
    ThrowBadField("request.address",
                  "the emulator serves on " + RequestField("address") + " (127.0.0.1:PORT) or " +
                      RequestField("pty", "true"),
                  {"address", "", "", "", {{"address", ""}, {"pty", "true"}}});
  site.Validate();
  SimOptionsOf(*this).Validate();
  CheckInRange("request.sample_rate_hz", "sample_rate_hz", sample_rate_hz, hw::kSampleRateRange_hz,
               "Hz");
  CheckInRange("request.idle_timeout_s", "idle_timeout_s", idle_timeout_s,
               hw::protocol::EmulatorServer::kIdleTimeoutRange_s, "s");
  if (firmware.empty()) return;
  // The simulated chip is wired to the dynamic model's stand; its own faults are the firmware's.
  CheckOneOf("request.sim_model", "sim_model", sim_model, {"physics"});
  const hw::FaultSpec f = hw::ParseFaultSpec(faults);
  if (f.wrong_code_move || f.stuck_move || f.rotor_stop_at_s)
    ThrowBadField("request.faults",
                  "with " + RequestField("firmware") +
                      " only the link faults apply (link-drop, "
                      "garble), not '" +
                      faults + "'",
                  {"faults", faults, "link-drop, garble", "", {}});
}

OpenedEmulator OpenEmulator(const EmulatorRequest& r,
                            std::function<void(const std::string&)> note) {
  r.Validate();
  BackendOptions b = SimOptionsOf(r);
  b.note = std::move(note);
  const hw::SimBackendOptions s = SimBackendOptionsOf(b, SiteOf(r).Resolve());
  // The plan only maps passport labels to position codes and sets the sample rate.
  TestPlan plan;
  if (!r.plan.empty()) {
    std::string source;
    plan = ParseTestPlanYaml(LoadPlanText(r.plan, &source), source);
  }
  plan.sample_rate_hz = r.sample_rate_hz;
  OpenedEmulator out;
  if (!r.firmware.empty()) {
    hw::protocol::FirmwareDeviceSpec chip;
    chip.elf = r.firmware;
    chip.physics = hw::PhysicsConfigOf(s, plan);
    chip.time_scale = s.rig.time_scale;
    out.server = std::make_unique<hw::protocol::EmulatorServer>(
        hw::protocol::MakeFirmwareDevice(chip), s.rig.faults, r.idle_timeout_s);
  } else {
    out.server = std::make_unique<hw::protocol::EmulatorServer>(
        hw::MakeSimRig(s, plan), s.rig.faults, !r.manual_base, r.idle_timeout_s);
  }
  out.address = r.pty ? out.server->OpenPty() : out.server->ListenTcp(r.address);
  return out;
}

}  // namespace dtg::app

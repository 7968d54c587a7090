// dtgcal emulator --tcp 127.0.0.1:PORT | --pty [--firmware FW.elf] [--gyro G.yaml]
//                 [--time-scale X] [--faults SPEC] [--idle-timeout-s S]: the emulator workflow
//                 (dtg/app/emulator.h); this file
// fills the request, prints where it listens and serves.
#include <cstdio>
#include <iostream>
#include <memory>

#include "dtg/app/emulator.h"
#include "field_flags.h"
#include "hw_cli.h"

namespace dtg::cli {

namespace {

struct EmulatorOptions {
  app::EmulatorRequest request;
  SiteOptions site;  // bound to request.site on run
};

int RunEmulator(EmulatorOptions o) {
  o.request.site = o.site;
  app::OpenedEmulator emulator = app::OpenEmulator(o.request, [](const std::string& note) {
    std::cerr << "dtgcal: note: " << SpellFields(note, [](const FieldRef& ref) {
      return FlagOf("emulator", ref);
    }) << "\n";
  });
  std::printf("listening on %s\n", emulator.address.c_str());
  std::fflush(stdout);
  emulator.server->Serve();
  return 0;
}

}  // namespace

void RegisterEmulator(CLI::App& app, Action* action);
const CommandRegistration kRegistration("emulator", &RegisterEmulator);

void RegisterEmulator(CLI::App& app, Action* action) {
  auto o = std::make_shared<EmulatorOptions>();
  app::EmulatorRequest& r = o->request;
  CLI::App* sub = app.add_subcommand(
      "emulator",
      "Serve the stand protocol (docs/protocol.md) of a simulated stand and gyro over TCP on the "
      "loopback interface or over a pseudo-terminal. First line on stdout: `listening on "
      "ADDRESS`; runs until killed.");
  sub->add_option("--tcp", r.address, "listen on 127.0.0.1:PORT (port 0 picks a free port)");
  sub->add_flag("--pty", r.pty, "serve on a new pseudo-terminal; ADDRESS is its /dev/pts path");
  sub->add_option("--firmware", r.firmware,
                  "the reference firmware's ELF (hw/firmware/avr) as the device, on a simulated "
                  "ATmega2560 wired to the physics model (docs/firmware.md)");
  sub->add_option("--gyro", r.gyro, "gyro description YAML; default: data/gyros/table2.yaml");
  sub->add_option("--stand-passport", r.stand_passport,
                  "orientation errors of the simulated stand: passport JSON or kinematic stand "
                  "truth .yaml (dtg-stand-kinematic/1); needs --plan for the labels");
  sub->add_option("--plan", r.plan, "plan whose labels the stand passport uses");
  sub->add_option("--time-scale", r.time_scale,
                  "simulated seconds per wall second, or max (time advances as the client asks)")
      ->default_val(r.time_scale);
  sub->add_option("--faults", r.faults,
                  "faults: link-drop:after=N:for=S, garble:p=P[:seed=N], wrong-code:move=K, "
                  "stuck:move=K, rotor-stop:at=T (comma-separated)");
  sub->add_option("--sim-model", r.sim_model, "physics (dynamic, default) or first-order")
      ->default_val(r.sim_model);
  sub->add_flag("--manual-base", r.manual_base,
                "behave as a real stand, whose base is turned by hand: STAND:BASE is an undefined "
                "header (-113), so the host asks the operator");
  sub->add_option("--sample-rate", r.sample_rate_hz, "torquer-current samples per second, Hz")
      ->default_val(r.sample_rate_hz);
  sub->add_option("--seed", r.seed, "seed of every random draw")->default_val(r.seed);
  sub->add_option("--idle-timeout-s", r.idle_timeout_s,
                  "TCP: drop a client that sends and reads nothing for this many seconds, so that "
                  "a dead or idle host cannot hold the stand (0: never), " +
                      hw::protocol::EmulatorServer::kIdleTimeoutRange_s.Text())
      ->default_val(r.idle_timeout_s);
  o->site.Register(sub);
  sub->callback([o, action] { *action = [o] { return RunEmulator(*o); }; });
}

}  // namespace dtg::cli

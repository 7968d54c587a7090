#include "hw_cli.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "terminal_prompt.h"
#include "dtg/error.h"
#include "dtg/hw/hw_error.h"
#include "dtg/hw/protocol/protocol_rig.h"
#include "dtg/hw/sequencer/session_setup.h"
#include "dtg/hw/sim_backend/sim_backend.h"

namespace dtg::cli {

extern const char* const kEmbeddedEightPositionPlan;

void RunOptions::Register(CLI::App* app, bool certify) {
  app->add_option("--plan", plan_file,
                  "test plan (dtg-test-plan/1 YAML); default: the shipped eight-position plan");
  app->add_option("--backend", backend,
                  "sim (in-process simulator), serial:DEV (e.g. serial:/dev/ttyUSB0) or "
                  "tcp:HOST:PORT (e.g. tcp:127.0.0.1:5025)")
      ->default_val("sim");
  app->add_option("--archive", archive, "session archive (SQLite), created when missing")
      ->default_val(kDefaultArchive);
  app->add_option("--session", session,
                  std::string("name of the new session; default: ") +
                      (certify ? "certify" : "PLAN-NAME") +
                      "-YYYYMMDDTHHMMSSZ, with -2, -3... appended when the archive has it");
  app->add_option("--resume", resume,
                  certify ? "resume this interrupted certify session instead of starting one"
                          : "resume this interrupted session (the plan and site come from the "
                            "archive)");
  app->add_option("--gyro", gyro_file,
                  "sim: gyro description YAML (keys: docs/formats.md, gyro description); default: "
                  "data/gyros/table2.yaml, the seed's Table 2 gyro");
  app->add_option("--stand-passport", passport_file,
                  "sim: orientation errors of the simulated stand (dtg-stand-passport/1 JSON)");
  app->add_option("--time-scale", time_scale,
                  "sim: simulated seconds per wall second, or max (as fast as possible)")
      ->default_val("max");
  app->add_option("--faults", faults,
                  "sim: faults to inject, e.g. stuck:move=3,wrong-code:move=2,rotor-stop:at=100 "
                  "(see docs/hardware.md)");
  app->add_option("--sim-model", sim_model,
                  "sim: physics (the dynamic model, default) or first-order (static model with a "
                  "first-order loop, faster)")
      ->default_val("physics");
  app->add_option("--operator", operator_name, "operator recorded with the session; default $USER");
  app->add_option("--seed", seed, "sim: seed of every random draw")->default_val(1);
  app->add_option("--reply-timeout", reply_timeout_s,
                  "protocol: seconds to wait for one reply before retrying")
      ->default_val(10.0);
  app->add_option("--link-timeout", link_timeout_s,
                  "protocol: seconds to keep reconnecting after the link is lost before "
                  "stopping (exit 4, session resumable)")
      ->default_val(30.0);
  app->add_option("--lock-repeatability-arcsec", lock_repeatability_arcsec,
                  "the stand's locking repeatability, arcsec, 1-sigma per angle per lock; recorded "
                  "with the session and added to the exported sigma_J (docs/hardware.md); "
                  "default: sim, the gyro description's value; a real stand, 30 (docs/physics.md)")
      ->check(CLI::Range(0.0, 3600.0));
  site.Register(app);
}

std::string FindShippedFile(const std::string& relative) {
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return "";
  std::string dir(exe, static_cast<std::size_t>(n));
  dir = dir.substr(0, dir.rfind('/'));
  for (const char* up : {"/../", "/", "/../../"}) {
    const std::string path = dir + up + relative;
    if (std::ifstream(path)) return path;
  }
  return "";
}

std::string LoadPlanText(const std::string& plan_file, std::string* source) {
  const std::string path =
      plan_file.empty() ? FindShippedFile("data/plans/eight-position.yaml") : plan_file;
  if (!path.empty()) {
    std::ifstream in(path);
    if (in) {
      std::stringstream text;
      text << in.rdbuf();
      *source = path;
      return text.str();
    }
  }
  if (!plan_file.empty()) ThrowBadInput("plan.open", plan_file + ": cannot open the plan file");
  *source = "embedded eight-position plan";
  return kEmbeddedEightPositionPlan;
}

std::string DefaultSimGyroFile(const std::string& gyro_file) {
  return gyro_file.empty() ? FindShippedFile("data/gyros/table2.yaml") : gyro_file;
}

namespace {

std::atomic<bool> g_stop{false};

void OnInterrupt(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C kills
}

// What a resume needs to rebuild the same backend.
nlohmann::json BackendOptionsJson(const RunOptions& o) {
  nlohmann::json j;
  j["gyro_file"] = DefaultSimGyroFile(o.gyro_file);
  j["passport_file"] = o.passport_file;
  j["seed"] = o.seed;
  j["faults"] = o.faults;
  j["sim_model"] = o.sim_model;
  double lock = o.lock_repeatability_arcsec;
  if (lock < 0)
    lock = o.backend == "sim" ? hw::LoadSimGyro(j["gyro_file"].get<std::string>())
                                    .noise.lock_repeatability_arcsec
                              : kStandLockRepeatability_arcsec;
  j["lock_repeatability_arcsec"] = lock;
  return j;
}

std::unique_ptr<hw::Rig> MakeRig(const std::string& backend, const RunOptions& o,
                                 const nlohmann::json& stored, const TestPlan& plan,
                                 const Site& site, int run_number) {
  if (backend == "sim") {
    hw::SimBackendOptions s;
    s.gyro_file = stored.value("gyro_file", std::string());
    s.passport_file = stored.value("passport_file", std::string());
    // A resumed run is a new stretch of time: it must not replay the first run's noise.
    s.seed = static_cast<std::uint64_t>(stored.value("seed", 1L)) + 1000003ULL * run_number;
    s.site = site;
    s.model = stored.value("sim_model", std::string("physics"));
    s.rig.time_scale = hw::ParseTimeScale(o.time_scale);
    s.rig.faults = hw::ParseFaultSpec(o.faults);
    return hw::MakeSimRig(s, plan);
  }
  hw::ProtocolRigOptions p;
  p.reply_timeout_s = o.reply_timeout_s;
  p.link_timeout_s = o.link_timeout_s;
  if (backend.rfind("tcp:", 0) == 0) {
    const std::string rest = backend.substr(4);
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0)
      ThrowBadInput("cli.backend", "--backend tcp:HOST:PORT, not '" + backend + "'");
    p.tcp_host = rest.substr(0, colon);
    p.tcp_port = rest.substr(colon + 1);
  } else if (backend.rfind("serial:", 0) == 0 && backend.size() > 7) {
    p.serial_device = backend.substr(7);
  } else {
    ThrowBadInput("cli.backend",
                  "--backend must be sim, serial:DEV or tcp:HOST:PORT, not '" + backend + "'");
  }
  return hw::MakeProtocolRig(p);
}

}  // namespace

Site SessionSite(const hw::SessionRecord& session) {
  const nlohmann::json j = nlohmann::json::parse(session.site_json);
  return MakeSite(j.at("latitude_deg").get<double>(), j.at("height_m").get<double>(),
                  j.value("g_source", "") == "site file"
                      ? std::optional<double>(j.at("g_mps2").get<double>())
                      : std::nullopt);
}

double SessionLockRepeatability_arcsec(const hw::SessionRecord& session) {
  const nlohmann::json j = nlohmann::json::parse(session.backend_options_json);
  return j.value("lock_repeatability_arcsec", kStandLockRepeatability_arcsec);
}

hw::ExportOptions SessionExportOptions(const hw::SessionRecord& session, int batches,
                                       double lock_override_arcsec) {
  hw::ExportOptions e;
  e.batches = batches;
  e.lock_repeatability_arcsec =
      lock_override_arcsec >= 0 ? lock_override_arcsec : SessionLockRepeatability_arcsec(session);
  e.site = SessionSite(session);
  return e;
}

std::string CompactUtc() {
  std::string out;
  for (char c : hw::UtcNow())  // 2026-12-13T10:53:55Z -> 20261213T105355Z
    if (c != '-' && c != ':') out += c;
  return out;
}

const std::atomic<bool>* InstallStopHandler() {
  g_stop.store(false);
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  return &g_stop;
}

std::string FormatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%ldh%02ldm%02lds", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

hw::ProgressSink MakeProgressPrinter() {
  const bool tty = isatty(STDERR_FILENO) != 0;
  auto last_key = std::make_shared<std::string>();
  auto last_draw = std::make_shared<std::chrono::steady_clock::time_point>();
  return [tty, last_key, last_draw](const hw::SequencerProgress& p) {
    const std::string key = std::to_string(p.position) + p.phase;
    const std::string line = "[" + std::to_string(p.position) + "/" +
                             std::to_string(p.positions) + "] " + p.label + " " + p.phase;
    if (tty) {
      const auto now = std::chrono::steady_clock::now();
      if (key == *last_key && now - *last_draw < std::chrono::milliseconds(100)) return;
      *last_draw = now;
      *last_key = key;
      std::fprintf(stderr, "\r\033[K%s %3.0f%%  elapsed %s  remaining %s", line.c_str(),
                   100.0 * p.fraction, FormatDuration(p.elapsed_s).c_str(),
                   FormatDuration(p.remaining_s).c_str());
      if (p.phase == "done") std::fputc('\n', stderr);
      std::fflush(stderr);
    } else if (key != *last_key) {
      *last_key = key;
      std::fprintf(stderr, "dtgcal: %s (device time %s, remaining %s)\n", line.c_str(),
                   FormatDuration(p.elapsed_s).c_str(), FormatDuration(p.remaining_s).c_str());
    }
  };
}

int ExecuteRun(const RunOptions& o, std::string* session_name) {
  TestPlan plan;
  Site site;
  std::string backend = o.backend;
  nlohmann::json stored;
  std::unique_ptr<hw::Archive> archive;
  std::optional<hw::SessionRecord> session;
  int run_number = 0;
  if (!o.resume.empty()) {
    archive = std::make_unique<hw::Archive>(o.archive, false);
    session = archive->FindSession(o.resume);
    if (!session)
      ThrowBadInput("archive.no-session", o.archive + ": no session '" + o.resume + "' to resume");
    if (session->state == "complete") {
      *session_name = session->name;
      std::cerr << "dtgcal: session '" << session->name << "' is already complete\n";
      return 0;
    }
    plan = ParseTestPlanYaml(session->plan_yaml, o.archive + ":" + session->name + ":plan");
    site = SessionSite(*session);
    stored = nlohmann::json::parse(session->backend_options_json);
    if (o.backend == "sim" && session->backend != "sim") backend = session->backend;
    for (const hw::EventRecord& e : archive->Events(session->id))
      if (e.kind == "run") ++run_number;
  } else {
    std::string source;
    const std::string text = LoadPlanText(o.plan_file, &source);
    plan = ParseTestPlanYaml(text, source);
    SiteOptions site_options = o.site;
    if (site_options.latitude_text.empty() && site_options.site_file.empty())
      site_options.latitude_text = kDefaultLatitude;
    site = site_options.Resolve();
    stored = BackendOptionsJson(o);
    hw::FaultSpec unused = hw::ParseFaultSpec(o.faults);  // reject a bad spec before any file
    (void)unused;
    archive = std::make_unique<hw::Archive>(o.archive, true);
    session = hw::SessionRecord{};
    const std::string prefix =
        o.default_session_prefix.empty() ? plan.name : o.default_session_prefix;
    session->name = o.session.empty() ? prefix + "-" + CompactUtc() : o.session;
    session->plan_yaml = text;
    session->plan_name = plan.name;
    session->site_json = SiteJson(site).dump();
    const char* user = std::getenv("USER");
    session->operator_name = !o.operator_name.empty() ? o.operator_name : (user ? user : "");
    session->software_version = kSoftwareVersion;
    session->backend = backend;
    session->backend_options_json = stored.dump();
    session->state = "new";
  }
  *session_name = session->name;

  std::unique_ptr<hw::Rig> rig = MakeRig(backend, o, stored, plan, site, run_number);
  const hw::RigIdentity id = rig->Identity();
  // planned_samples = dwell x the plan's rate: the device must sample at that rate.
  if (std::abs(rig->gyro().SampleRate_hz() - plan.sample_rate_hz) > 1e-9 * plan.sample_rate_hz)
    ThrowBadInput("run.sample-rate", "the plan samples at " + std::to_string(plan.sample_rate_hz) +
                                         " Hz but the device at " +
                                         std::to_string(rig->gyro().SampleRate_hz()) + " Hz");
  if (session->id == 0) {
    // A default name is only unique to the second: two runs within one get NAME-2.
    session->id = hw::CreatePlannedSession(
        *archive, *session, plan, *rig,
        o.session.empty() ? hw::NameClash::kAddSuffix : hw::NameClash::kRefuse, &session->name);
    *session_name = session->name;
    session->gyro_serial = id.gyro_serial;
  } else if (!session->gyro_serial.empty() && id.gyro_serial != session->gyro_serial) {
    hw::ThrowHardware("hw.wrong-gyro", "the backend reports gyro '" + id.gyro_serial +
                                           "' but session '" + session->name + "' measures '" +
                                           session->gyro_serial + "'");
  }
  if (!o.resume.empty())
    archive->LogEvent(session->id, "operator", "resume requested on " + backend);

  TerminalPrompt prompt;
  hw::Sequencer sequencer(*rig, *archive, session->id, {}, MakeProgressPrinter(),
                          InstallStopHandler(), &prompt);
  const hw::SequencerReport report = sequencer.Run();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::cerr << "dtgcal: session '" << session->name << "': measured " << report.measured
            << " position(s)" << (report.remeasured ? " (" + std::to_string(report.remeasured) +
                                                         " again with their opposite partner)"
                                                   : std::string())
            << ", " << report.skipped << " already complete; device time planned "
            << FormatDuration(report.planned_s) << ", actual " << FormatDuration(report.actual_s)
            << "\n";
  if (report.outcome == hw::SequencerOutcome::kInterrupted) {
    std::cerr << "dtgcal: interrupted; the gyro is safe (loop open, drive off). Resume with: "
                 "dtgcal run --resume "
              << session->name << " --archive " << o.archive << "\n";
    return 130;
  }
  return 0;
}

}  // namespace dtg::cli

#include "hw_cli.h"

#include "field_flags.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "terminal_prompt.h"

namespace dtg::cli {

namespace {

// CLI11 reads "-5" into an unsigned as 2^64 - 5 and clamps 2^64 to 2^64 - 1: a seed is refused
// unless its text is the whole number it stands for.
std::string SeedText(std::string& text) {
  errno = 0;
  char* end = nullptr;
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  std::strtoull(text.c_str(), &end, 10);
  if (digits && errno != ERANGE) return "";
  return "'" + Excerpt(text) + "' is not a whole number in [0, 2^64)";
}

}  // namespace

void RunOptions::Register(CLI::App* app, bool certify) {
  app->add_option("--plan", plan_file,
                  "test plan (dtg-test-plan/1 YAML); default: the shipped eight-position plan");
  app->add_option("--backend", backend,
                  "sim (in-process simulator), serial:DEV (e.g. serial:/dev/ttyUSB0) or "
                  "tcp:HOST:PORT (e.g. tcp:127.0.0.1:5025)")
      ->default_val("sim");
  app->add_option("--archive", archive,
                  "session archive: a SQLite file (created when missing) or a postgresql:// URI")
      ->default_val(app::kDefaultArchive);
  app->add_option("--session", session,
                  std::string("name of the new session; default: ") +
                      (certify ? "certify" : "PLAN-NAME") +
                      "-YYYYMMDDTHHMMSSZ, with -2, -3... appended when the archive has it");
  app->add_option(
      "--resume", resume,
      std::string(certify ? "resume this interrupted certify session instead of starting one"
                          : "resume this interrupted session (the plan and site come from "
                            "the archive)") +
          "; latest: the archive's newest session (of --gyro-serial when given)");
  app->add_option("--gyro", gyro_file,
                  "sim: gyro description YAML (keys: docs/formats.md, gyro description); default: "
                  "data/gyros/table2.yaml, the seed's Table 2 gyro");
  app->add_option("--gyro-serial", gyro_serial,
                  "serial of the gyro on the stand, recorded for the session (sessions, history, "
                  "report and the results name the gyro by it) in place of the controller's "
                  "(*IDN?; sim: the description's id), which is kept beside it; default: the "
                  "controller's");
  app->add_option("--stand-passport", passport_file,
                  "sim: orientation errors of the simulated stand: dtg-stand-passport/1 JSON, or a "
                  "kinematic stand truth .yaml (dtg-stand-kinematic/1, arcsec; every position)");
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
  app->add_option("--seed", seed,
                  "sim: seed of every random draw, a whole number >= 0; default: a new one drawn "
                  "for each session, said on stderr and recorded (sessions --events, the result's "
                  "fit.sim_seed), so --seed N repeats the session")
      ->check(CLI::Validator(SeedText, "", "seed"));
  app->add_option("--reply-timeout", reply_timeout_s,
                  "protocol: seconds to wait for one reply before retrying")
      ->default_val(10.0);
  app->add_option("--link-timeout", link_timeout_s,
                  "protocol: seconds to keep reconnecting after the link is lost before "
                  "stopping (exit 4, session resumable)")
      ->default_val(30.0);
  app->add_option("--lock-repeatability-arcsec", lock_repeatability_arcsec,
                  "the stand's locking repeatability, arcsec, 1-sigma per angle per lock; recorded "
                  "with the session, exported in the lock_repeatability_arcsec column and added to "
                  "sigma_J by the estimators (docs/hardware.md); "
                  "default: sim, the gyro description's value; a real stand, 30 (docs/physics.md)");
  app->add_option("--buffer-dir", buffer_dir,
                  "a postgresql:// archive: the directory where the session's writes wait while "
                  "the server cannot be reached (the stand measures on; uploaded when the server "
                  "answers again, or by --resume on this host); made 0700, its files 0600; "
                  "default: $XDG_STATE_HOME/dtgcal/buffers, else ~/.local/state/dtgcal/buffers");
  RegisterSiteOptions(app, &site);
}

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_interrupts{0};
bool g_held = false;  // ExecuteRun holds the handler from before the session exists to its report

// A signal only asks: the sequencer stops at its next check, leaves the gyro safe and records
// `interrupted`. An impatient second Ctrl-C (or SIGTERM after SIGINT, as supervisors send) must
// not kill the process in the middle of that; only a third Ctrl-C does, as an escape from a
// wait the sequencer cannot leave (a prompt, a link being re-established). Readers still show
// such a killed session as interrupted (Archive: its process is gone).
void OnInterrupt(int signal) {
  g_stop.store(true);
  if (signal == SIGINT && g_interrupts.fetch_add(1) + 1 >= 3) {
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
  }
}

}  // namespace

const std::atomic<bool>* InstallStopHandler() {
  if (g_held) return &g_stop;
  g_stop.store(false);
  g_interrupts.store(0);
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  return &g_stop;
}

void RemoveStopHandler() {
  if (g_held) return;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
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
    const std::string line = "[" + std::to_string(p.position) + "/" + std::to_string(p.positions) +
                             "] " + p.label + " " + p.phase;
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

app::RunHooks TerminalRunHooks(hw::OperatorPrompt* prompt) {
  app::RunHooks hooks;
  hooks.progress = MakeProgressPrinter();
  hooks.begin_sequence = [] { return InstallStopHandler(); };
  hooks.end_sequence = [] { RemoveStopHandler(); };
  hooks.prompt = prompt;
  hooks.log = [](const std::string& line) {
    std::cerr << "dtgcal: "
              << SpellFields(line, [](const FieldRef& ref) { return FlagOf("", ref); }) << "\n";
  };
  hooks.warning = [](const std::string& w) { std::cerr << "dtgcal: warning: " << w << "\n"; };
  return hooks;
}

int ReportRun(const app::RunStatus& status, const std::string& archive) {
  if (status.outcome == app::RunOutcome::kAlreadyComplete) {
    std::cerr << "dtgcal: session '" << status.session_name << "' is already complete\n";
    return 0;
  }
  const hw::SequencerReport& report = status.report;
  std::cerr << "dtgcal: session '" << status.session_name << "': measured " << report.measured
            << " position(s)"
            << (report.remeasured ? " (" + std::to_string(report.remeasured) +
                                        " again with their opposite partner)"
                                  : std::string())
            << ", " << report.skipped << " already complete; device time planned "
            << FormatDuration(report.planned_s) << ", actual " << FormatDuration(report.actual_s)
            << "\n";
  if (status.outcome == app::RunOutcome::kInterrupted) {
    std::cerr << "dtgcal: interrupted; the gyro is safe (loop open, drive off). Resume with: "
                 "dtgcal run --resume "
              << status.session_name << " --archive " << archive << "\n";
    return 130;
  }
  return 0;
}

int ExecuteRun(const RunOptions& o) {
  TerminalPrompt prompt;
  // Held for the whole command: a signal while the session is being created (a long plan is
  // ordered first) or while the report is printed still ends in `interrupted` and its message.
  InstallStopHandler();
  g_held = true;
  struct Release {
    ~Release() {
      g_held = false;
      RemoveStopHandler();
    }
  } release;
  return ReportRun(app::RunSession(o, TerminalRunHooks(&prompt)), o.archive);
}

}  // namespace dtg::cli

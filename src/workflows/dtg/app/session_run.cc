#include "dtg/app/session_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "dtg/app/backend.h"
#include "dtg/app/equipment.h"
#include "dtg/app/plan_source.h"
#include "dtg/app/session_pick.h"
#include "dtg/app/session_site.h"
#include "dtg/app/version.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/session_buffer.h"
#include "dtg/hw/hw_error.h"
#include "dtg/hw/sequencer/session_setup.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/plan.h"
#include "dtg/request_checks.h"
#include "dtg/text_number.h"
#include "dtg/units.h"

namespace dtg::app {

namespace {

// What a resume needs to rebuild the same backend, `seed` the session's.
nlohmann::json BackendOptionsJson(const RunOptions& o, std::uint64_t seed) {
  nlohmann::json j;
  j["gyro_file"] = DefaultSimGyroFile(o.gyro_file);
  j["passport_file"] = o.passport_file;
  j["seed"] = seed;
  j["faults"] = o.faults;
  j["sim_model"] = o.sim_model;
  double lock = o.lock_repeatability_arcsec;
  if (lock < 0)
    lock = o.backend == "sim"
               ? hw::LoadSimGyro(j["gyro_file"].get<std::string>()).noise.lock_repeatability_arcsec
               : kStandLockRepeatability_arcsec;
  j["lock_repeatability_arcsec"] = lock;
  return j;
}

// The rig options: what the session stored (gyro, passport, seed, model) and what this run was
// given (time scale, faults, timeouts).
BackendOptions RigOptions(const RunOptions& o, const nlohmann::json& stored, int run_number) {
  BackendOptions b;
  b.gyro_file = stored.value("gyro_file", std::string());
  b.passport_file = stored.value("passport_file", std::string());
  b.seed = stored.value("seed", std::uint64_t{1});
  b.run_number = run_number;
  b.sim_model = stored.value("sim_model", std::string("physics"));
  b.time_scale = o.time_scale;
  b.faults = o.faults;
  b.reply_timeout_s = o.reply_timeout_s;
  b.link_timeout_s = o.link_timeout_s;
  return b;
}

// The events that make a new session reproducible and its gyro traceable: the serial given with
// the one the controller reported, the simulator's seed (and, drawn, said to the operator).
void RecordIdentity(hw::Archive& archive, std::int64_t session_id, const RunOptions& o,
                    const std::string& backend, const std::string& reported_gyro,
                    std::uint64_t seed, const RunHooks& hooks) {
  if (!o.gyro_serial.empty())
    archive.LogEvent(session_id, "session",
                     "gyro serial '" + o.gyro_serial + "' given by the operator; the " +
                         (backend == "sim" ? "simulator" : "controller") + " reports '" +
                         reported_gyro + "'");
  if (backend != "sim") return;
  archive.LogEvent(session_id, "session",
                   "sim seed " + std::to_string(seed) + (o.seed ? " (given)" : " (drawn)"));
  if (!o.seed && hooks.log)
    hooks.log("sim: seed " + std::to_string(seed) + " drawn for this session (" +
              RequestField("seed", std::to_string(seed)) + " repeats it)");
}

// Absolute: the session records the place, and a resume from another directory must find it.
std::string BufferDir(const RunOptions& o) {
  return std::filesystem::absolute(o.buffer_dir.empty() ? hw::DefaultBufferDir() : o.buffer_dir)
      .lexically_normal()
      .string();
}

// A resume on a server: the writes the session's earlier runs on this host kept in their
// buffers (the server was away when they ended) go to the server first, so that nothing they
// measured is measured again.
void UploadLeftBuffers(hw::Archive& archive, const hw::SessionRecord& session, const RunOptions& o,
                       const RunHooks& hooks) {
  const std::string host = hw::CurrentProcess().host;
  std::vector<std::string> paths;
  for (const hw::BufferPlace& p : hw::RecordedBufferPlaces(archive, session.id))
    if (p.host == host) paths.push_back(p.path);
  paths.push_back(hw::SessionBufferPath(BufferDir(o), o.archive, session.id, session.name));
  bool claimed = false;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (std::find(paths.begin(), paths.begin() + i, paths[i]) != paths.begin() + i) continue;
    if (!std::filesystem::exists(paths[i])) continue;
    // Claimed first: a buffer whose run still measures (its process alive) is refused there.
    if (!claimed) archive.ClaimSession(session.id);
    claimed = true;
    const hw::UploadReport r = hw::UploadBuffer(archive, session, paths[i]);
    if (hooks.log)
      hooks.log(fmt::format(
          "buffer {}: {} write(s) uploaded ({} measurement(s), {} sample(s), {} event(s)){}",
          paths[i], r.writes, r.measurements, r.samples, r.events,
          r.already_stored
              ? fmt::format("; {} stored by an earlier upload, not again", r.already_stored)
              : std::string()));
  }
}

}  // namespace

std::uint64_t DrawSessionSeed() {
  std::random_device device;
  std::uint64_t seed = 0;
  while (seed == 0)
    seed = ((std::uint64_t{device()} << 32) ^ device()) & ((std::uint64_t{1} << 53) - 1);
  return seed;
}

void CheckGyroSerial(const std::string& field, const std::string& serial) {
  if (serial.empty() || serial.size() > 64 || serial.find_first_of(",\"\r\n") != std::string::npos)
    ThrowBadField("request." + field,
                  RequestField(field) + " '" + Excerpt(serial) +
                      "' cannot name a gyro: 1 to 64 bytes, no comma, quote or line break (it is "
                      "the gyro column of the exported measurements)",
                  {field, serial, "1 to 64 bytes without , \" or a line break", "", {}});
}

std::string CompactUtc() {
  std::string out;
  for (char c : hw::UtcNow())  // 2026-12-13T10:53:55Z -> 20261213T105355Z
    if (c != '-' && c != ':') out += c;
  return out;
}

std::vector<NamedPath> RunOptions::Inputs() const {
  return {{"plan", plan_file},
          {"gyro", gyro_file},
          {"stand_passport", passport_file},
          {"site", site.site_file}};
}

void RunOptions::Validate() const {
  RefuseStandardOutput("archive", archive, kArchiveIsNoStream);
  if (resume.empty()) RefuseReservedSessionName("session", session);
  if (!gyro_serial.empty()) CheckGyroSerial("gyro_serial", gyro_serial);
  CheckOutputPaths(Inputs(), {{"archive", archive}});
  site.Validate();
  ParseBackendSpec(backend);
  BackendOptions b;
  b.sim_model = sim_model;
  b.time_scale = time_scale;
  b.faults = faults;
  b.reply_timeout_s = reply_timeout_s;
  b.link_timeout_s = link_timeout_s;
  b.Validate();
  if (lock_repeatability_arcsec >= 0.0 || std::isnan(lock_repeatability_arcsec))
    CheckInRange("request.lock_repeatability_arcsec", "lock_repeatability_arcsec",
                 lock_repeatability_arcsec, kLockRepeatabilityRange_arcsec, "arcsec");
}

static std::string NoSiteMessage(const RunOptions& o, const std::string& why) {
  return RequestField("backend", o.backend) +
         " needs the stand's site: " + RequestField("lat_deg") + " (and " +
         RequestField("height_m") + ") or " + RequestField("site") +
         ", or a site stored with the stand (its last session in the archive), but " + why +
         " (only the simulator defaults to " + std::string(kDefaultLatitude) + " deg)";
}

// Who runs a new session: the request's operator, else $USER. A real stand's session names its
// operator (the certificate states who calibrated): without either, it is refused before the
// archive or the stand is touched; the simulator's may stay anonymous.
static std::string OperatorOf(const RunOptions& o) {
  const char* user = std::getenv("USER");
  const std::string name = !o.operator_name.empty() ? o.operator_name : (user ? user : "");
  if (name.find_first_not_of(" \t") == std::string::npos && o.backend != "sim")
    ThrowBadField("request.operator",
                  RequestField("backend", o.backend) +
                      " is a real stand: its session records who calibrated, and $USER is not "
                      "set; give " +
                      RequestField("operator"),
                  {"operator", name, "", "", {{"operator", ""}}});
  return name;
}

// Runs the session's sequencer on `rig`. On a server the writes go through a buffer that keeps
// them while the server cannot be reached; where it would be is recorded first, so that the
// archive's readers can say where such samples are.
hw::SequencerReport Sequence(hw::Rig& rig, std::unique_ptr<hw::Archive> archive,
                             const hw::SessionRecord& session, const RunOptions& o,
                             const RunHooks& hooks) {
  hw::SessionWriter* writer = archive.get();
  std::unique_ptr<hw::BufferedSessionWriter> buffered;
  if (archive->on_server()) {
    const std::string path =
        hw::SessionBufferPath(BufferDir(o), o.archive, session.id, session.name);
    archive->LogEvent(session.id, "buffer",
                      hw::BufferEventMessage({hw::CurrentProcess().host, path}));
    const hw::SessionRecord stored = archive->FindSession(session.name).value();
    std::function<void(const std::string&)> note;
    if (hooks.log) note = [log = hooks.log](const std::string& m) { log("note: " + m); };
    buffered = std::make_unique<hw::BufferedSessionWriter>(std::move(archive), o.archive, stored,
                                                           path, note);
    writer = buffered.get();
  }

  const std::atomic<bool>* stop = hooks.begin_sequence ? hooks.begin_sequence() : nullptr;
  hw::Sequencer sequencer(rig, *writer, session.id, {}, hooks.progress, stop, hooks.prompt);
  hw::SequencerReport report;
  try {
    report = sequencer.Run();
  } catch (const dtg::Error&) {
    // The fault is what the run ends with; where its writes wait is said beside it.
    if (buffered && !buffered->Finish() && hooks.log) {
      try {
        buffered->ThrowBuffered();
      } catch (const dtg::Error& b) {
        hooks.log("note: " + b.message_template() + " [" + b.id() + "]");
      }
    }
    throw;
  }
  if (hooks.end_sequence) hooks.end_sequence();
  if (buffered && !buffered->Finish()) buffered->ThrowBuffered();
  return report;
}

RunStatus RunSession(const RunOptions& o, const RunHooks& hooks) {
  o.Validate();
  RunStatus status;
  TestPlan plan;
  Site site;
  bool site_from_stand = false;  // a real stand without --lat/--site: its stored site
  std::string backend = o.backend;
  nlohmann::json stored;
  std::unique_ptr<hw::Archive> archive;
  std::optional<hw::SessionRecord> session;
  int run_number = 0;
  std::uint64_t seed = 0;  // a new session's
  if (!o.resume.empty()) {
    archive = std::make_unique<hw::Archive>(o.archive, false);
    const std::string name =
        ResolveSessionName(*archive, o.archive, o.resume, o.gyro_serial, "gyro_serial");
    session = archive->FindSession(name);
    if (!session)
      ThrowBadInput("archive.no-session", o.archive + ": no session '" + name + "' to resume");
    if (archive->on_server()) {
      UploadLeftBuffers(*archive, *session, o, hooks);
      session = archive->FindSession(name);  // the buffers may have completed it
    }
    if (session->state == "complete") {
      status.outcome = RunOutcome::kAlreadyComplete;
      status.session_name = session->name;
      return status;
    }
    plan = ParseTestPlanYaml(session->plan_yaml, o.archive + ":" + session->name + ":plan");
    site = SessionSite(*session);
    stored = SessionBackendOptions(*session);
    if (o.backend == "sim" && session->backend != "sim") backend = session->backend;
    for (const hw::EventRecord& e : archive->Events(session->id))
      if (e.kind == "run") ++run_number;
  } else {
    std::string source;
    const std::string text = LoadPlanText(o.plan_file, &source);
    plan = ParseTestPlanYaml(text, source);
    SiteSpec site_spec = o.site;
    if (site_spec.latitude_text.empty() && site_spec.site_file.empty()) {
      // Only the simulator has a site of its own; a real stand's Earth rate is where it stands:
      // given, or stored with the stand (its last session in this archive), looked up once the
      // stand has said who it is.
      if (o.backend != "sim") {
        if (!hw::IsServerLocation(o.archive) && !std::filesystem::exists(o.archive))
          ThrowBadInput("request.site", NoSiteMessage(o, "there is no archive " + o.archive +
                                                             " holding an earlier session of it"));
        site_from_stand = true;
      } else {
        site_spec.latitude_text = kDefaultLatitude;
        if (hooks.log)
          hooks.log("site: simulator default latitude " + std::string(kDefaultLatitude) +
                    " deg, height 0 m (give " + RequestField("lat_deg") + " or " +
                    RequestField("site") + " for another)");
      }
    }
    if (!site_from_stand) site = site_spec.Resolve();
    const std::string operator_name = OperatorOf(o);
    seed = o.seed ? *o.seed : DrawSessionSeed();
    stored = BackendOptionsJson(o, seed);
    archive = std::make_unique<hw::Archive>(o.archive, true);
    session = hw::SessionRecord{};
    const std::string prefix =
        o.default_session_prefix.empty() ? plan.name : o.default_session_prefix;
    session->name = o.session.empty() ? prefix + "-" + CompactUtc() : o.session;
    session->plan_yaml = text;
    session->plan_name = plan.name;
    session->site_json = SiteJson(site).dump();
    session->operator_name = operator_name;
    session->software_version = kSoftwareVersion;
    session->backend = backend;
    session->backend_options_json = stored.dump();
    session->state = "new";
  }

  // The register's due dates before the rig is built and the session stored: a lab whose
  // policy refuses measures nothing with an instrument past due (an archive just created has no
  // register).
  for (const std::string& w : CheckEquipmentDue(*archive, o.past_due_policy, Today("")))
    if (hooks.warning) hooks.warning(w);

  BackendOptions rig_options = RigOptions(o, stored, run_number);
  if (hooks.log) rig_options.note = [log = hooks.log](const std::string& m) { log("note: " + m); };
  std::unique_ptr<hw::Rig> rig = MakeRig(backend, rig_options, plan, site);
  const hw::RigIdentity id = rig->Identity();
  if (site_from_stand) {
    const std::optional<hw::SessionRecord> last = LatestSessionOfStand(*archive, id.stand_serial);
    if (!last)
      ThrowBadInput("request.site",
                    NoSiteMessage(o, o.archive + " holds no earlier session of stand '" +
                                         id.stand_serial + "' to take it from"));
    site = SessionSite(*last);
    session->site_json = SiteJson(site).dump();
    if (hooks.log)
      hooks.log(
          fmt::format("site: latitude {:.6g} deg, height {:g} m, stored with stand '{}' "
                      "(its session {}); give {} or {} if the stand has moved",
                      site.latitude_rad * kRadToDeg, site.height_m, id.stand_serial, last->name,
                      RequestField("lat_deg"), RequestField("site")));
  }
  // planned_samples = dwell x the plan's rate: the device must sample at that rate.
  if (std::abs(rig->gyro().SampleRate_hz() - plan.sample_rate_hz) > 1e-9 * plan.sample_rate_hz)
    ThrowBadInput("run.sample-rate", "the plan samples at " + FormatDouble(plan.sample_rate_hz) +
                                         " Hz but the device at " +
                                         FormatDouble(rig->gyro().SampleRate_hz()) + " Hz");
  if (session->id == 0) {
    // The gyro by the serial the operator gave, the controller's reply kept beside it.
    session->gyro_serial = o.gyro_serial.empty() ? id.gyro_serial : o.gyro_serial;
    if (!o.gyro_serial.empty()) {
      stored["reported_gyro_serial"] = id.gyro_serial;
      session->backend_options_json = stored.dump();
    }
    // A default name is only unique to the second: two runs within one get NAME-2.
    session->id = hw::CreatePlannedSession(
        *archive, *session, plan, *rig,
        o.session.empty() ? hw::NameClash::kAddSuffix : hw::NameClash::kRefuse, &session->name);
    RecordIdentity(*archive, session->id, o, backend, id.gyro_serial, seed, hooks);
  } else {
    // The controller must be the one the session was created with: compare with what it
    // reported then (an operator's serial stands beside it).
    const std::string reported = stored.value("reported_gyro_serial", session->gyro_serial);
    if (!reported.empty() && id.gyro_serial != reported)
      hw::ThrowHardware("hw.wrong-gyro", "the backend reports gyro '" + id.gyro_serial +
                                             "' but session '" + session->name + "' measures '" +
                                             reported + "'");
  }
  status.session_name = session->name;
  if (!o.resume.empty())
    archive->LogEvent(session->id, "operator", "resume requested on " + backend);

  status.report = Sequence(*rig, std::move(archive), *session, o, hooks);
  status.outcome = status.report.outcome == hw::SequencerOutcome::kInterrupted
                       ? RunOutcome::kInterrupted
                       : RunOutcome::kComplete;
  return status;
}

}  // namespace dtg::app

// From outside, as an operator would (issue 5): the emulator on loopback (TCP) or on a pty,
// `dtgcal run` / `export` / `solve`, a hard kill and a resume, and injected faults.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/sqlite_db.h"
#include "dtg/hw/protocol/protocol_rig.h"
#include "support/child_process.h"
#include "support/clean_table2_gyro.h"
#include "support/test_support.h"

namespace dtg::hw {
namespace {

using dtg::test::FileExists;
using dtg::test::ReadFile;
using dtg::test::RunDtgcal;
using dtg::test::ScratchDir;
using test::ChildProcess;
using test::StartEmulator;

const char* const kGyroYaml = dtg::test::kCleanTable2GyroYaml;
const std::map<std::string, double>& kTruth = dtg::test::kTable2Truth;

std::string Plan() { return std::string(DTG_SOURCE_DIR) + "/data/plans/eight-position.yaml"; }

// Export + an independent solve through the CLI; every parameter within 4 reported sigmas.
void ExpectRecoversGyro(const ScratchDir& dir, const std::string& archive,
                        const std::string& session) {
  const auto e = RunDtgcal({"export", archive, "--session", session, "--csv", dir.File("m.csv")});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto s =
      RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--json", dir.File("r.json")});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json r = nlohmann::json::parse(ReadFile(dir.File("r.json")));
  const nlohmann::json& p = r["gyros"][0]["parameters"];
  for (const auto& [name, truth] : kTruth) {
    const double value = p[name]["value"].get<double>();
    const double sigma = p[name]["sigma"].get<double>();
    EXPECT_GT(sigma, 0.0) << name;
    EXPECT_LT(std::abs(value - truth), 4.0 * sigma) << name << " = " << value << " +- " << sigma;
  }
}

struct Counts {
  long complete_samples = 0, planned_samples = 0;
  int positions = 0, complete = 0, aborted = 0, superseded = 0;
};

Counts CountSamples(const std::string& path, const std::string& session) {
  Archive archive(path, false);
  Counts c;
  const auto s = archive.FindSession(session);
  for (const PositionRecord& p : archive.Positions(s->id)) {
    ++c.positions;
    c.planned_samples += p.planned_samples;
    for (const MeasurementRecord& m : archive.Measurements(p.id)) {
      if (m.state == "complete") {
        ++c.complete;
        c.complete_samples += m.samples;
        EXPECT_EQ(m.samples, p.planned_samples) << p.label;
      }
      c.aborted += m.state == "aborted";
      c.superseded += m.state == "superseded";
    }
  }
  return c;
}

bool HasEvent(const std::string& path, const std::string& session, const std::string& kind,
              const std::string& text) {
  Archive archive(path, false);
  for (const EventRecord& e : archive.Events(archive.FindSession(session)->id))
    if (e.kind == kind && e.message.find(text) != std::string::npos) return true;
  return false;
}

// The device is left safe: read back over the protocol, as the lab would.
void ExpectDeviceSafe(const std::string& address) {
  ProtocolRigOptions o;
  o.tcp_host = address.substr(0, address.rfind(':'));
  o.tcp_port = address.substr(address.rfind(':') + 1);
  o.link_timeout_s = 5;
  const std::unique_ptr<Rig> rig = MakeProtocolRig(o);
  const GyroStatus s = rig->gyro().Status();
  EXPECT_FALSE(s.drive_on);
  EXPECT_FALSE(s.loop_closed);
}

TEST(EndToEnd, TcpLoopbackRecoversTheEmulatorsGyro) {
  ScratchDir dir;
  dir.Write("g.yaml", kGyroYaml);
  ChildProcess emulator({"emulator", "--tcp", "127.0.0.1:0", "--gyro", dir.File("g.yaml")});
  const std::string address = StartEmulator(emulator);
  ASSERT_EQ(address.rfind("127.0.0.1:", 0), 0u);
  const auto r =
      RunDtgcal({"run", "--plan", Plan(), "--lat", "55.75", "--backend", "tcp:" + address,
                 "--operator", "tester", "--archive", dir.File("a.db"), "--session", "tcp1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Counts c = CountSamples(dir.File("a.db"), "tcp1");
  EXPECT_EQ(c.complete, 8);
  EXPECT_EQ(c.complete_samples, 8 * 6000);
  ExpectRecoversGyro(dir, dir.File("a.db"), "tcp1");
  const auto l = RunDtgcal({"sessions", dir.File("a.db")});
  EXPECT_NE(l.out.find("tcp1"), std::string::npos);
  EXPECT_NE(l.out.find("complete"), std::string::npos);
}

// A real stand's site (issue 11.6): given once, then stored with the stand (its last session);
// an archive without a session of that stand, or a sim-only history, does not give one.
TEST(EndToEnd, SiteStoredWithTheStand) {
  ScratchDir dir;
  ChildProcess emulator({"emulator", "--tcp", "127.0.0.1:0"});
  const std::string backend = "tcp:" + StartEmulator(emulator);
  const std::string db = dir.File("a.db");
  // A simulator session in the archive says nothing about where the real stand is.
  ASSERT_EQ(RunDtgcal({"run", "--seed", "1", "--plan", Plan(), "--backend", "sim", "--archive", db,
                       "--session", "sim1"})
                .exit_code,
            0);
  const auto none = RunDtgcal({"run", "--plan", Plan(), "--backend", backend, "--operator",
                               "tester", "--archive", db, "--session", "nosite"});
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_NE(none.err.find("holds no earlier session of stand"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("[request.site]"), std::string::npos) << none.err;
  EXPECT_FALSE(
      RunDtgcal({"export", db, "--session", "nosite", "--csv", dir.File("x.csv")}).exit_code == 0);
  ASSERT_EQ(RunDtgcal({"run", "--plan", Plan(), "--backend", backend, "--operator", "tester",
                       "--archive", db, "--session", "given", "--lat", "48.5", "--height", "300"})
                .exit_code,
            0);
  // certify on the same stand without a site: the stored one, said on stderr, echoed and used.
  const auto later = RunDtgcal({"certify", "--backend", backend, "--operator", "tester",
                                "--archive", db, "--session", "later"});
  ASSERT_EQ(later.exit_code, 0) << later.err;
  EXPECT_NE(later.err.find("latitude 48.5 deg, height 300 m, stored with stand"), std::string::npos)
      << later.err;
  EXPECT_NE(later.out.find("site: latitude 48.5 deg, height 300 m"), std::string::npos)
      << later.out;
}

TEST(EndToEnd, PtyRecoversTheEmulatorsGyro) {
  ScratchDir dir;
  dir.Write("g.yaml", kGyroYaml);
  ChildProcess emulator({"emulator", "--pty", "--gyro", dir.File("g.yaml")});
  const std::string device = StartEmulator(emulator);
  ASSERT_EQ(device.rfind("/dev/pts/", 0), 0u);
  const auto r =
      RunDtgcal({"run", "--plan", Plan(), "--lat", "55.75", "--backend", "serial:" + device,
                 "--operator", "tester", "--archive", dir.File("a.db"), "--session", "pty1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectRecoversGyro(dir, dir.File("a.db"), "pty1");
}

TEST(EndToEnd, KillMinus9ThenResumeStoresEveryPlannedSampleOnce) {
  ScratchDir dir;
  dir.Write("g.yaml", kGyroYaml);
  // 250 simulated s per wall s: the plan's ~990 s take ~4 s, long enough to kill it mid-way.
  ChildProcess emulator(
      {"emulator", "--tcp", "127.0.0.1:0", "--gyro", dir.File("g.yaml"), "--time-scale", "250"});
  const std::string address = StartEmulator(emulator);
  const std::string db = dir.File("a.db");
  {
    ChildProcess run({"run", "--plan", Plan(), "--lat", "55.75", "--backend", "tcp:" + address,
                      "--operator", "tester", "--archive", db, "--session", "k1"});
    // Kill while the third position is being sampled (bounded wait).
    bool killed = false;
    for (int i = 0; i < 600 && !killed; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!FileExists(db)) continue;
      try {
        Archive archive(db, false);
        const auto s = archive.FindSession("k1");
        if (!s) continue;
        int complete = 0;
        for (const PositionRecord& p : archive.Positions(s->id))
          complete += archive.CompleteMeasurementOf(p.id) ? 1 : 0;
        if (complete >= 2) {
          std::this_thread::sleep_for(std::chrono::milliseconds(150));
          run.Signal(SIGKILL);
          killed = true;
        }
      } catch (const dtg::Error&) {
        // the schema is being created: try again
      }
    }
    ASSERT_TRUE(killed) << "the run never got two positions in";
    EXPECT_EQ(run.Wait(10), 128 + SIGKILL);
  }
  const Counts before = CountSamples(db, "k1");
  EXPECT_GE(before.complete, 2);
  EXPECT_LT(before.complete, 8);
  // The killed run's device time is kept: at least the 60 s dwell of each complete position.
  auto actual_s = [&] { return Archive(db, false).FindSession("k1")->actual_duration_s; };
  EXPECT_GE(actual_s(), 60.0 * before.complete);
  const auto r =
      RunDtgcal({"run", "--resume", "k1", "--archive", db, "--backend", "tcp:" + address});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Counts after = CountSamples(db, "k1");
  EXPECT_EQ(after.complete, 8);
  EXPECT_EQ(after.complete_samples, after.planned_samples);
  EXPECT_EQ(after.planned_samples, 8 * 6000);
  EXPECT_GE(actual_s(), 60.0 * 8);  // both runs' time, every dwell included
  // At most the killed position is aborted; a complete one is measured again only for its
  // opposite partner's turn-on (one per start at most in the 8-position plan: <= 1 here, since
  // the first start is complete or the kill hit it).
  EXPECT_LE(after.aborted, 1);
  EXPECT_LE(after.superseded, 2);
  ExpectRecoversGyro(dir, db, "k1");
}

// The link goes down for 5 s after 300 requests: over TCP the socket closes; over a pty the line
// goes dead (bytes go nowhere), which the host only notices by a reply timeout. With a short link
// timeout the run stops (exit 4) and the session resumes to completion; with a long one the host
// reconnects, verifies the state and completes.
void ExpectLinkDropStopsResumablyOrReconnects(bool pty) {
  ScratchDir dir;
  dir.Write("g.yaml", kGyroYaml);
  const std::string db = dir.File("a.db");
  for (const std::string link_timeout_s : {"2", "30"}) {
    const std::string session = "cut" + link_timeout_s;
    std::vector<std::string> transport = {"--tcp", "127.0.0.1:0"};
    if (pty) transport = {"--pty"};
    std::vector<std::string> args = {"emulator", "--gyro", dir.File("g.yaml"), "--faults",
                                     "link-drop:after=300:for=5"};
    args.insert(args.begin() + 1, transport.begin(), transport.end());
    ChildProcess emulator(args);
    const std::string backend = (pty ? "serial:" : "tcp:") + StartEmulator(emulator);
    const auto r = RunDtgcal({"run", "--plan", Plan(), "--lat", "55.75", "--backend", backend,
                              "--operator", "tester", "--archive", db, "--session", session,
                              "--link-timeout", link_timeout_s, "--reply-timeout", "1"});
    if (link_timeout_s == "2") {
      EXPECT_EQ(r.exit_code, 4) << r.err;
      EXPECT_NE(r.err.find("link"), std::string::npos) << r.err;
      EXPECT_EQ(Archive(db, false).FindSession(session)->state, "failed");
      EXPECT_LT(CountSamples(db, session).complete, 8);
      std::this_thread::sleep_for(std::chrono::seconds(4));  // the drop ends
      const auto resumed =
          RunDtgcal({"run", "--resume", session, "--archive", db, "--backend", backend});
      ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    } else {
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_TRUE(HasEvent(db, session, "link", "reconnected"));
    }
    const Counts c = CountSamples(db, session);
    EXPECT_EQ(c.complete, 8);
    EXPECT_EQ(c.complete_samples, 8 * 6000);
    ExpectRecoversGyro(dir, db, session);
  }
}

TEST(EndToEnd, LinkCutFor5sStopsResumablyOrReconnects) {
  ExpectLinkDropStopsResumablyOrReconnects(false);
}

TEST(EndToEnd, PtyLinkDropStopsResumablyOrReconnects) {
  ExpectLinkDropStopsResumablyOrReconnects(true);
}

void ExpectHardwareStop(const std::string& faults, const std::string& message_part) {
  ScratchDir dir;
  ChildProcess emulator({"emulator", "--tcp", "127.0.0.1:0", "--faults", faults});
  const std::string address = StartEmulator(emulator);
  const std::string db = dir.File("a.db");
  const auto r =
      RunDtgcal({"run", "--plan", Plan(), "--lat", "55.75", "--backend", "tcp:" + address,
                 "--operator", "tester", "--archive", db, "--session", "f"});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find(message_part), std::string::npos) << r.err;
  EXPECT_TRUE(HasEvent(db, "f", "fault", message_part));
  EXPECT_EQ(Archive(db, false).FindSession("f")->state, "failed");
  ExpectDeviceSafe(address);
}

TEST(EndToEnd, WrongPositionCodeStopsWithExit4AndGyroSafe) {
  // Move 1 brings the platform to 1B; its code then reads one slot off.
  ExpectHardwareStop("wrong-code:move=2", "position code");
}

TEST(EndToEnd, StuckMotorStopsWithExit4AndGyroSafe) {
  ExpectHardwareStop("stuck:move=3", "stalled");
}

TEST(EndToEnd, RotorStopStopsWithExit4AndGyroSafe) {
  // Device time 100 s: spin-up (30 s) and the 30 s settle of 1A are over, 1A is being sampled.
  ExpectHardwareStop("rotor-stop:at=100", "rotor");
}

TEST(EndToEnd, GarbledRepliesAreRetried) {
  ScratchDir dir;
  dir.Write("g.yaml", kGyroYaml);
  ChildProcess emulator({"emulator", "--tcp", "127.0.0.1:0", "--gyro", dir.File("g.yaml"),
                         "--faults", "garble:p=0.02:seed=5"});
  const std::string address = StartEmulator(emulator);
  const std::string db = dir.File("a.db");
  const auto r =
      RunDtgcal({"run", "--plan", Plan(), "--lat", "55.75", "--backend", "tcp:" + address,
                 "--operator", "tester", "--archive", db, "--session", "g"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(HasEvent(db, "g", "retry", "garbled"));
  EXPECT_EQ(CountSamples(db, "g").complete_samples, 8 * 6000);
  ExpectRecoversGyro(dir, db, "g");
}

TEST(EndToEnd, CtrlCLeavesTheGyroSafeAndTheSessionResumable) {
  ScratchDir dir;
  ChildProcess emulator({"emulator", "--tcp", "127.0.0.1:0", "--time-scale", "100"});
  const std::string address = StartEmulator(emulator);
  const std::string db = dir.File("a.db");
  ChildProcess run({"run", "--plan", Plan(), "--lat", "55.75", "--backend", "tcp:" + address,
                    "--operator", "tester", "--archive", db, "--session", "c"});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(30), 130);
  EXPECT_EQ(Archive(db, false).FindSession("c")->state, "interrupted");
  ExpectDeviceSafe(address);
}

TEST(EndToEnd, CertifyWithDefaultsStoresAResult) {
  ScratchDir dir;
  const auto r = RunDtgcal({"certify", "--seed", "1", "--backend", "sim", "--archive",
                            dir.File("A.db"), "--session", "main", "--json", dir.File("r.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Kx"), std::string::npos);
  Archive archive(dir.File("A.db"), false);
  const auto results = archive.Results(archive.FindSession("main")->id);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].method, "analytic");
  EXPECT_TRUE(FileExists(dir.File("r.json")));
  // A second certify of a complete session appends, never overwrites.
  const auto again = RunDtgcal({"certify", "--resume", "main", "--archive", dir.File("A.db")});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(archive.Results(archive.FindSession("main")->id).size(), 2u);
}

// A device far ahead of the wall clock: the first-order sim (about 10,000 device s per wall s
// here) at 5000x with 1200 s dwells, so a host that commits every 1 s chunk on its own (one fsync
// each) falls behind by more than the device's 600 s buffer where fsyncs are slow. Every
// planned sample must be stored once: 2 positions x 1200 s x 100 Hz, in 1 s rows of 100.
TEST(EndToEnd, FastSimDeviceNeverOutrunsTheArchive) {
  ScratchDir dir;
  dir.Write("two.yaml", R"(format: dtg-test-plan/1
name: two-long
sample_rate_hz: 100
dwell_s: 1200
settle_s: 30
base_azimuths_deg: [0]
repeats: 1
starts:
  - id: s1
    positions:
      - {label: 1A, theta_deg: 0, phi_deg: 0}
      - {label: 1C, theta_deg: 0, phi_deg: 180}
)");
  const std::string db = dir.File("a.db");
  const auto r = RunDtgcal({"run", "--seed", "1", "--plan", dir.File("two.yaml"), "--backend",
                            "sim", "--sim-model", "first-order", "--time-scale", "5000",
                            "--archive", db, "--session", "fast"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Archive archive(db, false);
  SqliteStatement q(archive.sqlite_db(),
                    "SELECT count(*), sum(c.count), count(DISTINCT c.first_seq), "
                    "max(c.first_seq + c.count) - min(c.first_seq) FROM sample_chunks c "
                    "JOIN measurements m ON m.id = c.measurement_id WHERE m.state = 'complete' "
                    "GROUP BY m.id ORDER BY m.id");
  int measurements = 0;
  while (q.Step()) {
    ++measurements;
    EXPECT_EQ(q.Int(0), 1200);    // one row per 1 s chunk
    EXPECT_EQ(q.Int(1), 120000);  // 1200 s x 100 Hz
    EXPECT_EQ(q.Int(2), 1200);    // no chunk stored twice
    EXPECT_EQ(q.Int(3), 120000);  // and the rows span exactly the samples: no gap, no overlap
  }
  EXPECT_EQ(measurements, 2);
}

// Default names have 1 s resolution: two certify runs in a row (each well under a second with a
// 10 s dwell at time scale max) must still both succeed, as two sessions with a result each.
TEST(EndToEnd, BackToBackCertifyRunsGetDistinctDefaultNames) {
  ScratchDir dir;
  std::string plan = ReadFile(Plan());
  plan.replace(plan.find("dwell_s: 60"), 11, "dwell_s: 10");
  plan.replace(plan.find("settle_s: 30"), 12, "settle_s: 5 ");
  dir.Write("short.yaml", plan);
  const std::string db = dir.File("A.db");
  for (int i = 0; i < 2; ++i) {
    const auto r = RunDtgcal({"certify", "--seed", "1", "--plan", dir.File("short.yaml"),
                              "--time-scale", "max", "--archive", db});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  Archive archive(db, false);
  const std::vector<SessionRecord> sessions = archive.Sessions();
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_NE(sessions[0].name, sessions[1].name);
  for (const SessionRecord& s : sessions) {
    EXPECT_EQ(s.name.rfind("certify-", 0), 0u) << s.name;
    EXPECT_EQ(s.state, "complete");
    EXPECT_EQ(archive.Results(s.id).size(), 1u) << s.name;
  }
  // Same second: the second is the first with -2 (otherwise both are plain time stamps).
  if (sessions[1].name.size() > sessions[0].name.size()) {
    EXPECT_EQ(sessions[1].name, sessions[0].name + "-2");
  }
}

// A real stand's base is turned by hand: the emulator with --manual-base answers STAND:BASE with
// -113, and the host asks the operator on the terminal. The plan visits base azimuths 0 and 90
// (8 positions each, 10 s dwell = 1000 samples): one Enter confirms 0 deg, then standard input
// ends at the prompt for 90 deg, so the run stops (exit 4) with exactly the 8 positions at 0 deg
// complete; the resume asks for 90 deg only and completes.
TEST(EndToEnd, ManualBaseAsksTheOperatorAndStopsResumablyWithoutOne) {
  ScratchDir dir;
  dir.Write("g.yaml", kGyroYaml);
  std::string plan = ReadFile(Plan());
  plan.replace(plan.find("dwell_s: 60"), 11, "dwell_s: 10");
  plan.replace(plan.find("settle_s: 30"), 12, "settle_s: 5 ");
  plan.replace(plan.find("base_azimuths_deg: [0]"), 22, "base_azimuths_deg: [0, 90]");
  dir.Write("two-az.yaml", plan);
  ChildProcess emulator(
      {"emulator", "--tcp", "127.0.0.1:0", "--gyro", dir.File("g.yaml"), "--manual-base"});
  const std::string backend = "tcp:" + StartEmulator(emulator);
  const std::string db = dir.File("a.db");
  const auto r = RunDtgcal({"run", "--plan", dir.File("two-az.yaml"), "--lat", "55.75", "--backend",
                            backend, "--operator", "tester", "--archive", db, "--session", "m"},
                           "\n");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("turn the stand's base to 0 deg azimuth, then press Enter"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("turn the stand's base to 90 deg azimuth, then press Enter"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("hw.no-operator"), std::string::npos) << r.err;
  EXPECT_TRUE(HasEvent(db, "m", "operator", "base turned to 0 deg azimuth"));
  EXPECT_FALSE(HasEvent(db, "m", "operator", "base turned to 90 deg azimuth"));
  EXPECT_TRUE(HasEvent(db, "m", "fault", "by hand to 90 deg"));
  EXPECT_EQ(Archive(db, false).FindSession("m")->state, "failed");
  EXPECT_EQ(CountSamples(db, "m").complete, 8);
  ExpectDeviceSafe(backend.substr(4));

  const auto resumed =
      RunDtgcal({"run", "--resume", "m", "--archive", db, "--backend", backend}, "\n");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(resumed.err.find("to 0 deg azimuth, then press Enter"), std::string::npos);
  EXPECT_TRUE(HasEvent(db, "m", "operator", "base turned to 90 deg azimuth"));
  const Counts c = CountSamples(db, "m");
  EXPECT_EQ(c.complete, 16);
  EXPECT_EQ(c.complete_samples, 16 * 1000);
}

TEST(EndToEnd, BadInputGivesExit2AndNoFiles) {
  ScratchDir dir;
  EXPECT_EQ(RunDtgcal({"run", "--plan", dir.File("missing.yaml"), "--archive", dir.File("a.db")})
                .exit_code,
            2);
  EXPECT_FALSE(FileExists(dir.File("a.db")));
  EXPECT_EQ(RunDtgcal({"run", "--backend", "bogus", "--archive", dir.File("b.db")}).exit_code, 2);
  EXPECT_EQ(RunDtgcal({"run", "--faults", "meteor:at=1", "--archive", dir.File("c.db")}).exit_code,
            2);
  EXPECT_EQ(RunDtgcal({"sessions", dir.File("none.db")}).exit_code, 2);
  EXPECT_EQ(RunDtgcal({"emulator", "--tcp", "10.0.0.1:5025"}).exit_code, 2);
  // A tcp backend with nothing listening: a link failure, exit 4.
  EXPECT_EQ(RunDtgcal({"run", "--lat", "55.75", "--backend", "tcp:127.0.0.1:1", "--operator",
                       "tester", "--archive", dir.File("d.db"), "--link-timeout", "1"})
                .exit_code,
            4);
}

}  // namespace
}  // namespace dtg::hw

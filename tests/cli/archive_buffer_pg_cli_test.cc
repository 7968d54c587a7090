// A stand keeps measuring when the network does not (issue 30, item 2): `dtgcal run` on a
// PostgreSQL archive whose server is stopped mid-session (pg_ctl stop -m fast on a cluster of
// the test's own, then started again). While the server is away the run writes into its local
// buffer and measures on; once the server answers it uploads the buffer and writes to the
// server again. A server still away at the session's end: exit 4 (archive.buffered) naming the
// buffer; `sessions` says where the samples are; after the restart a resume uploads the buffer,
// and nothing is stored or measured twice, also when the upload is repeated from a copy of the
// file as it was before the upload committed (what a kill -9 between the server's commit and
// the local removal leaves). Label pg; skipped, saying why, without PostgreSQL binaries.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/process_identity.h"
#include "dtg/hw/archive/sql_db.h"
#include "support/child_process.h"
#include "support/pg_own_cluster.h"
#include "support/test_support.h"
#include "support/two_start_plan.h"

namespace dtg {
namespace {

constexpr const char* kPlan = test::kTwoStartPlan;
constexpr int kPositions = test::kTwoStartPositions;
constexpr std::int64_t kPlannedSamples = test::kTwoStartPlannedSamples;

// Complete measurements in the archive; -1 while it cannot be read (the server away).
int CompleteMeasurements(const std::string& uri) {
  try {
    hw::Archive a(uri, hw::OpenMode::kReadOnly);
    int n = 0;
    for (const hw::SessionRecord& s : a.Sessions())
      for (const hw::PositionRecord& p : a.Positions(s.id))
        if (a.CompleteMeasurementOf(p.id)) ++n;
    return n;
  } catch (const dtg::Error&) {
    return -1;
  }
}

void WaitForCompleteMeasurements(const std::string& uri, int n, const std::string& err_file) {
  for (int i = 0; i < 1200 && CompleteMeasurements(uri) < n; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ASSERT_GE(CompleteMeasurements(uri), n) << test::ReadFile(err_file);
}

using test::SqlCount;

// Every planned position measured once (one measurement row, complete) with every planned
// sample once and in sequence; the database's own view agrees: each chunk follows the one before
// it, no chunk is stored twice, none points nowhere.
void ExpectEveryPositionMeasuredOnce(hw::Archive& archive, const hw::SessionRecord& s) {
  const std::vector<hw::PositionRecord> positions = archive.Positions(s.id);
  ASSERT_EQ(static_cast<int>(positions.size()), kPositions);
  for (const hw::PositionRecord& p : positions) {
    const std::vector<hw::MeasurementRecord> m = archive.Measurements(p.id);
    ASSERT_EQ(m.size(), 1u) << p.label << ": measured more than once";
    EXPECT_EQ(m[0].state, "complete") << p.label;
    const std::vector<hw::CurrentSample> samples = archive.Samples(m[0].id);
    ASSERT_EQ(static_cast<std::int64_t>(samples.size()), kPlannedSamples) << p.label;
    for (std::size_t k = 1; k < samples.size(); ++k)
      ASSERT_EQ(samples[k].seq, samples[k - 1].seq + 1) << p.label;
  }
  test::ExpectChunksChainedOnceEach(archive);
  EXPECT_EQ(SqlCount(archive, "SELECT coalesce(sum(count), 0) FROM sample_chunks"),
            kPositions * kPlannedSamples);
}

std::vector<hw::EventRecord> EventsOf(hw::Archive& a, std::int64_t session, const std::string& k) {
  std::vector<hw::EventRecord> out;
  for (const hw::EventRecord& e : a.Events(session))
    if (e.kind == k) out.push_back(e);
  return out;
}

int Mode(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<int>(st.st_mode & 0777) : -1;
}

// The buffers in `dir` (not the journal a write in progress has beside one).
std::vector<std::string> BufferFiles(const std::string& dir) {
  std::vector<std::string> out;
  if (!std::filesystem::exists(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".dtgbuf") out.push_back(e.path().string());
  return out;
}

// (a) The server away for 3 s in the middle: the run never stops. It ends with exit 0, every
// position measured once in one turn-on per start (the gyro was not stopped: no spin-up, no
// position measured again), its device time that of the same session run at the same time
// scale into a SQLite file meanwhile (within 5 %), and the writes of the outage uploaded once
// (one marker) with at least one whole measurement among them (the stand measured on).
TEST(ArchiveBuffer, AServerStoppedForSecondsMidSessionLosesNoStandTimeAndStoresEverySampleOnce) {
  test::ScratchDir d;
  test::OwnCluster cluster(d);
  if (cluster.uri().empty()) GTEST_SKIP() << "no PostgreSQL server binaries to start a cluster";
  const std::string plan = d.File("plan.yaml");
  std::ofstream(plan) << kPlan;
  // The default place of the buffer, under $XDG_STATE_HOME (inherited by the child).
  ::setenv("XDG_STATE_HOME", d.File("state").c_str(), 1);
  const std::string buffers = d.File("state") + "/dtgcal/buffers";
  const std::vector<std::string> common = {"--backend",    "sim", "--plan",    plan, "--seed", "2",
                                           "--time-scale", "30",  "--session", "cut"};
  std::vector<std::string> run_args = {"run", "--archive", cluster.uri()};
  std::vector<std::string> ref_args = {"run", "--archive", d.File("reference.db")};
  run_args.insert(run_args.end(), common.begin(), common.end());
  ref_args.insert(ref_args.end(), common.begin(), common.end());
  hw::test::ChildProcess reference(ref_args, d.File("reference.err"));
  hw::test::ChildProcess run(run_args, d.File("run.err"));
  WaitForCompleteMeasurements(cluster.uri(), 2, d.File("run.err"));
  ASSERT_EQ(cluster.Script("pause"), 0);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  EXPECT_EQ(Mode(buffers), 0700);
  ASSERT_EQ(BufferFiles(buffers).size(), 1u) << test::ReadFile(d.File("run.err"));
  EXPECT_EQ(Mode(BufferFiles(buffers)[0]), 0600);
  ASSERT_EQ(cluster.Script("resume"), 0);
  const int code = run.Wait(120);
  const std::string err = test::ReadFile(d.File("run.err"));
  EXPECT_EQ(code, 0) << err;
  EXPECT_NE(err.find("writing into the buffer"), std::string::npos) << err;
  EXPECT_NE(err.find("answers again"), std::string::npos) << err;
  EXPECT_EQ(reference.Wait(120), 0) << test::ReadFile(d.File("reference.err"));
  EXPECT_TRUE(BufferFiles(buffers).empty()) << "the uploaded buffer is removed";

  hw::Archive archive(cluster.uri(), hw::OpenMode::kReadOnly);
  const hw::SessionRecord s = archive.FindSession("cut").value();
  EXPECT_EQ(s.state, "complete");
  ExpectEveryPositionMeasuredOnce(archive, s);
  EXPECT_EQ(SqlCount(archive, "SELECT count(*) FROM turn_ons"), 2) << "one turn-on per start";
  EXPECT_TRUE(EventsOf(archive, s.id, "fault").empty());
  const std::vector<hw::EventRecord> markers = EventsOf(archive, s.id, "buffer-upload");
  ASSERT_EQ(markers.size(), 1u);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(markers[0].message, m,
                                std::regex("([0-9]+) measurements?, ([0-9]+) chunks?")))
      << markers[0].message;
  EXPECT_GE(std::stoi(m[1].str()), 1) << markers[0].message;
  EXPECT_GE(std::stoi(m[2].str()), 4) << markers[0].message;
  hw::Archive ref(d.File("reference.db"), hw::OpenMode::kReadOnly);
  const double reference_s = ref.FindSession("cut").value().actual_duration_s;
  EXPECT_NEAR(s.actual_duration_s, reference_s, 0.05 * reference_s);
  std::printf(
      "device time: %.1f s with the server away for 3 s, %.1f s without (SQLite), planned "
      "%.1f s; uploaded: %s\n",
      s.actual_duration_s, reference_s, s.planned_duration_s, markers[0].message.c_str());
}

// (b) The server stopped and still away when the session ends: exit 4, archive.buffered, naming
// the buffer and the resume; the file is 0600. Once the server is back `sessions` says where
// the samples are (this host:the file). (c) `archive upload` stores the buffer; the same file
// put back as it was before that upload (a kill -9 between the server's commit and the file's
// removal leaves exactly that file) is then uploaded by `run --resume`, which stores nothing
// twice (the marker), finds the session complete and measures nothing.
TEST(ArchiveBuffer, AServerAwayAtTheEndLeavesABufferThatTheResumeUploadsOnceEvenWhenRepeated) {
  test::ScratchDir d;
  test::OwnCluster cluster(d);
  if (cluster.uri().empty()) GTEST_SKIP() << "no PostgreSQL server binaries to start a cluster";
  const std::string plan = d.File("plan.yaml");
  std::ofstream(plan) << kPlan;
  const std::string buffers = d.File("buffers");
  {
    hw::test::ChildProcess run(
        {"run", "--backend", "sim", "--plan", plan, "--archive", cluster.uri(), "--session", "cut",
         "--seed", "2", "--time-scale", "50", "--buffer-dir", buffers},
        d.File("run.err"));
    WaitForCompleteMeasurements(cluster.uri(), 2, d.File("run.err"));
    ASSERT_EQ(cluster.Script("pause"), 0);
    EXPECT_EQ(run.Wait(120), 4) << test::ReadFile(d.File("run.err"));
  }
  const std::string err = test::ReadFile(d.File("run.err"));
  EXPECT_NE(err.find("[archive.buffered]"), std::string::npos) << err;
  EXPECT_NE(err.find("--resume cut"), std::string::npos) << err;
  ASSERT_EQ(BufferFiles(buffers).size(), 1u);
  const std::string buffer = BufferFiles(buffers)[0];
  EXPECT_NE(err.find(buffer), std::string::npos) << err;
  EXPECT_EQ(Mode(buffer), 0600);
  EXPECT_NE(buffer.find("/cut-"), std::string::npos) << "the file's name carries the session";

  ASSERT_EQ(cluster.Script("resume"), 0);
  const test::CommandResult list = test::RunDtgcal({"sessions", cluster.uri()});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find(" interrupted "), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("buffered: "), std::string::npos) << list.out;
  EXPECT_NE(list.out.find(hw::CurrentProcess().host + ":" + buffer), std::string::npos) << list.out;

  // A begin whose commit reached the server while its reply was lost: the server holds a row of
  // the first buffered measurement's position and turn-on, `measuring`, without samples. The
  // upload takes that row rather than making a second (each position keeps one measurement).
  {
    std::unique_ptr<hw::SqlDb> file = hw::OpenSqlDb(buffer, hw::OpenMode::kReadOnly);
    hw::Statement op(
        *file, "SELECT position, name FROM ops WHERE op = 'measurement' ORDER BY seq LIMIT 1");
    ASSERT_TRUE(op.Step()) << "the outage began no measurement";
    hw::Archive server(cluster.uri(), hw::OpenMode::kReadWrite);
    const hw::SessionRecord s = server.FindSession("cut").value();
    hw::Statement lost(server.db(),
                       "INSERT INTO measurements (position_id, turn_on_id, state, started_utc) "
                       "SELECT ?1, t.id, 'measuring', '2026-12-25T00:00:00Z' FROM turn_ons t "
                       "WHERE t.session_id = ?2 AND t.name = ?3");
    lost.Bind(1, op.Int(0)).Bind(2, s.id).Bind(3, op.Text(1)).Run();
    ASSERT_EQ(server.db().Changes(), 1) << "the buffered measurement's turn-on is on the server";
  }
  const std::string copy = d.File("before-upload.dtgbuf");
  std::filesystem::copy_file(buffer, copy);
  const test::CommandResult upload =
      test::RunDtgcal({"archive", "upload", buffer, "--archive", cluster.uri()});
  ASSERT_EQ(upload.exit_code, 0) << upload.err;
  EXPECT_NE(upload.out.find("the session is complete"), std::string::npos) << upload.out;
  EXPECT_FALSE(test::FileExists(buffer));
  std::int64_t chunks = 0, events = 0;
  {
    hw::Archive archive(cluster.uri(), hw::OpenMode::kReadOnly);
    chunks = SqlCount(archive, "SELECT count(*) FROM sample_chunks");
    events = SqlCount(archive, "SELECT count(*) FROM events");
  }

  std::filesystem::copy_file(copy, buffer);
  const test::CommandResult resume = test::RunDtgcal(
      {"run", "--resume", "cut", "--archive", cluster.uri(), "--buffer-dir", buffers});
  ASSERT_EQ(resume.exit_code, 0) << resume.err;
  EXPECT_NE(resume.err.find("stored by an earlier upload, not again"), std::string::npos)
      << resume.err;
  EXPECT_NE(resume.err.find("already complete"), std::string::npos) << resume.err;
  EXPECT_FALSE(test::FileExists(buffer));

  hw::Archive archive(cluster.uri(), hw::OpenMode::kReadOnly);
  const hw::SessionRecord s = archive.FindSession("cut").value();
  EXPECT_EQ(s.state, "complete");
  ExpectEveryPositionMeasuredOnce(archive, s);
  EXPECT_EQ(SqlCount(archive, "SELECT count(*) FROM sample_chunks"), chunks);
  EXPECT_EQ(SqlCount(archive, "SELECT count(*) FROM events"), events);
  EXPECT_EQ(EventsOf(archive, s.id, "buffer-upload").size(), 1u);
  EXPECT_EQ(SqlCount(archive, "SELECT count(*) FROM turn_ons"), 2);
  const std::vector<hw::EventRecord> runs = EventsOf(archive, s.id, "run");
  ASSERT_FALSE(runs.empty());
  EXPECT_EQ(runs.back().message.rfind("complete:", 0), 0u) << runs.back().message;
}

// Another process claimed the session while this one could not reach the server (as a resume
// on another host would): nothing is uploaded, the run measures on into its buffer and ends
// with archive.buffer-taken. A resume on this host later (nothing was measured meanwhile)
// uploads it.
TEST(ArchiveBuffer, ASessionClaimedElsewhereMeanwhileIsNotUploadedByTheBufferingRun) {
  test::ScratchDir d;
  test::OwnCluster cluster(d);
  if (cluster.uri().empty()) GTEST_SKIP() << "no PostgreSQL server binaries to start a cluster";
  const std::string plan = d.File("plan.yaml");
  std::ofstream(plan) << kPlan;
  const std::string buffers = d.File("buffers");
  {
    hw::test::ChildProcess run(
        {"run", "--backend", "sim", "--plan", plan, "--archive", cluster.uri(), "--session", "cut",
         "--seed", "3", "--time-scale", "50", "--buffer-dir", buffers},
        d.File("run.err"));
    WaitForCompleteMeasurements(cluster.uri(), 1, d.File("run.err"));
    {
      hw::Archive admin(cluster.uri(), hw::OpenMode::kReadWrite);
      admin.db().Exec("UPDATE session_owners SET host = 'another-stand', pid = 1");
    }
    ASSERT_EQ(cluster.Script("pause"), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ASSERT_EQ(cluster.Script("resume"), 0);
    EXPECT_EQ(run.Wait(120), 4) << test::ReadFile(d.File("run.err"));
  }
  const std::string err = test::ReadFile(d.File("run.err"));
  EXPECT_NE(err.find("[archive.buffer-taken]"), std::string::npos) << err;
  EXPECT_NE(err.find("another-stand"), std::string::npos) << err;
  ASSERT_EQ(BufferFiles(buffers).size(), 1u);
  {
    hw::Archive archive(cluster.uri(), hw::OpenMode::kReadOnly);
    const hw::SessionRecord s = archive.FindSession("cut").value();
    EXPECT_TRUE(EventsOf(archive, s.id, "buffer-upload").empty());
    EXPECT_LT(CompleteMeasurements(cluster.uri()), kPositions);
  }
  const test::CommandResult resume = test::RunDtgcal(
      {"run", "--resume", "cut", "--archive", cluster.uri(), "--buffer-dir", buffers});
  ASSERT_EQ(resume.exit_code, 0) << resume.err;
  hw::Archive archive(cluster.uri(), hw::OpenMode::kReadOnly);
  const hw::SessionRecord s = archive.FindSession("cut").value();
  EXPECT_EQ(s.state, "complete");
  ExpectEveryPositionMeasuredOnce(archive, s);
}

}  // namespace
}  // namespace dtg

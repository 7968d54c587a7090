// The archive's semantics, one suite run against each backend (issue 30, item 1): compiled into
// hw_archive_semantics_test with DTG_ARCHIVE_BACKEND "sqlite" (a file in a scratch directory) and
// into hw_archive_pg_test with "postgresql" (a fresh database on the test server, ctest label
// pg; skipped, saying why, when there is no server). Append-only tables are checked by writing
// SQL at the database directly: the refusal must come from the database, not from the program.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/export.h"
#include "dtg/hw/archive/sql_db.h"
#include "fake_rig.h"
#include "support/child_process.h"
#include "support/pg_test_db.h"
#include "support/test_support.h"

#ifndef DTG_ARCHIVE_BACKEND
#error "compile with -DDTG_ARCHIVE_BACKEND=\"sqlite\" or \"postgresql\""
#endif

namespace dtg::hw {
namespace {

// A fresh, empty archive location of the backend under test.
class ArchiveSemantics : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "postgresql") {
      pg_ = std::make_unique<dtg::test::PgTestDatabase>();
      if (!pg_->available()) GTEST_SKIP() << pg_->why();
      location_ = pg_->uri();
    } else {
      location_ = dir_.File("a.db");
    }
  }
  bool pg() const { return GetParam() == "postgresql"; }
  const std::string& location() const { return location_; }

  dtg::test::ScratchDir dir_;
  std::unique_ptr<dtg::test::PgTestDatabase> pg_;
  std::string location_;
};

std::vector<PositionRecord> TwoPositions() {
  PositionRecord a;
  a.seq = 0;
  a.start_id = "s1";
  a.label = "1A";
  a.planned_samples = 64;
  PositionRecord c = a;
  c.seq = 1;
  c.label = "1C";
  c.phi_deg = 180;
  return {a, c};
}

std::vector<CurrentSample> Samples(std::uint64_t first, int n, double jx) {
  std::vector<CurrentSample> out;
  for (int i = 0; i < n; ++i)
    out.push_back({first + static_cast<std::uint64_t>(i), 0.01 * i, jx + 1e-3 * (i % 4), -jx});
  return out;
}

std::int64_t CountOf(Archive& archive, const std::string& sql) {
  Statement q(archive.db(), sql);
  q.Step();
  return q.Int(0);
}

TEST_P(ArchiveSemantics, StoresChunksSupersedesAndExports) {
  Archive archive(location(), true);
  const std::int64_t id = archive.CreateSession(fake::TestSession("run1"), TwoPositions());
  const std::vector<PositionRecord> positions = archive.Positions(id);
  ASSERT_EQ(positions.size(), 2u);
  const std::string turn_on = archive.NewTurnOn(id, "s1");
  EXPECT_EQ(turn_on, "s1");
  EXPECT_EQ(archive.NewTurnOn(id, "s1"), "s1.2");
  for (const PositionRecord& p : positions) {
    const std::int64_t m = archive.BeginMeasurement(p.id, turn_on);
    archive.AppendChunk(m, Samples(0, 32, 0.1 * (p.seq + 1)));
    archive.AppendChunk(m, Samples(32, 32, 0.1 * (p.seq + 1)));
    archive.CompleteMeasurement(m);
  }
  const std::int64_t again = archive.BeginMeasurement(positions[0].id, "s1.2");
  archive.AppendChunk(again, Samples(100, 64, 0.5));
  archive.CompleteMeasurement(again);
  const std::vector<MeasurementRecord> ms = archive.Measurements(positions[0].id);
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_EQ(ms[0].state, "superseded");
  EXPECT_EQ(ms[1].state, "complete");
  EXPECT_EQ(ms[1].samples, 64);
  EXPECT_EQ(archive.Samples(again).front().seq, 100u);
  EXPECT_THROW(archive.BeginMeasurement(positions[0].id, "s9"), dtg::Error);  // no such turn-on
  // The one-statement read of every position with its measurements (the web view's progress) is
  // the per-position reads, and keeps a position without a measurement.
  const std::int64_t empty = archive.CreateSession(fake::TestSession("run2"), TwoPositions());
  for (const std::int64_t session : {id, empty}) {
    const std::vector<PositionMeasurements> all = archive.PositionsWithMeasurements(session);
    const std::vector<PositionRecord> each = archive.Positions(session);
    ASSERT_EQ(all.size(), each.size());
    for (std::size_t i = 0; i < all.size(); ++i) {
      EXPECT_EQ(all[i].position.id, each[i].id);
      EXPECT_EQ(all[i].position.label, each[i].label);
      EXPECT_EQ(all[i].position.planned_samples, each[i].planned_samples);
      const std::vector<MeasurementRecord> m = archive.Measurements(each[i].id);
      ASSERT_EQ(all[i].measurements.size(), m.size());
      for (std::size_t k = 0; k < m.size(); ++k) {
        EXPECT_EQ(all[i].measurements[k].id, m[k].id);
        EXPECT_EQ(all[i].measurements[k].state, m[k].state);
        EXPECT_EQ(all[i].measurements[k].samples, m[k].samples);
        EXPECT_EQ(all[i].measurements[k].turn_on, m[k].turn_on);
      }
    }
  }
  EXPECT_EQ(archive.PositionsWithMeasurements(id)[0].measurements.size(), 2u);
  EXPECT_TRUE(archive.PositionsWithMeasurements(empty)[1].measurements.empty());

  const ExportResult e = ExportSession(archive, "run1");
  ASSERT_EQ(e.set.rows.size(), 2u);
  EXPECT_EQ(e.set.rows[0].start, "s1.2");
  EXPECT_EQ(e.set.rows[0].gyro, "G1");
  EXPECT_NEAR(e.set.rows[0].J_mA(0), 0.5 + 1.5e-3, 1e-12);
  EXPECT_EQ(*e.set.rows[1].samples, 64);
  EXPECT_TRUE(e.missing.empty());
}

// Every double comes back bit for bit (PostgreSQL: 17 digits out, extra_float_digits in), so an
// export is the same on both backends.
TEST_P(ArchiveSemantics, DoublesAndBlobsRoundTripBitForBit) {
  Archive archive(location(), true);
  std::vector<PositionRecord> positions = TwoPositions();
  positions[0].theta_deg = 1.0 / 3.0;
  positions[0].phi_deg = 1e-300;    // (not -0.0: SQLite stores an integral REAL as an integer)
  positions[1].theta_deg = 5e-324;  // the smallest denormal
  positions[1].phi_deg = 179.99999999999997;
  const std::int64_t id = archive.CreateSession(fake::TestSession("d"), positions);
  const std::vector<PositionRecord> back = archive.Positions(id);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(std::memcmp(&back[i].theta_deg, &positions[i].theta_deg, 8), 0) << i;
    EXPECT_EQ(std::memcmp(&back[i].phi_deg, &positions[i].phi_deg, 8), 0) << i;
  }
  const std::int64_t m = archive.BeginMeasurement(back[0].id, archive.NewTurnOn(id, "s1"));
  std::vector<CurrentSample> samples = {{0, 0.1, std::numeric_limits<double>::max(), -1e-310},
                                        {1, 0.2, std::nextafter(1.0, 2.0), 0.0}};
  archive.AppendChunk(m, samples);
  const std::vector<CurrentSample> got = archive.Samples(m);
  ASSERT_EQ(got.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(std::memcmp(&got[i].t_s, &samples[i].t_s, 24), 0) << i;
}

TEST_P(ArchiveSemantics, OpenMeasurementsBecomeAbortedAndAreNotExported) {
  Archive archive(location(), true);
  const std::int64_t id = archive.CreateSession(fake::TestSession("run1"), TwoPositions());
  const std::vector<PositionRecord> positions = archive.Positions(id);
  const std::int64_t m = archive.BeginMeasurement(positions[0].id, archive.NewTurnOn(id, "s1"));
  archive.AppendChunk(m, Samples(0, 32, 0.1));
  EXPECT_EQ(archive.AbortOpenMeasurements(id), 1);
  EXPECT_EQ(archive.Measurements(positions[0].id)[0].state, "aborted");
  try {
    ExportSession(archive, "run1");
    FAIL() << "exported a session without a complete position";
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUnanswerable);
  }
}

// 250 samples in chunks of 100: rows of 100, 100 and 50; all or nothing when one collides.
TEST_P(ArchiveSemantics, AppendChunksStoresConsecutiveChunksAllOrNothing) {
  Archive archive(location(), true);
  const std::int64_t session = archive.CreateSession(fake::TestSession("run1"), TwoPositions());
  const std::int64_t m =
      archive.BeginMeasurement(archive.Positions(session)[0].id, archive.NewTurnOn(session, "s1"));
  archive.AppendChunks(m, Samples(1000, 250, 0.2), 100);
  Statement rows(archive.db(), "SELECT first_seq, count FROM sample_chunks ORDER BY first_seq");
  std::vector<std::pair<std::int64_t, std::int64_t>> got;
  while (rows.Step()) got.emplace_back(rows.Int(0), rows.Int(1));
  const std::vector<std::pair<std::int64_t, std::int64_t>> want = {
      {1000, 100}, {1100, 100}, {1200, 50}};
  EXPECT_EQ(got, want);
  EXPECT_EQ(archive.Samples(m).size(), 250u);
  EXPECT_THROW(archive.AppendChunks(m, Samples(0, 10, 0.2), 0), dtg::Error);
  // The second chunk of this call collides with a stored one (first_seq 1000): the first, new
  // one must not be stored either.
  EXPECT_THROW(archive.AppendChunks(m, Samples(900, 200, 0.1), 100), dtg::Error);
  EXPECT_EQ(CountOf(archive, "SELECT count(*) FROM sample_chunks"), 3);
  EXPECT_EQ(archive.Samples(m).size(), 250u);
}

TEST_P(ArchiveSemantics, ResultsPassportsLabsNumbersAndApprovalsAreAppendOnlyInTheDatabase) {
  Archive archive(location(), true);
  const std::int64_t id = archive.CreateSession(fake::TestSession("run1"), TwoPositions());
  const std::int64_t r1 = archive.AppendResult(id, "analytic", "{\"a\":1}");
  archive.AppendResult(id, "analytic", "{\"a\":2}");
  EXPECT_EQ(archive.AppendPassport("ST1", "m", "[]", "{\"v\":1}"), 1);
  EXPECT_EQ(archive.AppendPassport("ST1", "m", "[]", "{\"v\":2}"), 2);
  EXPECT_EQ(archive.AppendPassport("ST2", "m", "[]", "{}"), 1);
  EXPECT_EQ(archive.KeepLab("Lab", "name: Lab\n"), 1);
  archive.IssueCertificateNumber("L-", 4, r1, 1);
  ApprovalRecord a;
  a.number = a.base_number = "L-0001";
  a.result_id = r1;
  a.signatory = "Q";
  a.public_key = "k";
  a.signed_utc = "2026-01-01T00:00:00Z";
  a.manifest = "m";
  a.signature = "ed25519:x";
  a.html = std::string("<html>\0\xff", 8);  // bytes, not text: NUL and a non-UTF-8 byte
  a.json = "{}";
  a.dcc = "<dcc/>";
  archive.AppendApproval(a);
  EXPECT_THROW(archive.AppendApproval(a), dtg::Error);  // the same number again
  ASSERT_EQ(archive.Approvals().size(), 1u);
  EXPECT_EQ(archive.Approvals()[0].html, a.html);
  EXPECT_EQ(archive.Approvals()[0].pdf, "");

  std::vector<std::string> writes;
  for (const std::string table :
       {"results", "stand_passports", "labs", "certificate_numbers", "approvals"}) {
    writes.push_back("UPDATE " + table + " SET created_utc = 'x'");
    writes.push_back("DELETE FROM " + table);
    if (pg()) writes.push_back("TRUNCATE " + table + " CASCADE");
  }
  for (std::string& w : writes) {
    if (w.find("approvals SET created_utc") != std::string::npos)
      w = "UPDATE approvals SET signatory = 'x'";
    EXPECT_THROW(archive.db().Exec(w), dtg::Error) << w;
  }
  ASSERT_EQ(archive.Results(id).size(), 2u);
  EXPECT_EQ(archive.Results(id)[0].json, "{\"a\":1}");
  ASSERT_EQ(archive.Passports("ST1").size(), 2u);
  EXPECT_EQ(archive.CurrentPassport("ST1")->json, "{\"v\":2}");
  EXPECT_EQ(archive.Passports("").size(), 3u);
  EXPECT_EQ(archive.Passports("")[2].stand_serial, "ST2");  // by serial, then version
  EXPECT_EQ(archive.Labs().size(), 1u);
  EXPECT_EQ(archive.CertificateNumbers().size(), 1u);
  EXPECT_EQ(archive.Approvals().size(), 1u);
}

TEST_P(ArchiveSemantics, LabVersionsAndCertificateNumbers) {
  Archive archive(location(), true);
  EXPECT_FALSE(archive.CurrentLab().has_value());
  EXPECT_EQ(archive.KeepLab("Lab", "format: dtg-lab/1\nname: Lab\n"), 1);
  EXPECT_EQ(archive.KeepLab("Lab", "format: dtg-lab/1\nname: Lab\n"), 1);
  EXPECT_EQ(archive.KeepLab("Lab", "format: dtg-lab/1\nname: Lab 2\n"), 2);
  EXPECT_EQ(archive.CurrentLab()->yaml, "format: dtg-lab/1\nname: Lab 2\n");
  const std::int64_t id = archive.CreateSession(fake::TestSession("run1"), TwoPositions());
  const std::int64_t r1 = archive.AppendResult(id, "analytic", "{}");
  const std::int64_t r2 = archive.AppendResult(id, "analytic", "{}");
  EXPECT_EQ(archive.IssueCertificateNumber("L-", 4, r1, 2).number, "L-0001");
  EXPECT_EQ(archive.IssueCertificateNumber("L-", 4, r2, 2).number, "L-0002");
  EXPECT_EQ(archive.IssueCertificateNumber("L-", 4, r1, 2).number, "L-0001");
  EXPECT_EQ(archive.IssueCertificateNumber("M/", 6, r1, 2).number, "M/000001");
  ASSERT_EQ(archive.CertificateNumbers().size(), 3u);
  EXPECT_EQ(archive.CertificateNumbers()[1].result_id, r2);
  EXPECT_THROW(archive.db().Exec("INSERT INTO certificate_numbers (number, prefix, sequence, "
                                 "result_id, lab_version, created_utc) VALUES ('L-0001', 'L-', "
                                 "7, 1, 2, 'x')"),
               dtg::Error);
}

TEST_P(ArchiveSemantics, RefusesDuplicateSessionsAndForeignArchives) {
  {
    Archive archive(location(), true);
    archive.CreateSession(fake::TestSession("run1"), TwoPositions());
    EXPECT_THROW(archive.CreateSession(fake::TestSession("run1"), TwoPositions()), dtg::Error);
  }
  Archive reopened(location(), false);
  EXPECT_EQ(reopened.Sessions().size(), 1u);
  // Somebody else's database: refused as not an archive, and left as it was.
  std::string foreign;
  std::unique_ptr<dtg::test::PgTestDatabase> other;
  if (pg()) {
    other = std::make_unique<dtg::test::PgTestDatabase>();
    ASSERT_TRUE(other->available()) << other->why();
    PgDb(other->uri(), OpenMode::kReadWrite).Exec("CREATE TABLE inventory (item TEXT)");
    foreign = other->uri();
  } else {
    foreign = dir_.File("other.db");
    SqliteDb(foreign, OpenMode::kCreate).Exec("CREATE TABLE inventory (item TEXT)");
  }
  for (OpenMode mode : {OpenMode::kReadOnly, OpenMode::kReadWrite, OpenMode::kCreate}) {
    try {
      Archive bad(foreign, mode);
      ADD_FAILURE() << "a foreign database was opened as an archive";
    } catch (const dtg::Error& e) {
      EXPECT_EQ(e.id(), "archive.not-an-archive") << e.what();
      EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    }
  }
  std::unique_ptr<SqlDb> raw = OpenSqlDb(foreign, OpenMode::kReadOnly);
  EXPECT_EQ(raw->TableCount(), 1);
}

TEST_P(ArchiveSemantics, DefaultNamesGetTheFirstFreeSuffix) {
  Archive archive(location(), true);
  std::vector<std::string> names(3);
  for (std::string& name : names)
    archive.CreateSession(fake::TestSession("certify-T"), TwoPositions(), NameClash::kAddSuffix,
                          &name);
  EXPECT_EQ(names, (std::vector<std::string>{"certify-T", "certify-T-2", "certify-T-3"}));
  EXPECT_EQ(archive.Positions(archive.FindSession("certify-T-3")->id).size(), 2u);
  EXPECT_THROW(archive.CreateSession(fake::TestSession("certify-T-2"), TwoPositions()), dtg::Error);
  EXPECT_EQ(archive.Sessions().size(), 3u);
}

// A reader never writes: each writing method fails on a read-only connection.
TEST_P(ArchiveSemantics, AReadOnlyConnectionWritesNothing) {
  { Archive(location(), true).CreateSession(fake::TestSession("run1"), TwoPositions()); }
  Archive reader(location(), OpenMode::kReadOnly);
  EXPECT_EQ(reader.Sessions().size(), 1u);
  EXPECT_THROW(reader.AppendResult(reader.Sessions()[0].id, "analytic", "{}"), dtg::Error);
  EXPECT_THROW(reader.CreateSession(fake::TestSession("run2"), TwoPositions()), dtg::Error);
  EXPECT_EQ(Archive(location(), OpenMode::kReadOnly).Sessions().size(), 1u);
}

// A read snapshot (ReadSnapshot) sees one committed state across statements while another
// connection writes; after it, the reader sees the write.
TEST_P(ArchiveSemantics, AReadSnapshotSeesOneStateWhileAnotherConnectionWrites) {
  Archive writer(location(), true);
  const std::int64_t id = writer.CreateSession(fake::TestSession("run1"), TwoPositions());
  writer.AppendResult(id, "analytic", "{}");
  Archive reader(location(), OpenMode::kReadOnly);
  {
    ReadSnapshot snapshot(reader.db());
    EXPECT_EQ(reader.Results(id).size(), 1u);
    writer.AppendResult(id, "analytic", "{}");
    writer.CreateSession(fake::TestSession("run2"), TwoPositions());
    EXPECT_EQ(reader.Results(id).size(), 1u);
    EXPECT_EQ(reader.Sessions().size(), 1u);
  }
  EXPECT_EQ(reader.Results(id).size(), 2u);
  EXPECT_EQ(reader.Sessions().size(), 2u);
}

void SetOwner(Archive& archive, std::int64_t session, const ProcessIdentity& p) {
  Statement(archive.db(),
            "UPDATE session_owners SET pid = ?2, host = ?3, start_ticks = ?4, boot_id = ?5 "
            "WHERE session_id = ?1")
      .Bind(1, session)
      .Bind(2, p.pid)
      .Bind(3, p.host)
      .Bind(4, p.start_ticks)
      .Bind(5, p.boot_id)
      .Run();
}

std::int64_t DeadPid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

TEST_P(ArchiveSemantics, OwnershipOnThisHost) {
  Archive archive(location(), true);
  const std::int64_t id = archive.CreateSession(fake::TestSession("s"), fake::OnePosition());
  archive.SetSessionState(id, "running");
  EXPECT_EQ(archive.FindSession("s")->state, "running");
  ProcessIdentity dead = CurrentProcess();
  dead.pid = DeadPid();
  SetOwner(archive, id, dead);
  EXPECT_EQ(archive.FindSession("s")->state, "interrupted");
  EXPECT_TRUE(archive.FindSession("s")->orphaned);
  // A live process of this host owns it: a claim is refused, then allowed once it is gone.
  const pid_t other = fork();
  if (other == 0) {
    pause();
    _exit(0);
  }
  SetOwner(archive, id, ProcessOf(other));
  try {
    archive.ClaimSession(id);
    ADD_FAILURE() << "a session owned by a live process was claimed";
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.id(), "archive.session-busy");
  }
  kill(other, SIGKILL);
  waitpid(other, nullptr, 0);
  archive.ClaimSession(id);
  EXPECT_EQ(archive.Owner(id)->pid, static_cast<std::int64_t>(getpid()));
}

// An owner on another host cannot be checked by its pid. On PostgreSQL its connection's owner
// lock tells: held, the session runs (a claim is refused); gone (the process was killed, its
// connection closed), the session reads interrupted and can be claimed. A SQLite file has no
// such witness: the stored state stands and a claim is let through (docs/reliability.md).
TEST_P(ArchiveSemantics, OwnershipOnAnotherHost) {
  auto owner = std::make_unique<Archive>(location(), true);
  const std::int64_t id = owner->CreateSession(fake::TestSession("s"), fake::OnePosition());
  owner->SetSessionState(id, "running");
  ProcessIdentity remote = CurrentProcess();
  remote.host = "stand-7.invalid";
  remote.pid = 4242;
  SetOwner(*owner, id, remote);
  Archive other(location(), false);
  EXPECT_EQ(other.FindSession("s")->state, "running");
  if (pg()) {
    EXPECT_THROW(other.ClaimSession(id), dtg::Error);
    owner.reset();  // the owning process dies: its connection ends
    // The server drops a closed connection's locks as it notices: at once for a local socket.
    for (int i = 0; i < 100 && other.FindSession("s")->state == "running"; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(other.FindSession("s")->state, "interrupted");
    EXPECT_TRUE(other.FindSession("s")->orphaned);
  }
  other.ClaimSession(id);
  EXPECT_EQ(other.Owner(id)->host, CurrentProcess().host);
}

bool WaitRunning(const std::string& location, const std::string& name, bool pg) {
  for (int i = 0; i < 1000; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!pg && !dtg::test::FileExists(location)) continue;
    try {
      Archive archive(location, OpenMode::kReadOnly);
      const auto s = archive.FindSession(name);
      if (s && s->state == "running" && !archive.Events(s->id).empty()) return true;
    } catch (const dtg::Error&) {
      // the schema is being created
    }
  }
  return false;
}

// dtgcal run killed with SIGKILL mid-session: listed interrupted, and resumed to complete.
TEST_P(ArchiveSemantics, RunKilledWithSigkillReadsInterruptedAndResumes) {
  {
    test::ChildProcess run({"run", "--seed", "1", "--backend", "sim", "--time-scale", "4",
                            "--archive", location(), "--session", "k", "--sim-model",
                            "first-order"});
    ASSERT_TRUE(WaitRunning(location(), "k", pg()));
    run.Signal(SIGKILL);
    EXPECT_EQ(run.Wait(10), 128 + SIGKILL);
  }
  const dtg::test::CommandResult list = dtg::test::RunDtgcal({"sessions", location()});
  EXPECT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find(" interrupted "), std::string::npos) << list.out;
  const dtg::test::CommandResult r =
      dtg::test::RunDtgcal({"run", "--resume", "k", "--archive", location()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Archive archive(location(), OpenMode::kReadOnly);
  EXPECT_EQ(archive.FindSession("k")->state, "complete");
}

INSTANTIATE_TEST_SUITE_P(Backend, ArchiveSemantics, ::testing::Values(DTG_ARCHIVE_BACKEND));

}  // namespace
}  // namespace dtg::hw

// Many writers on one PostgreSQL archive (issue 30, item 3): eight `dtgcal run` processes, as from
// eight stands, write one archive at once. All complete, every planned sample is stored exactly
// once, the database's own checks pass afterwards (amcheck on every index, every foreign key
// and chunk sequence by query), and readers running during the writes (this process on one
// snapshot, and dtgcal sessions / export / history) see consistent data: within one snapshot a
// measurement's sample count and its stored samples agree, and every command exits 0.
// Label pg: needs the test server (scripts/pg_test_cluster.sh); skipped, saying why, without one.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <cstdlib>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/pg_db.h"
#include "support/pg_test_db.h"
#include "support/test_support.h"
#include "support/two_start_plan.h"

namespace dtg {
namespace {

constexpr const char* kPlan = test::kTwoStartPlan;
constexpr int kPositions = test::kTwoStartPositions;
constexpr std::int64_t kPlannedSamples = test::kTwoStartPlannedSamples;

using test::SqlCount;

TEST(ArchivePostgres, EightRunsAtOnceAllCompleteEverySampleOnceAndReadersSeeSnapshots) {
  test::PgTestDatabase pg;
  if (!pg.available()) GTEST_SKIP() << pg.why();
  test::ScratchDir d;
  const std::string plan = d.File("plan.yaml");
  std::ofstream(plan) << kPlan;
  constexpr int kWriters = 8;
  // The archive made first (as a lab's administrator would): the writers then only write.
  { hw::Archive(pg.uri(), true); }

  std::atomic<bool> writing{true};
  std::atomic<int> finished{0};
  std::vector<test::CommandResult> results(kWriters);
  std::vector<std::thread> writers;
  for (int i = 0; i < kWriters; ++i)
    writers.emplace_back([&, i] {
      results[i] = test::RunDtgcal({"run", "--backend", "sim", "--plan", plan, "--archive",
                                    pg.uri(), "--session", "stand" + std::to_string(i + 1),
                                    "--gyro-serial", "G" + std::to_string(i + 1), "--seed",
                                    std::to_string(i + 1), "--time-scale", "50"});
      ++finished;
    });

  // Readers while the writers write: in-process snapshots, and the commands.
  int snapshots = 0, measurements_seen = 0, commands = 0;
  std::vector<std::string> reader_failures;
  std::thread commands_reader([&] {
    while (writing) {
      for (const std::vector<std::string>& args :
           {std::vector<std::string>{"sessions", pg.uri()},
            std::vector<std::string>{"export", pg.uri(), "--session", "stand1", "--csv",
                                     d.File("e.csv")},
            std::vector<std::string>{"history", pg.uri(), "--gyro", "G2"}}) {
        const test::CommandResult r = test::RunDtgcal(args);
        ++commands;
        // export and history may find nothing complete yet (exit 3, export.empty or
        // history.no-result); never an error of the archive.
        if (r.exit_code != 0 && r.err.find("[archive.") != std::string::npos)
          reader_failures.push_back(args[0] + ": " + r.err);
      }
    }
  });
  hw::Archive reader(pg.uri(), hw::OpenMode::kReadOnly);
  while (writing) {
    {
      hw::ReadSnapshot snapshot(reader.db());
      for (const hw::SessionRecord& s : reader.Sessions())
        for (const hw::PositionRecord& p : reader.Positions(s.id))
          for (const hw::MeasurementRecord& m : reader.Measurements(p.id)) {
            // Two statements, one snapshot: chunks committed between them are not seen by
            // either.
            EXPECT_EQ(static_cast<std::int64_t>(reader.Samples(m.id).size()), m.samples)
                << s.name << " " << p.label;
            ++measurements_seen;
          }
      ++snapshots;
    }
    if (finished == kWriters) writing = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (std::thread& t : writers) t.join();
  commands_reader.join();
  for (int i = 0; i < kWriters; ++i) EXPECT_EQ(results[i].exit_code, 0) << results[i].err;
  EXPECT_TRUE(reader_failures.empty()) << reader_failures.front();
  EXPECT_GT(snapshots, 3);
  EXPECT_GT(measurements_seen, 0);
  EXPECT_GT(commands, 0);
  std::printf("readers during the writes: %d snapshots (%d measurements compared), %d commands\n",
              snapshots, measurements_seen, commands);

  hw::Archive archive(pg.uri(), hw::OpenMode::kReadOnly);
  const std::vector<hw::SessionRecord> sessions = archive.Sessions();
  ASSERT_EQ(static_cast<int>(sessions.size()), kWriters);
  for (const hw::SessionRecord& s : sessions) {
    EXPECT_EQ(s.state, "complete") << s.name;
    const std::vector<hw::PositionRecord> positions = archive.Positions(s.id);
    ASSERT_EQ(static_cast<int>(positions.size()), kPositions) << s.name;
    for (const hw::PositionRecord& p : positions) {
      EXPECT_EQ(p.planned_samples, kPlannedSamples);
      const std::vector<hw::MeasurementRecord> m = archive.Measurements(p.id);
      ASSERT_EQ(m.size(), 1u) << s.name << " " << p.label << ": measured more than once";
      EXPECT_EQ(m[0].state, "complete");
      const std::vector<hw::CurrentSample> samples = archive.Samples(m[0].id);
      ASSERT_EQ(static_cast<std::int64_t>(samples.size()), kPlannedSamples)
          << s.name << " " << p.label;
      for (std::size_t k = 1; k < samples.size(); ++k)
        ASSERT_EQ(samples[k].seq, samples[k - 1].seq + 1) << s.name << " " << p.label;
    }
  }
  // Integrity, by the database: each chunk follows the one before it, no row points nowhere.
  test::ExpectChunksChainedOnceEach(archive);
  // amcheck (PostgreSQL's contrib): every B-tree index of the archive is consistent with its
  // table.
  hw::PgDb admin(pg.uri(), hw::OpenMode::kReadWrite);
  admin.Exec("CREATE EXTENSION IF NOT EXISTS amcheck");
  hw::Statement indexes(admin,
                        "SELECT c.relname, bt_index_check(c.oid, true)::text FROM pg_index i "
                        "JOIN pg_class c ON c.oid = i.indexrelid JOIN pg_namespace n ON "
                        "n.oid = c.relnamespace WHERE n.nspname = current_schema()");
  int checked = 0;
  while (indexes.Step()) ++checked;  // a damaged index fails the statement (dtg::Error)
  EXPECT_GT(checked, 10);
}

}  // namespace
}  // namespace dtg

namespace dtg {
namespace {

// No server where the URI points: a clear error naming the database and the host, exit 4 (the
// machine's failure, like a stand that does not answer), never a crash; for readers and writers.
TEST(ArchivePostgres, AnUnreachableServerIsAClearErrorNamingHostAndDatabase) {
  test::ScratchDir d;
  const std::string uri = "postgresql://dtg@/labarchive?host=" + d.path() + "&connect_timeout=2";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"sessions", uri},
        std::vector<std::string>{"run", "--backend", "sim", "--archive", uri, "--session", "x"}}) {
    const test::CommandResult r = test::RunDtgcal(args);
    EXPECT_EQ(r.exit_code, 4) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("[archive.unreachable]"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("'labarchive'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(d.path()), std::string::npos) << r.err;
  }
}

// A password in the URI never reaches a message.
TEST(ArchivePostgres, MessagesNeverShowTheUrisPassword) {
  test::ScratchDir d;
  const test::CommandResult r = test::RunDtgcal(
      {"sessions", "postgresql://dtg:s3cret@/labarchive?host=" + d.path() + "&password=s3cret"});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(r.err.find("s3cret"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dtg

// Several writers on one archive (issue 29): eight `dtgcal certify` started at once on a new
// archive all complete, each position measured once, and SQLite's integrity check passes. Before,
// 23 of 24 pairs failed: a second creator hit `UNIQUE constraint failed: meta.key`, and a read
// left open while numbering a turn-on was refused at once ("database is locked") instead of
// waiting for the other writer.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>
#include <thread>
#include <vector>

#include "dtg/hw/archive/archive.h"
#include "support/test_support.h"

namespace dtg {
namespace {

std::string IntegrityCheck(const std::string& path) {
  sqlite3* db = nullptr;
  std::string out;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* q = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &q, nullptr) == SQLITE_OK)
      while (sqlite3_step(q) == SQLITE_ROW)
        out += reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
    sqlite3_finalize(q);
  }
  sqlite3_close(db);
  return out;
}

TEST(ArchiveConcurrency, EightCertifiesAtOnceAllCompleteAndNothingIsMeasuredTwice) {
  test::ScratchDir d;
  const std::string db = d.File("t.db");
  constexpr int kWriters = 8;
  std::vector<test::CommandResult> results(kWriters);
  std::vector<std::thread> writers;
  for (int i = 0; i < kWriters; ++i)
    writers.emplace_back([&, i] {
      results[i] = test::RunDtgcal(
          {"certify", "--backend", "sim", "--archive", db, "--seed", std::to_string(i + 1)});
    });
  for (std::thread& t : writers) t.join();
  for (int i = 0; i < kWriters; ++i) EXPECT_EQ(results[i].exit_code, 0) << results[i].err;

  hw::Archive archive(db, hw::OpenMode::kReadOnly);
  const std::vector<hw::SessionRecord> sessions = archive.Sessions();
  ASSERT_EQ(static_cast<int>(sessions.size()), kWriters);
  for (const hw::SessionRecord& s : sessions) {
    EXPECT_EQ(s.state, "complete") << s.name;
    EXPECT_EQ(archive.Results(s.id).size(), 1u) << s.name;
    const std::vector<hw::PositionRecord> positions = archive.Positions(s.id);
    EXPECT_EQ(positions.size(), 8u) << s.name;  // the seed's eight-position plan
    for (const hw::PositionRecord& p : positions) {
      const std::vector<hw::MeasurementRecord> m = archive.Measurements(p.id);
      ASSERT_EQ(m.size(), 1u) << s.name << " " << p.label << ": measured more than once";
      EXPECT_EQ(m[0].state, "complete");
    }
  }
  EXPECT_EQ(IntegrityCheck(db), "ok");
}

}  // namespace
}  // namespace dtg

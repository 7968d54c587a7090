// Several writers on one archive (issue 29): eight `dtgcal certify` started at once on a new
// archive all complete, each position measured once, and SQLite's integrity check passes. Before,
// 23 of 24 pairs failed: a second creator hit `UNIQUE constraint failed: meta.key`, and a read
// left open while numbering a turn-on was refused at once ("database is locked") instead of
// waiting for the other writer.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "dtg/hw/archive/archive.h"
#include "support/test_support.h"
#include "support/two_start_plan.h"
#include "support/write_lock_child.h"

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

// Two starts of four positions (phi 0, 90, 180, 270): each position has an opposite partner.
constexpr const char* kShortPlan = test::kTwoStartPlan;

bool Opposite(const hw::PositionRecord& a, const hw::PositionRecord& b) {
  return a.start_id == b.start_id && a.id != b.id && a.theta_deg == b.theta_deg &&
         std::fmod(std::abs(a.phi_deg - b.phi_deg), 360.0) == 180.0;
}

// Another program holds the write lock for longer than the 10 s every writer waits: the run
// stops with archive.busy (exit 4, a temporary condition) naming that program's process, and
// the resume measures only what was not committed complete, plus, by the resume rule
// (docs/cli.md, run), the complete opposite partner of a position measured again, which must
// share its turn-on. Nothing else is measured twice; every position ends with one complete
// measurement and the file passes SQLite's integrity check.
TEST(ArchiveConcurrency, ALockHeldMidSessionStopsItAsBusyAndTheResumeRemeasuresNothingComplete) {
  test::ScratchDir d;
  const std::string db = d.File("a.db");
  const std::string plan = d.File("plan.yaml");
  std::ofstream(plan) << kShortPlan;
  // About 6 device minutes at 50x: 7-8 s of wall time, so the lock lands mid-run.
  test::CommandResult first;
  std::thread run([&] {
    first = test::RunDtgcal({"run", "--backend", "sim", "--plan", plan, "--archive", db,
                             "--session", "c", "--seed", "5", "--time-scale", "50"});
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const pid_t holder = test::ChildHoldingTheWriteLock(db);
  run.join();
  ASSERT_GT(holder, 0);

  std::map<std::int64_t, std::int64_t> complete_before;  // position -> its measurement
  std::vector<hw::PositionRecord> positions;
  {
    hw::Archive archive(db, hw::OpenMode::kReadOnly);
    const std::int64_t session = archive.Sessions().at(0).id;
    positions = archive.Positions(session);
    for (const hw::PositionRecord& p : positions)
      for (const hw::MeasurementRecord& m : archive.Measurements(p.id))
        if (m.state == "complete") complete_before[p.id] = m.id;
  }
  test::StopChild(holder);

  EXPECT_EQ(first.exit_code, 4) << first.err;
  EXPECT_NE(first.err.find("[archive.busy]"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("by process " + std::to_string(holder)), std::string::npos) << first.err;
  ASSERT_GT(complete_before.size(), 0u) << "the lock came before any position was complete";
  ASSERT_LT(complete_before.size(), positions.size()) << "the lock came after the run";

  const test::CommandResult resume =
      test::RunDtgcal({"run", "--resume", "c", "--archive", db, "--backend", "sim"});
  ASSERT_EQ(resume.exit_code, 0) << resume.err;

  hw::Archive archive(db, hw::OpenMode::kReadOnly);
  std::set<std::int64_t> measured_in_resume;
  for (const hw::PositionRecord& p : positions) {
    int complete = 0;
    for (const hw::MeasurementRecord& m : archive.Measurements(p.id)) {
      if (m.state == "complete") {
        ++complete;
        if (!complete_before.count(p.id) || complete_before.at(p.id) != m.id)
          measured_in_resume.insert(p.id);
      }
    }
    EXPECT_EQ(complete, 1) << p.label;
  }
  for (const hw::PositionRecord& p : positions) {
    if (!complete_before.count(p.id)) {
      EXPECT_TRUE(measured_in_resume.count(p.id)) << p.label << " was never measured";
      continue;
    }
    if (!measured_in_resume.count(p.id)) continue;
    // Measured again although complete: only as the partner of one that was not complete.
    bool partner_incomplete = false;
    for (const hw::PositionRecord& q : positions)
      if (Opposite(p, q) && !complete_before.count(q.id)) partner_incomplete = true;
    EXPECT_TRUE(partner_incomplete) << p.label << " was complete and measured again";
  }
  EXPECT_EQ(IntegrityCheck(db), "ok");
}

}  // namespace
}  // namespace dtg

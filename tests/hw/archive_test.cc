// The session archive's SQLite file: durability settings, chunks in one commit (SQLite's own
// hooks), a foreign file, a full disk; batch-means uncertainties that stay honest for correlated
// noise. What both backends share is archive_semantics_test.cc, run against each.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "commit_counter.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/batch_means.h"
#include "dtg/hw/archive/export.h"
#include "dtg/hw/archive/sqlite_db.h"
#include "fake_rig.h"
#include "support/test_support.h"

namespace dtg::hw {
namespace {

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

TEST(Archive, UsesWalAndFullSync) {
  test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  SqliteStatement mode(archive.sqlite_db(), "PRAGMA journal_mode");
  ASSERT_TRUE(mode.Step());
  EXPECT_EQ(mode.Text(0), "wal");
  SqliteStatement sync(archive.sqlite_db(), "PRAGMA synchronous");
  ASSERT_TRUE(sync.Step());
  EXPECT_EQ(sync.Int(0), 2);  // FULL
}

// A new archive with one measurement open (of 1A, turn-on s1).
struct OpenMeasurement {
  test::ScratchDir dir;
  Archive archive{dir.File("a.db"), true};
  std::int64_t session = archive.CreateSession(fake::TestSession("run1"), TwoPositions());
  std::int64_t m =
      archive.BeginMeasurement(archive.Positions(session)[0].id, archive.NewTurnOn(session, "s1"));
};

// 250 samples in chunks of 100: rows of 100, 100 and 50, committed by one transaction.
TEST(Archive, AppendChunksStoresManyChunksInOneTransaction) {
  OpenMeasurement open;
  Archive& archive = open.archive;
  const std::int64_t m = open.m;
  probe::ChunkCommitCounter counter(archive.sqlite_db());
  archive.AppendChunks(m, Samples(1000, 250, 0.2), 100);
  EXPECT_EQ(counter.commits(), 1);
  EXPECT_EQ(counter.rows(), 3);
  SqliteStatement rows(archive.sqlite_db(),
                       "SELECT first_seq, count FROM sample_chunks ORDER BY first_seq");
  std::vector<std::pair<std::int64_t, std::int64_t>> got;
  while (rows.Step()) got.emplace_back(rows.Int(0), rows.Int(1));
  const std::vector<std::pair<std::int64_t, std::int64_t>> want = {
      {1000, 100}, {1100, 100}, {1200, 50}};
  EXPECT_EQ(got, want);
  const std::vector<CurrentSample> back = archive.Samples(m);
  ASSERT_EQ(back.size(), 250u);
  EXPECT_EQ(back.back().seq, 1249u);
  EXPECT_DOUBLE_EQ(back[249].Jx_mA, 0.2 + 1e-3 * (249 % 4));
  EXPECT_THROW(archive.AppendChunks(m, Samples(0, 10, 0.2), 0), dtg::Error);
}

TEST(Archive, RefusesDuplicateSessionsAndForeignFiles) {
  test::ScratchDir dir;
  {
    Archive archive(dir.File("a.db"), true);
    archive.CreateSession(fake::TestSession("run1"), TwoPositions());
    EXPECT_THROW(archive.CreateSession(fake::TestSession("run1"), TwoPositions()), dtg::Error);
  }
  Archive reopened(dir.File("a.db"), false);
  EXPECT_EQ(reopened.Sessions().size(), 1u);
  dir.Write("text.db", "this is not a database, just text that is long enough........");
  try {
    Archive bad(dir.File("text.db"), false);
    FAIL();
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
  }
  EXPECT_THROW(Archive(dir.File("missing.db"), false), dtg::Error);
}

// A full disk is the machine's failure, not bad input: exit 4 (hardware), and the chunk that did
// not fit is not stored. SQLite's max_page_count gives the same SQLITE_FULL as a full filesystem.
TEST(Archive, AFullDiskIsAHardwareFailureAndStoresNothingOfTheChunk) {
  test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  const std::int64_t id = archive.CreateSession(fake::TestSession("run1"), TwoPositions());
  archive.NewTurnOn(id, "s1");
  const std::int64_t m = archive.BeginMeasurement(archive.Positions(id)[0].id, "s1");
  SqliteStatement pages(archive.sqlite_db(), "PRAGMA page_count");
  ASSERT_TRUE(pages.Step());
  archive.db().Exec("PRAGMA max_page_count = " + std::to_string(pages.Int(0)));
  try {
    archive.AppendChunks(m, Samples(0, 20000, 1.0), 100);  // 480 kB: far more than fits
    FAIL() << "a chunk was stored on a full disk";
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kHardware);
    EXPECT_EQ(e.id(), "archive.disk-full");
  }
  EXPECT_TRUE(archive.Samples(m).empty());
}

// AR(1) noise x_k = a x_{k-1} + e_k: the variance of the mean of N samples is
// s_e^2 / (1 - a)^2 / N for N >> 1/(1 - a). Batch means must recover it; sd/sqrt(N) would be
// sqrt((1 - a)/(1 + a)) times too small (0.23 for a = 0.9).
TEST(BatchMeans, HonestForCorrelatedNoise) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> e(0.0, 1.0);
  const double a = 0.9;
  const int n = 6000;
  const double true_sigma = 1.0 / (1.0 - a) / std::sqrt(static_cast<double>(n));
  double sum_ratio2 = 0.0, sum_z2 = 0.0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x(n);
    double v = e(rng) / std::sqrt(1 - a * a);
    for (double& xi : x) xi = v = a * v + e(rng);
    const BatchMeanResult r = BatchMean(x, 16);
    sum_ratio2 += (r.sigma / true_sigma) * (r.sigma / true_sigma);
    sum_z2 += (r.mean / true_sigma) * (r.mean / true_sigma);
  }
  EXPECT_NEAR(std::sqrt(sum_ratio2 / trials), 1.0, 0.12);  // the sigma is the right size
  EXPECT_NEAR(std::sqrt(sum_z2 / trials), 1.0, 0.15);      // and the mean scatters by it
  EXPECT_THROW(BatchMean(std::vector<double>(31, 1.0), 16), dtg::Error);
}

}  // namespace
}  // namespace dtg::hw

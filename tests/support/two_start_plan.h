// The short plan of the archive's multi-process and server tests (archive_pg, archive_buffer_pg,
// archive_concurrency), and the database's own check of the chunks those tests store.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "dtg/hw/archive/archive.h"

namespace dtg::test {

// Two starts of four positions at 20 Hz, 4 s each: 8 positions of 80 planned samples.
inline constexpr const char* kTwoStartPlan = R"(format: dtg-test-plan/1
name: stands
sample_rate_hz: 20
dwell_s: 4
settle_s: 2
base_azimuths_deg: [0]
repeats: 1
starts:
  - id: s1
    positions:
      - {label: 1A, theta_deg: 0, phi_deg: 0}
      - {label: 1B, theta_deg: 0, phi_deg: 90}
      - {label: 1C, theta_deg: 0, phi_deg: 180}
      - {label: 1D, theta_deg: 0, phi_deg: 270}
  - id: s2
    positions:
      - {label: 2A, theta_deg: 90, phi_deg: 0}
      - {label: 2B, theta_deg: 90, phi_deg: 90}
      - {label: 2C, theta_deg: 90, phi_deg: 180}
      - {label: 2D, theta_deg: 90, phi_deg: 270}
)";
inline constexpr int kTwoStartPositions = 8;
inline constexpr std::int64_t kTwoStartPlannedSamples = 20 * 4;  // sample_rate_hz * dwell_s

// The first column of the first row of `sql` on the archive.
inline std::int64_t SqlCount(hw::Archive& a, const std::string& sql) {
  hw::Statement q(a.db(), sql);
  q.Step();
  return q.Int(0);
}

// By the database: each chunk follows the one before it in its measurement, no chunk is stored
// twice, none points at no measurement.
inline void ExpectChunksChainedOnceEach(hw::Archive& a) {
  EXPECT_EQ(SqlCount(a,
                     "SELECT count(*) FROM (SELECT first_seq, lag(first_seq + count) OVER "
                     "(PARTITION BY measurement_id ORDER BY first_seq) AS expected FROM "
                     "sample_chunks) c WHERE expected IS NOT NULL AND expected <> first_seq"),
            0);
  EXPECT_EQ(SqlCount(a, "SELECT count(*) FROM sample_chunks"),
            SqlCount(a, "SELECT count(DISTINCT (measurement_id, first_seq)) FROM sample_chunks"));
  EXPECT_EQ(SqlCount(a,
                     "SELECT count(*) FROM sample_chunks c LEFT JOIN measurements m ON m.id = "
                     "c.measurement_id WHERE m.id IS NULL"),
            0);
}

}  // namespace dtg::test

// Turn-on to turn-on repeatability of a gyro's history (dtg/report/gyro_history.h) against
// means and sample standard deviations worked out by hand.
#include <gtest/gtest.h>

#include "dtg/report/gyro_history.h"

namespace dtg::report {
namespace {

std::array<Estimate, 2> W0(double x, double y) {
  std::array<Estimate, 2> w0;
  w0[0].value = x;
  w0[1].value = y;
  w0[0].sigma = w0[1].sigma = 0.003;
  return w0;
}

HistoryEntry Entry(double kx, const std::map<std::string, std::array<Estimate, 2>>& drift) {
  HistoryEntry e;
  e.parameters["Kx"].value = kx;
  e.parameters["Kx"].sigma = 0.02;
  e.parameters["wh"].fitted = false;  // held: no measurement of the gyro
  e.drift = drift;
  return e;
}

TEST(Repeatability, MeanAndSampleStandardDeviationOverStartsAndResults) {
  const std::vector<HistoryEntry> entries = {
      Entry(74.90, {{"s1", W0(-1.10, -0.88)}, {"s2", W0(-1.12, -0.86)}}),
      Entry(74.94, {{"s1", W0(-1.14, -0.90)}, {"s2", W0(-1.08, -0.84)}})};
  const Repeatability r = RepeatabilityOf(entries);
  // w0x over the four starts: -1.10, -1.12, -1.14, -1.08: mean -1.11, deviations +-0.01, +-0.03,
  // sum of squares 0.002, sd sqrt(0.002 / 3) = 0.0258199.
  ASSERT_EQ(r.turn_on.size(), 2u);
  EXPECT_EQ(r.turn_on[0].name, "w0x");
  EXPECT_EQ(r.turn_on[0].n, 4);
  EXPECT_NEAR(r.turn_on[0].mean, -1.11, 1e-12);
  EXPECT_NEAR(*r.turn_on[0].sd, 0.0258199, 1e-7);
  // w0y: -0.88, -0.86, -0.90, -0.84: mean -0.87, the same deviations.
  EXPECT_NEAR(r.turn_on[1].mean, -0.87, 1e-12);
  EXPECT_NEAR(*r.turn_on[1].sd, 0.0258199, 1e-7);
  // Per start id (the seed's w0x1, w0x2): s1 -1.10, -1.14: mean -1.12, sd 0.04 / sqrt 2.
  ASSERT_EQ(r.by_start.size(), 2u);
  EXPECT_EQ(r.by_start[0].first, "s1");
  EXPECT_NEAR(r.by_start[0].second[0].mean, -1.12, 1e-12);
  EXPECT_NEAR(*r.by_start[0].second[0].sd, 0.0282843, 1e-7);
  EXPECT_NEAR(r.by_start[1].second[1].mean, -0.85, 1e-12);  // s2 w0y: -0.86, -0.84
  // Kx over the results: 74.90, 74.94; wh, held at 0 and not fitted, is no measurement.
  ASSERT_EQ(r.parameters.size(), 1u);
  EXPECT_NEAR(r.parameters[0].mean, 74.92, 1e-12);
  EXPECT_NEAR(*r.parameters[0].sd, 0.0282843, 1e-7);
  // One result of one start: a mean, no spread.
  const Repeatability one = RepeatabilityOf({Entry(74.9, {{"s1", W0(-1.1, -0.9)}})});
  EXPECT_EQ(one.turn_on[0].n, 1);
  EXPECT_FALSE(one.turn_on[0].sd.has_value());
}

}  // namespace
}  // namespace dtg::report

// The joint fit's column layout (joint/column_layout.h): the order written out by hand from the
// model's block layouts (K: Kx Kxy Kyx Ky; Wn: wgx wgy wkvx wkvy; w0: w0x w0y; angles: alpha
// beta gamma), the partition the observability analysis receives, and the per-gyro parameter
// block that GyroBlockResidual reads (K at 0, Wn at 4, wh at 8 when fitted, then the w0 pairs).
#include "dtg/estimators/joint/column_layout.h"

#include <gtest/gtest.h>

#include <utility>

namespace dtg {
namespace {

TEST(ColumnLayout, TwoGyrosWithThePassportEstimated) {
  const ColumnLayout c =
      MakeColumnLayout({{"A", {"s1", "s2"}}, {"B", {"s1"}}}, {"1A", "2A"}, false, true);
  // A: 4 + 4 + 2 x 2 = 12 columns, B: 4 + 4 + 2 = 10, then 2 x 3 angles.
  ASSERT_EQ(c.size(), 28);
  ASSERT_EQ(c.gyros.size(), 2u);
  EXPECT_EQ(c.gyros[0].begin, 0);
  EXPECT_EQ(c.gyros[0].scale, 0);
  EXPECT_EQ(c.gyros[0].gdrift, 4);
  EXPECT_EQ(c.gyros[0].wh, -1);
  EXPECT_EQ(c.gyros[0].w0, (std::vector<int>{8, 10}));
  EXPECT_EQ(c.gyros[0].end, 12);
  EXPECT_EQ(c.gyros[1].begin, 12);
  EXPECT_EQ(c.gyros[1].gdrift, 16);
  EXPECT_EQ(c.gyros[1].w0, (std::vector<int>{20}));
  EXPECT_EQ(c.gyros[1].end, 22);
  EXPECT_EQ(c.angles, (std::vector<int>{22, 25}));
  EXPECT_EQ(c.shared_begin, 22);
  EXPECT_EQ(c.shared_end, 28);
  // Several gyros: every gyro parameter is tagged by its gyro, a start by gyro and start.
  const std::vector<std::pair<int, const char*>> names = {
      {0, "Kx[A]"},      {1, "Kxy[A]"},     {2, "Kyx[A]"},     {3, "Ky[A]"},      {4, "wgx[A]"},
      {7, "wkvy[A]"},    {8, "w0x[A:s1]"},  {9, "w0y[A:s1]"},  {11, "w0y[A:s2]"}, {12, "Kx[B]"},
      {21, "w0y[B:s1]"}, {22, "alpha[1A]"}, {24, "gamma[1A]"}, {27, "gamma[2A]"}};
  for (const auto& [column, name] : names) EXPECT_EQ(c.Name(column), name) << column;

  const ArrowPartition p = c.Partition();
  EXPECT_EQ(p.local_columns, (std::vector<std::pair<int, int>>{{0, 12}, {12, 22}}));
  ASSERT_EQ(p.sub_blocks.size(), 2u);
  EXPECT_EQ(p.sub_blocks[0], (std::vector<std::pair<int, int>>{{8, 10}, {10, 12}}));
  EXPECT_EQ(p.sub_blocks[1], (std::vector<std::pair<int, int>>{{20, 22}}));
  EXPECT_EQ(p.shared_begin, 22);
  EXPECT_EQ(p.shared_end, 28);

  // Gyro B as one block: its 10 columns from 0, wh read from the held value.
  const double held_wh = 0.5;
  const GyroBlockLayout b = c.gyros[1].BlockLayout(&held_wh);
  EXPECT_EQ(b.size, 10);
  EXPECT_EQ(b.wh_offset, -1);
  EXPECT_EQ(b.w0_begin, 8);
  EXPECT_EQ(b.held_wh, &held_wh);
}

TEST(ColumnLayout, OneGyroWithWhFittedAndThePassportHeld) {
  const ColumnLayout c = MakeColumnLayout({{"gyro", {"s1", "s2"}}}, {"1A", "2A"}, true, false);
  // 4 + 4 + 1 + 2 x 2 columns, no angles.
  ASSERT_EQ(c.size(), 13);
  EXPECT_EQ(c.gyros[0].wh, 8);
  EXPECT_EQ(c.gyros[0].w0, (std::vector<int>{9, 11}));
  EXPECT_TRUE(c.angles.empty());
  EXPECT_EQ(c.shared_begin, 13);
  EXPECT_EQ(c.shared_end, 13);
  // One gyro: no gyro tag, a start by its name alone.
  EXPECT_EQ(c.Name(0), "Kx");
  EXPECT_EQ(c.Name(8), "wh");
  EXPECT_EQ(c.Name(9), "w0x[s1]");
  EXPECT_EQ(c.Name(12), "w0y[s2]");
  const GyroBlockLayout b = c.gyros[0].BlockLayout(nullptr);
  EXPECT_EQ(b.size, 13);
  EXPECT_EQ(b.wh_offset, 8);
  EXPECT_EQ(b.w0_begin, 9);
}

}  // namespace
}  // namespace dtg

// The raw-samples file (dtg/samples_csv.h) and its rate series (dtg/allan/rate_series.h): a round
// trip, errors that name the file and line, K applied as seed eq. 2 writes it.
#include <gtest/gtest.h>

#include "dtg/allan/allan_series.h"
#include "dtg/allan/rate_series.h"
#include "dtg/error.h"
#include "dtg/samples_csv.h"

namespace dtg {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseSamplesCsv(text, "raw.csv");
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    return e.id() + " " + e.what();
  }
  return "no error";
}

TEST(SamplesCsv, RoundTripsBlocksInTheirOrder) {
  std::vector<SampleBlock> blocks(2);
  blocks[0] = {"s1", "1A", {30.0, 30.01, 30.02}, {0.1, 0.125, -1e-7}, {2.0, 2.5, 3.0}, {}};
  blocks[1] = {"s1", "2B", {90.0, 90.01}, {7.0, 7.5}, {-0.3, 0.3}, {}};
  const std::string text = FormatSamplesCsv(blocks, "two visits\nof one start");
  EXPECT_EQ(text.rfind("# two visits\n# of one start\nstart,position,t_s,Jx_mA,Jy_mA\n", 0), 0u);
  const std::vector<SampleBlock> back = ParseSamplesCsv(text, "raw.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].position, "2B");
  EXPECT_EQ(back[0].Jx_mA, blocks[0].Jx_mA);
  EXPECT_EQ(back[0].t_s, blocks[0].t_s);
  EXPECT_EQ(back[1].Jy_mA, blocks[1].Jy_mA);
  EXPECT_EQ(back[0].line, (std::vector<int>{4, 5, 6}));
}

TEST(SamplesCsv, ColumnOrderIsFreeAndInterleavedBlocksAreSeparated) {
  const auto b = ParseSamplesCsv(
      "Jy_mA,Jx_mA,t_s,extra,position,start\n1,2,0,x,1A,s1\n3,4,0,x,2A,s1\n5,6,1,x,1A,s1\n",
      "raw.csv");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].Jx_mA, (std::vector<double>{2, 6}));
  EXPECT_EQ(b[0].Jy_mA, (std::vector<double>{1, 5}));
}

TEST(SamplesCsv, ErrorsNameFileAndLine) {
  EXPECT_NE(ErrorOf("start,position,t_s,Jx_mA\n").find("samples.missing-column raw.csv:1:1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start,position,t_s,Jx_mA,Jy_mA\ns1,1A,0,1,2\ns1,1A,0.5,abc,2\n")
                .find("samples.number raw.csv:3:11"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start,position,t_s,Jx_mA,Jy_mA\ns1,1A,1,1,2\ns1,1A,1,1,2\n")
                .find("samples.time-order raw.csv:3:7"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start,position,t_s,Jx_mA,Jy_mA\ns1,1A,1,1\n").find("samples.ragged raw.csv:2"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start,position,t_s,Jx_mA,Jy_mA\n").find("samples.empty"), std::string::npos);
  EXPECT_NE(ErrorOf("start,position,t_s,Jx_mA,Jy_mA\ns1,1A,1,1,2e5\n").find("samples.range"),
            std::string::npos);
}

TEST(RateSeries, AppliesKAsSeedEquationTwoAndFindsTheRate) {
  SampleBlock b{"s1", "1A", {0.0, 0.5, 1.0}, {1.0, 2.0, 3.0}, {10.0, 20.0, 40.0}, {}};
  Eigen::Matrix2d K;
  K << 75.0, 0.5, -0.25, 74.0;  // [[Kx, Kxy], [Kyx, Ky]]
  const auto s = allan::RateSeriesOf({b}, K, "raw.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].axis, "x");
  EXPECT_EQ(s[0].unit, "deg/h");
  EXPECT_DOUBLE_EQ(s[0].rate_hz, 2.0);
  EXPECT_DOUBLE_EQ(s[0].y[2], 75.0 * 3.0 + 0.5 * 40.0);
  EXPECT_DOUBLE_EQ(s[1].y[1], -0.25 * 2.0 + 74.0 * 20.0);
  const auto mA = allan::RateSeriesOf({b}, std::nullopt, "raw.csv");
  EXPECT_EQ(mA[1].unit, "mA");
  EXPECT_DOUBLE_EQ(mA[1].y[2], 40.0);
}

TEST(RateSeries, AGapIsRefusedAtItsLine) {
  const auto blocks = ParseSamplesCsv(
      "start,position,t_s,Jx_mA,Jy_mA\ns1,1A,0,1,1\ns1,1A,1,1,1\ns1,1A,2,1,1\ns1,1A,4,1,1\n"
      "s1,1A,5,1,1\n",
      "raw.csv");
  try {
    allan::RateSeriesOf(blocks, std::nullopt, "raw.csv");
    FAIL() << "a gap was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "allan.uneven");
    EXPECT_EQ(std::string(e.what()).rfind("raw.csv:5:1:", 0), 0u) << e.what();
  }
}

TEST(AllanSeries, TooShortIsUnanswerableAndSaysHowManyAreNeeded) {
  allan::RateSeries s;
  static_cast<allan::SeriesInfo&>(s) = {"s1", "1A", "x", "mA", 100.0};
  s.y.assign(15, 1.0);
  try {
    allan::AnalyseSeries(s, {}, "raw.csv");
    FAIL() << "15 samples were analysed";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 3);
    EXPECT_EQ(e.id(), "allan.too-short");
    EXPECT_NE(std::string(e.what()).find("start 's1', position '1A', axis x: 15 sample(s)"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("at least 16"), std::string::npos);
  }
}

}  // namespace
}  // namespace dtg

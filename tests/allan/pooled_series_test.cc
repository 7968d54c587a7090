// The pools of the series that are one process (pooled_series.h), the terms in datasheet units
// (datasheet_units.h), Kalibr's larger axis (kalibr_imu.h) and a dtg-allan/1 document read back
// (allan_json.h), each against numbers worked out here by hand.
#include "dtg/allan/pooled_series.h"

#include <gtest/gtest.h>

#include <cmath>

#include "allan_test_noise.h"
#include "dtg/allan/allan_json.h"
#include "dtg/allan/datasheet_units.h"
#include "dtg/allan/kalibr_imu.h"
#include "dtg/allan/rate_series.h"
#include "dtg/error.h"

namespace dtg::allan {
namespace {

constexpr double kPiHere = 3.14159265358979323846;

AllanPoint Point(long m, double rate_hz, double adev, double edf) {
  AllanPoint p;
  p.m = m;
  p.tau_s = static_cast<double>(m) / rate_hz;
  p.adev = adev;
  p.edf = edf;
  p.terms = 100;
  p.ci68 = {0.9 * adev, 1.1 * adev};
  p.ci95 = {0.8 * adev, 1.2 * adev};
  return p;
}

AllanSeries Series(const std::string& position, const std::string& axis, double rate_hz,
                   std::vector<AllanPoint> points) {
  AllanSeries s;
  s.start = "s1";
  s.position = position;
  s.axis = axis;
  s.unit = "deg/h";
  s.rate_hz = rate_hz;
  s.samples = 1000;
  s.points = std::move(points);
  s.terms = ReadNoiseTerms(s.points);
  s.bottom = FindBottom(s.points);
  return s;
}

TEST(PooledSeries, PoolsTheVariancesWeightedByTheirEdf) {
  // Two visits of axis x, one of axis y, one of axis x at another rate.
  const std::vector<AllanSeries> series = {
      Series("A", "x", 10.0, {Point(1, 10.0, 2.0, 40.0), Point(2, 10.0, 1.5, 20.0)}),
      Series("B", "x", 10.0002,
             {Point(1, 10.0002, 1.0, 60.0), Point(2, 10.0002, 1.0, 30.0),
              Point(4, 10.0002, 0.5, 10.0)}),
      Series("C", "y", 10.0, {Point(1, 10.0, 3.0, 40.0), Point(2, 10.0, 2.0, 20.0)}),
      Series("D", "x", 20.0, {Point(1, 20.0, 3.0, 40.0), Point(2, 20.0, 2.0, 20.0)}),
  };
  const std::vector<PooledSeries> pools = PoolSeries(series);
  ASSERT_EQ(pools.size(), 3u);
  const PooledSeries& x = pools[0];
  EXPECT_EQ(x.axis, "x");
  EXPECT_EQ(x.series, (std::vector<std::string>{"s1/A/x", "s1/B/x"}));
  EXPECT_EQ(x.samples, 2000u);
  EXPECT_DOUBLE_EQ(x.rate_hz, 10.0001);
  ASSERT_EQ(x.points.size(), 3u);
  // m = 1: (40 * 4 + 60 * 1) / 100 = 2.2; m = 2: (20 * 2.25 + 30 * 1) / 50 = 1.5; m = 4: B alone.
  EXPECT_NEAR(x.points[0].adev, std::sqrt(2.2), 1e-15);
  EXPECT_DOUBLE_EQ(x.points[0].edf, 100.0);
  EXPECT_EQ(x.points[0].series, 2u);
  EXPECT_EQ(x.points[0].terms, 200);
  EXPECT_NEAR(x.points[1].adev, std::sqrt(1.5), 1e-15);
  EXPECT_DOUBLE_EQ(x.points[1].edf, 50.0);
  EXPECT_DOUBLE_EQ(x.points[2].adev, 0.5);
  EXPECT_EQ(x.points[2].series, 1u);
  EXPECT_DOUBLE_EQ(x.points[2].tau_s, 4.0 / 10.0001);
  // The intervals are the pooled EDF's (chi2(100), not either series' 0.9 and 1.1).
  EXPECT_GT(x.points[0].ci68[0], 0.9 * x.points[0].adev);
  EXPECT_LT(x.points[0].ci68[1], 1.1 * x.points[0].adev);
  EXPECT_EQ(pools[1].axis, "y");
  EXPECT_EQ(pools[1].series, (std::vector<std::string>{"s1/C/y"}));
  EXPECT_DOUBLE_EQ(pools[2].rate_hz, 20.0);
}

TEST(PooledSeries, APoolOfOneIsItsSeriesCurve) {
  sim::NormalSource rng(5);
  RateSeries r;
  r.start = "s1";
  r.position = "1A";
  r.axis = "x";
  r.unit = "deg/h";
  r.rate_hz = 100.0;
  r.y = test::WhiteNoise(4096, 0.5, rng);
  const AllanSeries s = AnalyseSeries(r, AllanOptions{}, "test");
  const std::vector<PooledSeries> pools = PoolSeries({s});
  ASSERT_EQ(pools.size(), 1u);
  ASSERT_EQ(pools[0].points.size(), s.points.size());
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    EXPECT_NEAR(pools[0].points[k].adev, s.points[k].adev, 1e-15 * s.points[k].adev);
    EXPECT_DOUBLE_EQ(pools[0].points[k].ci68[1], s.points[k].ci68[1]);
  }
  for (std::size_t k = 0; k < s.terms.size(); ++k)
    EXPECT_NEAR(pools[0].terms[k].value, s.terms[k].value, 1e-14 * s.terms[k].value);
  EXPECT_FALSE(pools[0].homogeneity.p_value);  // one series: nothing to compare
}

TEST(PooledSeries, BartlettOfTwoVariances) {
  // nu = 10 each, s^2 = 1 and 4: pooled 2.5, M = 20 ln 2.5 - 10 ln 4, C = 1 + (0.2 - 0.05) / 3;
  // chi2(1)'s upper tail at T is erfc(sqrt(T / 2)).
  const double M = 20.0 * std::log(2.5) - 10.0 * std::log(4.0);
  const double T = M / (1.0 + 0.15 / 3.0);
  const std::optional<double> p = BartlettP({1.0, 4.0}, {10.0, 10.0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(*p, std::erfc(std::sqrt(T / 2.0)), 1e-12);
  EXPECT_NEAR(*BartlettP({2.0, 2.0, 2.0}, {5.0, 7.0, 9.0}), 1.0, 1e-12);  // equal: M = 0
  EXPECT_FALSE(BartlettP({2.0}, {5.0}));
  EXPECT_FALSE(BartlettP({0.0, 2.0}, {5.0, 5.0}));
}

TEST(DatasheetUnits, ConvertsByTheHoursSquareRoot) {
  std::vector<NoiseTerm> terms;
  for (const TermInfo& info : kTermTable) {
    NoiseTerm t;
    t.info = info;
    t.resolved = info.kind != TermKind::kBiasInstability;
    t.value = info.kind == TermKind::kAngleRandomWalk   ? 0.075  // deg/h*s^0.5
              : info.kind == TermKind::kBiasInstability ? 0.02   // deg/h
              : info.kind == TermKind::kRateRandomWalk  ? 0.004  // deg/h/s^0.5
                                                        : 1.0;
    t.ci68 = {0.9 * t.value, 1.1 * t.value};
    t.ci95 = {0.8 * t.value, 1.2 * t.value};
    terms.push_back(t);
  }
  EXPECT_FALSE(DatasheetOf(terms, "mA"));
  const DatasheetNoise d = *DatasheetOf(terms, "deg/h");
  // 0.075 deg/h*sqrt(s) = 0.075 deg/h * sqrt(h / 3600) = 0.075 / 60 deg/sqrt(h).
  EXPECT_NEAR(d.angle_random_walk_deg_rth.value, 0.00125, 1e-17);
  EXPECT_NEAR(d.angle_random_walk_deg_rth.ci68[1], 0.00125 * 1.1, 1e-17);
  // deg/sqrt(h) -> rad/s/sqrt(Hz): x pi/180 / 60.
  EXPECT_NEAR(d.angle_random_walk_rad_s_rthz.value, 0.00125 * kPiHere / 180.0 / 60.0, 1e-22);
  EXPECT_NEAR(d.angle_random_walk_rad_s_rthz.value, 3.6361026083215e-07, 1e-19);
  EXPECT_TRUE(d.angle_random_walk_rad_s_rthz.resolved);
  EXPECT_DOUBLE_EQ(d.bias_instability_deg_h.value, 0.02);
  EXPECT_FALSE(d.bias_instability_deg_h.resolved);
  // 0.004 deg/h/sqrt(s) = 0.004 deg/h / sqrt(h / 3600) = 0.24 deg/h/sqrt(h).
  EXPECT_NEAR(d.rate_random_walk_deg_h_rth.value, 0.24, 1e-15);
  EXPECT_NEAR(d.rate_random_walk_rad_s2_rthz.value, 0.004 * kPiHere / 180.0 / 3600.0, 1e-22);
  EXPECT_NEAR(d.rate_random_walk_rad_s2_rthz.ci95[0], 0.8 * 0.004 * kPiHere / 648000.0, 1e-22);
}

PooledSeries PoolWith(const std::string& axis, const std::string& unit, double arw, bool resolved,
                      std::size_t samples) {
  PooledSeries p;
  p.axis = axis;
  p.unit = unit;
  p.rate_hz = 100.0;
  p.samples = samples;
  NoiseTerm t;
  t.info = kTermTable[1];
  t.value = arw;
  t.resolved = resolved;
  p.terms.push_back(t);
  return p;
}

TEST(KalibrImu, LargerAxisThroughK) {
  // Currents of 0.001 and 0.002 mA*s^0.5 through K: rate x hypot(75 * 0.001, 1.5 * 0.002),
  // rate y hypot(-1.4 * 0.001, 74 * 0.002) = 0.14800662...: the larger.
  Eigen::Matrix2d K;
  K << 75.0, 1.5, -1.4, 74.0;
  const std::vector<PooledSeries> mA = {PoolWith("x", "mA", 0.001, true, 10),
                                        PoolWith("y", "mA", 0.002, false, 10),
                                        PoolWith("y", "mA", 9.0, true, 5)};  // fewer samples
  const std::optional<LargerAxisTerm> t = LargerAxisOf(mA, TermKind::kAngleRandomWalk, K);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->value_deg_h, std::hypot(-1.4 * 0.001, 74.0 * 0.002), 1e-16);
  EXPECT_TRUE(t->bound);  // y's is a bound
  EXPECT_FALSE(LargerAxisOf(mA, TermKind::kAngleRandomWalk, std::nullopt));
  EXPECT_FALSE(LargerAxisOf(mA, TermKind::kRateRandomWalk, K));
  // In deg/h: the larger axis as it is; one axis alone stands for both.
  const std::optional<LargerAxisTerm> rates =
      LargerAxisOf({PoolWith("x", "deg/h", 0.07, true, 10), PoolWith("y", "deg/h", 0.08, true, 10)},
                   TermKind::kAngleRandomWalk, std::nullopt);
  EXPECT_DOUBLE_EQ(rates->value_deg_h, 0.08);
  EXPECT_FALSE(rates->bound);
  EXPECT_DOUBLE_EQ(LargerAxisOf({PoolWith("y", "deg/h", 0.05, true, 10)},
                                TermKind::kAngleRandomWalk, std::nullopt)
                       ->value_deg_h,
                   0.05);
  try {
    KalibrKeysOfAnalysis(mA, "s.csv");
    ADD_FAILURE() << "no deg/h pool";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "allan.kalibr");
  }
}

TEST(AllanJson, ADocumentReadBackPoolsAsTheAnalysis) {
  sim::NormalSource rng(11);
  std::vector<AllanSeries> series;
  for (const char* position : {"1A", "1B", "1C"})
    for (const char* axis : {"x", "y"}) {
      RateSeries r;
      r.start = "s1";
      r.position = position;
      r.axis = axis;
      r.unit = "deg/h";
      r.rate_hz = 50.0;
      r.y = test::WhiteNoise(2000, 0.3, rng);
      const std::vector<double> walk = test::RandomWalk(2000, 0.01, rng);
      for (std::size_t i = 0; i < r.y.size(); ++i) r.y[i] += walk[i];
      series.push_back(AnalyseSeries(r, AllanOptions{}, "test"));
    }
  const nlohmann::json doc =
      nlohmann::json::parse(AllanJson(series, {"s.csv", "octave", ""}).dump());
  const std::vector<AllanSeries> back = SeriesFromAllanJson(doc, "a.json");
  const std::vector<PooledSeries> a = PoolSeries(series), b = PoolSeries(back);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].terms.size(), b[k].terms.size());
    for (std::size_t t = 0; t < a[k].terms.size(); ++t) {
      EXPECT_EQ(a[k].terms[t].value, b[k].terms[t].value);  // the same doubles
      EXPECT_EQ(a[k].terms[t].resolved, b[k].terms[t].resolved);
    }
    EXPECT_EQ(a[k].homogeneity.p_value, b[k].homogeneity.p_value);
    EXPECT_EQ(doc["pooled"][k]["terms"]["angle_random_walk"]["value"].get<double>(),
              a[k].terms[1].value);
  }
  nlohmann::json bad = doc;
  bad["series"][1]["points"][0]["edf"] = "many";
  try {
    SeriesFromAllanJson(bad, "a.json");
    ADD_FAILURE() << "a point without edf";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "allan.document");
    EXPECT_NE(std::string(e.what()).find("a.json: series[1].points[0].edf"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dtg::allan

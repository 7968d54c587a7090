// The allan workflow's request (dtg/allan/allan_run.h): each bad field is bad input naming it
// (request.<field>), and a series in memory is one block whose single current is axis x alone.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "dtg/allan/allan_run.h"
#include "dtg/error.h"
#include "support/request_errors.h"

namespace dtg::allan {
namespace {

using test::ExpectField;

// The request `edit` makes of `r`, validated: the error, or a failure when none.
Error ErrorOf(AllanRequest r, const std::function<void(AllanRequest&)>& edit) {
  edit(r);
  return test::ErrorOf([&] { r.Validate(); });
}

AllanRequest FileRequest() {
  AllanRequest r;
  r.samples = "raw.csv";
  return r;
}

AllanRequest SeriesRequest() {
  AllanRequest r;
  r.series = SampleSeries{{1.0, 2.0, 3.0}, {4.0, 5.0, 6.0}};
  r.rate_hz = 100.0;
  return r;
}

TEST(AllanRequest, GoodRequestsPass) {
  EXPECT_NO_THROW(FileRequest().Validate());
  EXPECT_NO_THROW(SeriesRequest().Validate());
  AllanRequest session = FileRequest();
  session.session = "run1";
  session.unit = "deg/h";  // K from the session's stored result
  EXPECT_NO_THROW(session.Validate());
}

TEST(AllanRequest, EachBadFieldIsNamed) {
  ExpectField(ErrorOf(FileRequest(), [](auto& r) { r.taus = "weekly"; }), "request.taus", "taus");
  ExpectField(ErrorOf(FileRequest(), [](auto& r) { r.unit = "rad/s"; }), "request.unit", "unit");
  ExpectField(ErrorOf(FileRequest(), [](auto& r) { r.samples.clear(); }), "request.samples",
              "samples");
  ExpectField(ErrorOf(FileRequest(), [](auto& r) { r.rate_hz = 10.0; }), "request.rate_hz",
              "rate_hz");
  ExpectField(ErrorOf(SeriesRequest(), [](auto& r) { r.rate_hz.reset(); }), "request.rate_hz",
              "rate_hz");
  ExpectField(ErrorOf(SeriesRequest(), [](auto& r) { r.rate_hz = -5.0; }), "request.rate_hz",
              "rate_hz");
  ExpectField(ErrorOf(SeriesRequest(), [](auto& r) { r.session = "run1"; }), "request.session",
              "session");
  ExpectField(ErrorOf(SeriesRequest(), [](auto& r) { r.positions = {"1A"}; }), "request.positions",
              "positions");
  ExpectField(ErrorOf(SeriesRequest(), [](auto& r) { r.series->Jy_mA.pop_back(); }),
              "request.samples", "samples");
  const Error nan = ErrorOf(SeriesRequest(), [](auto& r) {
    r.series->Jy_mA[1] = std::numeric_limits<double>::quiet_NaN();
  });
  ExpectField(nan, "samples.number", "samples");
  EXPECT_NE(std::string(nan.what()).find("samples[1]"), std::string::npos) << nan.what();
  // deg/h needs a K: on a file without a calibration, the remedy is the calibration.
  const Error deg = ErrorOf(FileRequest(), [](auto& r) { r.unit = "deg/h"; });
  ExpectField(deg, "allan.no-calibration", "unit");
  ASSERT_EQ(deg.facts().remedies.size(), 1u);
  EXPECT_EQ(deg.facts().remedies[0].field, "calibration");
}

TEST(AllanRequest, TheRateRangeIsOpenAtZero) {
  EXPECT_FALSE(kSeriesRateRange_hz.Contains(0.0));
  EXPECT_TRUE(kSeriesRateRange_hz.Contains(1e-3));
  EXPECT_FALSE(kSeriesRateRange_hz.Contains(std::numeric_limits<double>::infinity()));
}

TEST(AllanRequest, OneCurrentInMemoryIsAxisXAlone) {
  SampleSeries one;
  for (int i = 0; i < 32; ++i) one.Jx_mA.push_back(std::sin(0.3 * i));
  const AllanInput in = SeriesInput(one, 4.0);
  EXPECT_TRUE(in.x_only);
  ASSERT_EQ(in.blocks.size(), 1u);
  EXPECT_EQ(in.blocks[0].t_s[4], 1.0);  // sample i at i / rate
  AllanRequest r;
  const AllanRun run = RunAllan(in, r);
  ASSERT_EQ(run.series.size(), 1u);
  EXPECT_EQ(run.series[0].axis, "x");
  EXPECT_EQ(run.series[0].samples, 32u);
}

TEST(AllanOptions, AValueOutsideTheEnumerationIsNamed) {
  AllanOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.taus = static_cast<TauSelection>(7);
  try {
    o.Validate();
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "request.taus");
  }
}

}  // namespace
}  // namespace dtg::allan

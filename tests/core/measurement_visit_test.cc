// A measurements row and its stand visit (dtg/measurement_visit.h): the row at a visit carries the
// visit's place and nothing measured; the visit of a row takes the row's duration as its dwell.
#include <gtest/gtest.h>

#include "dtg/measurement_visit.h"

namespace dtg {
namespace {

StandVisit Visit3B() {
  StandVisit v;
  v.start_id = "s2";
  v.label = "3B";
  v.theta_deg = 90.0;
  v.phi_deg = 135.0;
  v.base_azimuth_deg = 45.0;
  v.dwell_s = 60.0;
  v.settle_s = 30.0;
  return v;
}

TEST(MeasurementVisit, RowAtAVisitHasItsPlaceAndNothingMeasured) {
  const MeasurementRow r = RowAt(Visit3B(), "g7");
  EXPECT_EQ(r.gyro, "g7");
  EXPECT_EQ(r.start, "s2");
  EXPECT_EQ(r.position, "3B");
  EXPECT_EQ(r.theta_deg, 90.0);
  EXPECT_EQ(r.phi_deg, 135.0);
  EXPECT_EQ(r.base_azimuth_deg, 45.0);
  EXPECT_EQ(r.J_mA, Eigen::Vector2d::Zero());
  EXPECT_FALSE(r.sigma_J_mA || r.samples || r.duration_s || r.t_start_s);
}

TEST(MeasurementVisit, VisitOfARowDwellsItsDurationAndRecordsNoSettle) {
  MeasurementRow r = RowAt(Visit3B(), "g7");
  StandVisit v = VisitOf(r);
  EXPECT_EQ(v.start_id, "s2");
  EXPECT_EQ(v.label, "3B");
  EXPECT_EQ(v.theta_deg, 90.0);
  EXPECT_EQ(v.phi_deg, 135.0);
  EXPECT_EQ(v.base_azimuth_deg, 45.0);
  EXPECT_EQ(v.dwell_s, 0.0);  // no duration column
  EXPECT_EQ(v.settle_s, 0.0);
  r.duration_s = 59.5;
  v = VisitOf(r);
  EXPECT_EQ(v.dwell_s, 59.5);
  EXPECT_EQ(v.settle_s, 0.0);
}

}  // namespace
}  // namespace dtg

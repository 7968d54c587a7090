// Several measurement files as one set (dtg/measurement_merge.h): starts and default gyros get
// their source's name, and what only the files together can contradict is refused naming the
// file and line of each side.
#include <gtest/gtest.h>

#include "dtg/error.h"
#include "dtg/measurement_merge.h"

namespace dtg {
namespace {

NamedSet Set(const std::string& name, const std::string& body, bool sigmas = false) {
  const std::string header = std::string("start,position,theta_deg,phi_deg,Jx_mA,Jy_mA") +
                             (sigmas ? ",sigma_Jx_mA,sigma_Jy_mA\n" : "\n");
  return {name, ParseMeasurementsCsv(header + body, name + ".csv")};
}

std::string IdOf(const std::vector<NamedSet>& sets, std::string* what) {
  try {
    MergeMeasurementSets(sets);
  } catch (const Error& e) {
    *what = e.what();
    return e.id();
  }
  return "";
}

TEST(MeasurementMerge, StartsAndDefaultGyrosTakeTheSourceName) {
  const MeasurementSet m =
      MergeMeasurementSets({Set("a", "s1,1A,0,0,0.1,0.2\n"), Set("b", "s1,1A,0,0,0.3,0.4\n")});
  ASSERT_EQ(m.rows.size(), 2u);
  EXPECT_EQ(m.rows[0].start, "a/s1");
  EXPECT_EQ(m.rows[1].start, "b/s1");
  EXPECT_EQ(m.rows[0].gyro, "a");
  EXPECT_EQ(m.rows[1].gyro, "b");
  EXPECT_EQ(m.source, "a.csv, b.csv");
}

TEST(MeasurementMerge, OneLabelTwoPositionsNamesBothFiles) {
  std::string what;
  EXPECT_EQ(IdOf({Set("a", "s1,1A,0,0,0.1,0.2\n"), Set("b", "s1,2B,0,0,0,0\ns1,1A,90,0,0.3,0.4\n")},
                 &what),
            "csv.label-angles");
  EXPECT_NE(what.find("b.csv:3"), std::string::npos) << what;
  EXPECT_NE(what.find("a.csv:2"), std::string::npos) << what;
}

TEST(MeasurementMerge, SigmasInOneFileOnlyAreRefused) {
  std::string what;
  EXPECT_EQ(IdOf({Set("a", "s1,1A,0,0,0.1,0.2\n"), Set("b", "s1,1A,0,0,0.1,0.2,1e-4,1e-4\n", true)},
                 &what),
            "csv.sigma");
  EXPECT_NE(what.find("b.csv"), std::string::npos) << what;
}

TEST(MeasurementMerge, DuplicateNamesAreRefused) {
  std::string what;
  EXPECT_EQ(IdOf({Set("a", "s1,1A,0,0,0.1,0.2\n"), Set("a", "s1,1A,0,0,0.1,0.2\n")}, &what),
            "request.duplicate-source");
}

}  // namespace
}  // namespace dtg

// The parameter table (dtg/parameters.h) against seed eq. 2 written out by hand:
//   w_x = w0x + wgx nx - wkvx ny + wh nx nz + Kx  Jx + Kxy Jy
//   w_y = w0y + wkvy nx + wgy ny + wh ny nz + Kyx Jx + Ky  Jy
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "dtg/calibration.h"
#include "dtg/dtg_model.h"
#include "dtg/parameters.h"

namespace dtg {
namespace {

GyroParameters Distinct() {
  GyroParameters p;
  p.scale_deg_h_mA = {71.0, 2.0, -3.0, 76.0};  // Kx, Kxy, Kyx, Ky
  p.gdrift_deg_h_g = {5.0, 7.0, 11.0, 13.0};   // wgx, wgy, wkvx, wkvy
  p.wh_deg_h_g2 = 17.0;
  return p;
}

TEST(ParameterTable, ContractNamesInContractOrder) {
  const char* expected[] = {"Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy", "wh"};
  ASSERT_EQ(kGyroParameterTable.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_STREQ(kGyroParameterTable[i].name, expected[i]);
  EXPECT_EQ(kSeedParameterCount, 8u);
  EXPECT_STREQ(kStartDriftTable[kW0x].name, "w0x");
  EXPECT_STREQ(kStartDriftTable[kW0y].name, "w0y");
}

TEST(ParameterTable, EveryBlockIndexHasOneEntryAndNamesAreUnique) {
  std::set<std::string> names;
  for (const ParameterInfo& p : kGyroParameterTable) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_EQ(&GyroParameterAt(p.block, p.index), &p) << p.name;
    EXPECT_EQ(FindGyroParameter(p.name), &p);
    EXPECT_STREQ(UnitOfParameter(p.name), p.unit);
  }
  EXPECT_EQ(FindGyroParameter("nonsense"), nullptr);
  EXPECT_STREQ(UnitOfParameter("w0x[s1]"), "deg/h");
}

TEST(ParameterTable, ModelMatricesAreSeedEquationTwo) {
  const GyroParameters p = Distinct();
  Eigen::Matrix2d K, Wn;
  K << 71.0, 2.0, -3.0, 76.0;   // [[Kx, Kxy], [Kyx, Ky]]
  Wn << 5.0, -11.0, 13.0, 7.0;  // [[wgx, -wkvx], [wkvy, wgy]]
  EXPECT_EQ(p.K(), K);
  EXPECT_EQ(p.Wn(), Wn);
  GyroParameters q;
  q.SetK(K);
  q.SetWn(Wn);
  EXPECT_EQ(q.scale_deg_h_mA, p.scale_deg_h_mA);
  EXPECT_EQ(q.gdrift_deg_h_g, p.gdrift_deg_h_g);
}

TEST(ParameterTable, ValueReadsEachNamedParameter) {
  GyroParameters p = Distinct();
  const double by_name[] = {71.0, 76.0, 2.0, -3.0, 5.0, 7.0, 11.0, 13.0, 17.0};
  for (std::size_t i = 0; i < kGyroParameterCount; ++i)
    EXPECT_EQ(p.Value(kGyroParameterTable[i]), by_name[i]) << kGyroParameterTable[i].name;
  p.Value(*FindGyroParameter("wkvx")) = -1.0;
  EXPECT_EQ(p.gdrift_deg_h_g[kWkvx], -1.0);
}

TEST(ParameterTable, GDependentDriftByHand) {
  const GyroParameters p = Distinct();
  const Eigen::Vector3d n(0.3, -0.4, 0.866);
  const Eigen::Vector2d d = GDependentDrift(p.gdrift_deg_h_g.data(), p.wh_deg_h_g2, n);
  EXPECT_DOUBLE_EQ(d(0), 5.0 * 0.3 - 11.0 * -0.4 + 17.0 * 0.3 * 0.866);
  EXPECT_DOUBLE_EQ(d(1), 13.0 * 0.3 + 7.0 * -0.4 + 17.0 * -0.4 * 0.866);
}

}  // namespace
}  // namespace dtg

// The reference numbers of docs/physics.md section 5 and 7, recomputed here from the formulas.
#include <gtest/gtest.h>
#include <GeographicLib/Constants.hpp>

#include "dtg/dtg_model.h"
#include "dtg/error.h"
#include "dtg/rotations.h"
#include "dtg/site.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg {
namespace {

TEST(Rotations, ElementaryMatricesArePassive) {
  // A frame turned +90 deg about z sees the old x axis at -90 deg: x_new = R3 x_old gives (0,-1,0).
  const Eigen::Vector3d x = R3(kPi / 2) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x(0), 0.0, 1e-15);
  EXPECT_NEAR(x(1), -1.0, 1e-15);
  // R1(a) row 2 = (0, c, s); R2(a) row 1 = (c, 0, -s) (docs/physics.md section 5, element by
  // element).
  const double a = 0.3;
  EXPECT_DOUBLE_EQ(R1(a)(1, 2), std::sin(a));
  EXPECT_DOUBLE_EQ(R2(a)(0, 2), -std::sin(a));
  EXPECT_DOUBLE_EQ(R3(a)(1, 0), -std::sin(a));
  EXPECT_TRUE((R1(a) * R1(-a)).isIdentity(1e-15));
}

TEST(Rotations, OrientationAnglesInvertOrientationError) {
  const Eigen::Vector3d abg(0.1, -0.2, 0.3);
  const Eigen::Vector3d back = OrientationAngles(OrientationError(abg(0), abg(1), abg(2)));
  EXPECT_TRUE(back.isApprox(abg, 1e-14));
}

TEST(Site, EarthRateAt5575MatchesModelMd) {
  const Site s = MakeSite(55.75, 0.0);
  EXPECT_NEAR(s.EarthRateHorizontal_deg_h(), 8.4652, 5e-5);  // docs/physics.md section 14 (checked)
  EXPECT_NEAR(s.EarthRateVertical_deg_h(), 12.4328, 5e-5);
}

// docs/physics.md gives W = 7.292115e-5 rad/s "= 15.0410686 deg/h"; the two do not
// agree: 7.292115e-5 rad/s is 15.0410669 deg/h, and 15.0410686 deg/h is the IERS sidereal
// rate 7.2921158553e-5. We follow GeographicLib's WGS84_omega() as docs/physics.md says; the
// difference is 1.1e-7 relative.
TEST(Site, EarthRateIsGeographicLibWgs84Omega) {
  EXPECT_DOUBLE_EQ(kEarthRate_rad_s, GeographicLib::Constants::WGS84_omega());
  EXPECT_NEAR(kEarthRate_deg_h, 15.0410669, 1e-7);
  EXPECT_NEAR(7.2921158553e-5 * kRadPerSToDegPerH, 15.0410686, 1e-7);
}

TEST(Site, NormalGravityMatchesModelMd) {
  EXPECT_NEAR(MakeSite(55.75, 150.0).g_mps2, 9.815246, 1e-6);
  EXPECT_DOUBLE_EQ(MakeSite(55.75, 150.0, 9.82).g_mps2, 9.82);
}

TEST(Site, LatitudeAsDecimalOrDms) {
  EXPECT_DOUBLE_EQ(ParseLatitudeDeg("55.75", "t"), 55.75);
  EXPECT_NEAR(ParseLatitudeDeg("55d45'00\"N", "t"), 55.75, 1e-12);
  EXPECT_NEAR(ParseLatitudeDeg("55d45'30\"N", "t"), 55.0 + 45.0 / 60 + 30.0 / 3600, 1e-12);
  EXPECT_NEAR(ParseLatitudeDeg("33d52'S", "t"), -(33.0 + 52.0 / 60), 1e-12);
  EXPECT_THROW(ParseLatitudeDeg("37d E", "t"), Error);
  EXPECT_THROW(ParseLatitudeDeg("north", "t"), Error);
  EXPECT_THROW(MakeSite(91.0, 0.0), Error);
  EXPECT_THROW(MakeSite(std::nan(""), 0.0), Error);
}

// Table 3: a base turned by psi about the vertical is the orientation error E = A R3(psi) A^T
// in every position: gamma = psi in group 1; beta, alpha, -beta, -alpha in 2A..2D.
TEST(Table3, TurnedBaseIsOrientationErrorPerPosition) {
  const double psi = 10.75 * kDegToRad;
  struct Row {
    double theta, phi, alpha, beta, gamma;
  };
  const Row rows[] = {{0, 0, 0, 0, 10.75},     {0, 90, 0, 0, 10.75},   {0, 180, 0, 0, 10.75},
                      {0, 270, 0, 0, 10.75},   {90, 0, 0, 10.75, 0},   {90, 90, 10.75, 0, 0},
                      {90, 180, 0, -10.75, 0}, {90, 270, -10.75, 0, 0}};
  for (const Row& r : rows) {
    const Mat3<double> A = SetPosition(r.theta * kDegToRad, r.phi * kDegToRad);
    const Mat3<double> E = A * R3(psi) * A.transpose();
    const Eigen::Vector3d abg = OrientationAngles(E) * kRadToDeg;
    EXPECT_NEAR(abg(0), r.alpha, 1e-12) << "theta " << r.theta << " phi " << r.phi;
    EXPECT_NEAR(abg(1), r.beta, 1e-12) << "theta " << r.theta << " phi " << r.phi;
    EXPECT_NEAR(abg(2), r.gamma, 1e-12) << "theta " << r.theta << " phi " << r.phi;
    // And the equivalent At agrees with the turned base exactly.
    EXPECT_TRUE((E * A).isApprox(A * R3(psi), 1e-14));
  }
}

// Ideal stand (docs/physics.md section 10): group 1 w = w_r (sin phi, cos phi), n = 0; group 2
// w = w_b (sin phi, cos phi), n = (sin phi, cos phi).
TEST(Geometry, IdealGroupsMatchModelMd) {
  const Site s = MakeSite(55.75, 0.0);
  for (double phi_deg : {0.0, 90.0, 180.0, 270.0}) {
    const double phi = phi_deg * kDegToRad;
    const CaseInputs<double> g1 = CaseInputsOf(SetPosition(0.0, phi), s.EarthRate_g_deg_h());
    EXPECT_NEAR(g1.w_c_deg_h(0), s.EarthRateHorizontal_deg_h() * std::sin(phi), 1e-12);
    EXPECT_NEAR(g1.w_c_deg_h(1), s.EarthRateHorizontal_deg_h() * std::cos(phi), 1e-12);
    EXPECT_NEAR(g1.n_c_g.head<2>().norm(), 0.0, 1e-15);
    const CaseInputs<double> g2 = CaseInputsOf(SetPosition(kPi / 2, phi), s.EarthRate_g_deg_h());
    EXPECT_NEAR(g2.w_c_deg_h(0), s.EarthRateVertical_deg_h() * std::sin(phi), 1e-12);
    EXPECT_NEAR(g2.w_c_deg_h(1), s.EarthRateVertical_deg_h() * std::cos(phi), 1e-12);
    EXPECT_NEAR(g2.n_c_g(0), std::sin(phi), 1e-15);
    EXPECT_NEAR(g2.n_c_g(1), std::cos(phi), 1e-15);
  }
}

// docs/physics.md section 14: currents of the Table 2 gyro on the ideal stand at 55.75 deg, with
// the Table 2 one-start drifts (group 1: w0 = (-1.101, -0.881), group 2: (-1.105, -0.867)).
TEST(Table2, CurrentsAt1Aand2A) {
  const Site s = MakeSite(55.75, 0.0);
  const GyroParameters g = test::Table2Gyro();
  const double w0_1[2] = {-1.101, -0.881}, w0_2[2] = {-1.105, -0.867};
  const Eigen::Vector2d J1A =
      PredictCurrents_mA(g.scale_deg_h_mA.data(), g.gdrift_deg_h_g.data(), 0.0, w0_1,
                         CaseInputsOf(SetPosition(0.0, 0.0), s.EarthRate_g_deg_h()));
  const Eigen::Vector2d J2A =
      PredictCurrents_mA(g.scale_deg_h_mA.data(), g.gdrift_deg_h_g.data(), 0.0, w0_2,
                         CaseInputsOf(SetPosition(kPi / 2, 0.0), s.EarthRate_g_deg_h()));
  EXPECT_NEAR(J1A(0), 0.01217, 5e-6);
  EXPECT_NEAR(J1A(1), 0.12579, 5e-6);
  EXPECT_NEAR(J2A(0), 0.01544, 5e-6);
  EXPECT_NEAR(J2A(1), 0.15116, 5e-6);
}

// The predicted currents satisfy seed eq. 2 (RateResidual = 0), including the wh term.
TEST(Model, PredictedCurrentsNullTheRateEquation) {
  GyroParameters g = test::Table2Gyro();
  g.wh_deg_h_g2 = 0.37;
  const double w0[2] = {0.2, -0.4};
  const Site s = MakeSite(40.0, 0.0);
  const CaseInputs<double> in =
      CaseInputsOf(CaseFromGeo(0.8, 0.3, 0.1, 0.01, -0.02, 0.03), s.EarthRate_g_deg_h());
  const Eigen::Vector2d J =
      PredictCurrents_mA(g.scale_deg_h_mA.data(), g.gdrift_deg_h_g.data(), g.wh_deg_h_g2, w0, in);
  const Eigen::Vector2d r = RateResidual_deg_h(g.scale_deg_h_mA.data(), g.gdrift_deg_h_g.data(),
                                               g.wh_deg_h_g2, w0, in, J);
  EXPECT_LT(r.norm(), 1e-13);
  // Hand check of the x equation's g terms at this position.
  const Eigen::Vector3d n = in.n_c_g;
  const double lhs =
      w0[0] + 2.050 * n(0) - 0.279 * n(1) + 0.37 * n(0) * n(2) + 74.932 * J(0) + 1.502 * J(1);
  EXPECT_NEAR(lhs, in.w_c_deg_h(0), 1e-12);
}

}  // namespace
}  // namespace dtg

namespace dtg {
namespace {

// The closed-form derivatives of E against central differences.
TEST(Rotations, OrientationErrorDerivativesMatchFiniteDifferences) {
  const double a = 0.11, b = -0.07, g = 0.19, h = 1e-6;
  const std::array<Mat3<double>, 3> d = OrientationErrorDerivatives(a, b, g);
  const Mat3<double> fd[3] = {
      (OrientationError(a + h, b, g) - OrientationError(a - h, b, g)) / (2 * h),
      (OrientationError(a, b + h, g) - OrientationError(a, b - h, g)) / (2 * h),
      (OrientationError(a, b, g + h) - OrientationError(a, b, g - h)) / (2 * h)};
  for (int k = 0; k < 3; ++k) EXPECT_LT((d[k] - fd[k]).cwiseAbs().maxCoeff(), 1e-9) << k;
}

}  // namespace
}  // namespace dtg

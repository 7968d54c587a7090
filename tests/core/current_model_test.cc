// The closed-form model Jacobians (dtg/current_model.h) against central differences of the
// template model PredictCurrents_mA (dtg_model.h), an independent implementation of the same
// equation, at a gyro with every parameter non-zero and a tilted, misaligned position.
#include <gtest/gtest.h>

#include <array>
#include <functional>

#include "dtg/current_model.h"
#include "dtg/dtg_model.h"
#include "dtg/site.h"
#include "dtg/units.h"

namespace dtg {
namespace {

struct Point {
  std::array<double, kScaleSize> scale{74.0, 1.5, -2.0, 76.0};
  std::array<double, kGDriftSize> gdrift{2.0, -1.5, 0.7, 0.4};
  double wh = 0.3;
  std::array<double, kStartDriftSize> w0{-1.1, 0.6};
  std::array<double, kAngleSize> angles{2e-3, -1e-3, 3e-3};
};

const Mat3<double> kB = SetPosition(0.7, 1.9) * R3(0.4);
const Eigen::Vector3d kWg = MakeSite(55.75, 0.0).EarthRate_g_deg_h();

Eigen::Vector2d Template(const Point& p) {
  const Mat3<double> At = OrientationError(p.angles[0], p.angles[1], p.angles[2]) * kB;
  return PredictCurrents_mA(p.scale.data(), p.gdrift.data(), p.wh, p.w0.data(),
                            CaseInputsOf<double>(At, kWg));
}

// Central difference of the template model along one parameter.
Eigen::Vector2d Numeric(Point p, const std::function<double&(Point&)>& x) {
  const double h = 1e-6 * std::max(1.0, std::abs(x(p)));
  const double x0 = x(p);
  x(p) = x0 + h;
  const Eigen::Vector2d up = Template(p);
  x(p) = x0 - h;
  const Eigen::Vector2d down = Template(p);
  return (up - down) / (2 * h);
}

TEST(CurrentModel, ValueEqualsTemplateModel) {
  const Point p;
  const Eigen::Vector2d J = PredictCurrentsWithJacobians_mA(
      p.scale.data(), p.gdrift.data(), p.wh, p.w0.data(), p.angles.data(), NominalRowOf(kB, kWg));
  EXPECT_LT((J - Template(p)).norm(), 1e-13 * J.norm());
}

TEST(CurrentModel, JacobiansMatchCentralDifferences) {
  const Point p;
  const Eigen::Vector2d scale(0.5, 4.0);  // row scaling, as 1/sigma_J would be
  CurrentJacobians H;
  PredictCurrentsWithJacobians_mA(p.scale.data(), p.gdrift.data(), p.wh, p.w0.data(),
                                  p.angles.data(), NominalRowOf(kB, kWg), &H, scale);
  auto expect = [&](const Eigen::Vector2d& analytic, const std::function<double&(Point&)>& x,
                    const char* what) {
    const Eigen::Vector2d numeric = scale.cwiseProduct(Numeric(p, x));
    EXPECT_LT((analytic - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm())) << what;
  };
  for (int k = 0; k < kScaleSize; ++k)
    expect(
        H.scale.col(k), [k](Point& q) -> double& { return q.scale[k]; }, "scale");
  for (int k = 0; k < kGDriftSize; ++k)
    expect(
        H.gdrift.col(k), [k](Point& q) -> double& { return q.gdrift[k]; }, "gdrift");
  expect(
      H.wh, [](Point& q) -> double& { return q.wh; }, "wh");
  for (int k = 0; k < kStartDriftSize; ++k)
    expect(
        H.w0.col(k), [k](Point& q) -> double& { return q.w0[k]; }, "w0");
  for (int k = 0; k < kAngleSize; ++k)
    expect(
        H.angles.col(k), [k](Point& q) -> double& { return q.angles[k]; }, "angles");
}

TEST(CurrentModel, LockVarianceIsSumOfSquaredAngleSensitivities) {
  const Point p;
  GyroParameters g;
  g.scale_deg_h_mA = p.scale;
  g.gdrift_deg_h_g = p.gdrift;
  g.wh_deg_h_g2 = p.wh;
  const double s = 30.0 * kArcsecToRad;
  const Eigen::Vector2d var = LockRepeatabilityVariance_mA2(g, kB, p.angles, kWg, s);
  Eigen::Vector2d expected = Eigen::Vector2d::Zero();
  for (int k = 0; k < kAngleSize; ++k)
    expected += Numeric(p, [k](Point& q) -> double& { return q.angles[k]; }).cwiseAbs2();
  expected *= s * s;
  EXPECT_LT((var - expected).norm(), 1e-6 * expected.norm());
  EXPECT_EQ(LockRepeatabilityVariance_mA2(g, kB, p.angles, kWg, 0.0), Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace dtg

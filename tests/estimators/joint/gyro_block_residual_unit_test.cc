// Unit tests of the one-block-per-gyro adapter (dtg/estimators/joint/gyro_block_residual.h): its
// residual is the inner terms' residuals evaluated on separate blocks and stacked, its Jacobians
// match central differences of itself with respect to the gyro's single block and each angle
// block, with wh fitted or held, per-row and per-start (correlated) terms mixed, angle slots
// remapped, and Jacobians asked for only in part.
#include "dtg/estimators/joint/gyro_block_residual.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "dtg/estimators/joint/current_residual.h"
#include "dtg/estimators/joint/start_gls_residual.h"
#include "dtg/units.h"
#include "estimators/joint/central_differences.h"

namespace dtg {
namespace {

const Eigen::Vector3d kWg(0, 8.4652, 12.4328);

// The gyro's values, as separate blocks (the inner terms' view).
struct Values {
  std::vector<double> scale = {75.1, 1.5, -1.4, 74.2};
  std::vector<double> gdrift = {2.05, 2.07, 0.28, 0.26};
  std::vector<double> wh = {0.03};
  std::vector<std::vector<double>> w0 = {{-1.1, -0.88}, {0.4, 0.2}};
  std::vector<std::vector<double>> angles = {
      {1e-4, -2e-4, 3e-3}, {-5e-5, 1e-4, -1e-3}, {2e-4, 3e-5, 2e-3}};
  // The single block: scale, gdrift, wh if fitted, w0 of each start.
  std::vector<double> GyroBlock(bool fit_wh) const {
    std::vector<double> g = scale;
    g.insert(g.end(), gdrift.begin(), gdrift.end());
    if (fit_wh) g.push_back(wh[0]);
    for (const auto& s : w0) g.insert(g.end(), s.begin(), s.end());
    return g;
  }
};

GyroBlockLayout Layout(bool fit_wh, const double* held_wh) {
  GyroBlockLayout l;
  l.size = kScaleSize + kGDriftSize + (fit_wh ? 1 : 0) + 2 * kStartDriftSize;
  l.wh_offset = fit_wh ? kScaleSize + kGDriftSize : -1;
  l.w0_begin = kScaleSize + kGDriftSize + (fit_wh ? 1 : 0);
  l.held_wh = fit_wh ? nullptr : held_wh;
  return l;
}

// One row: set position, measured currents, 1/sigma, start, angle slot.
struct RowSpec {
  double theta_deg, phi_deg, psi_deg;
  Eigen::Vector2d J_mA;
  int start, slot;
};
const std::vector<RowSpec> kRows = {
    {0, 0, 0, {0.012, 0.125}, 0, 2},  {0, 90, 0, {-0.11, 0.02}, 0, 0},
    {90, 0, 30, {0.03, -0.1}, 1, 1},  {90, 180, 30, {-0.02, 0.09}, 1, 2},
    {45, 270, 0, {0.05, 0.05}, 0, 1},
};

Eigen::Matrix3d SetPositionOf(const RowSpec& r) {
  return SetPosition(r.theta_deg * kDegToRad, r.phi_deg * kDegToRad) * R3(r.psi_deg * kDegToRad);
}

ceres::CostFunction* RowTerm(const RowSpec& r) {
  return WhitenedCurrentResidual::Create(SetPositionOf(r), kWg, r.J_mA, {1.0 / 2e-4, 1.0 / 3e-4});
}

// A start's three rows correlated: their positions are two (rows 0 and 2 share one), C a random
// positive-definite 6 x 6 (mA^2).
struct StartSpec {
  std::vector<RowSpec> rows = {{0, 0, 0, {0.01, 0.12}, 1, 0},
                               {0, 180, 0, {-0.03, -0.11}, 1, 0},
                               {90, 90, 0, {0.08, 0.01}, 1, 0}};
  std::vector<int> position_of_row = {0, 1, 0};
  Eigen::MatrixXd L_inv;
  StartSpec() {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::MatrixXd B(6, 6);
    for (int i = 0; i < 36; ++i) B(i / 6, i % 6) = u(rng);
    const Eigen::MatrixXd C = 1e-8 * (B * B.transpose() + Eigen::MatrixXd::Identity(6, 6));
    L_inv = Eigen::MatrixXd(C.llt().matrixL()).inverse();
  }
  ceres::CostFunction* Term() const {
    std::vector<NominalRow> nominal;
    std::vector<Eigen::Vector2d> J;
    for (const RowSpec& r : rows) {
      nominal.push_back(NominalRowOf(SetPositionOf(r), kWg));
      J.push_back(r.J_mA);
    }
    return new StartGlsResidual(nominal, J, position_of_row, 2, L_inv);
  }
};
// The residual's angle slots of the start term's two positions.
const std::vector<int> kStartSlots = {2, 0};

struct Built {
  std::unique_ptr<GyroBlockResidual> f;
  std::vector<std::vector<double>> x;  // the gyro block, then the angle blocks
};

Built Build(const Values& v, bool fit_wh, const double* held_wh, bool with_start_term) {
  std::vector<GyroTerm> terms;
  for (const RowSpec& r : kRows) {
    GyroTerm t;
    t.inner.reset(RowTerm(r));
    t.start = r.start;
    t.angle_slots = {r.slot};
    terms.push_back(std::move(t));
  }
  if (with_start_term) {
    GyroTerm t;
    t.inner.reset(StartSpec().Term());
    t.start = 1;
    t.angle_slots = kStartSlots;
    terms.push_back(std::move(t));
  }
  Built b;
  b.f = std::make_unique<GyroBlockResidual>(std::move(terms), Layout(fit_wh, held_wh), 3);
  b.x.push_back(v.GyroBlock(fit_wh));
  for (const auto& a : v.angles) b.x.push_back(a);
  return b;
}

// The inner terms on separate blocks, stacked: the reference residual.
std::vector<double> StackedInner(const Values& v, double wh, bool with_start_term) {
  std::vector<double> out;
  const std::vector<double> whb = {wh};
  for (const RowSpec& r : kRows) {
    std::unique_ptr<ceres::CostFunction> f(RowTerm(r));
    const std::vector<double> res =
        test::Residuals(*f, {v.scale, v.gdrift, whb, v.w0[r.start], v.angles[r.slot]});
    out.insert(out.end(), res.begin(), res.end());
  }
  if (with_start_term) {
    std::unique_ptr<ceres::CostFunction> f(StartSpec().Term());
    const std::vector<double> res = test::Residuals(
        *f, {v.scale, v.gdrift, whb, v.w0[1], v.angles[kStartSlots[0]], v.angles[kStartSlots[1]]});
    out.insert(out.end(), res.begin(), res.end());
  }
  return out;
}

TEST(GyroBlockResidualUnit, ShapeOfTheStackedBlock) {
  const Values v;
  const Built fitted = Build(v, true, nullptr, true);
  EXPECT_EQ(fitted.f->num_residuals(), 2 * 5 + 6);
  EXPECT_EQ(fitted.f->parameter_block_sizes(), (std::vector<int>{13, 3, 3, 3}));
  const double held = 0.0;
  const Built h = Build(v, false, &held, false);
  EXPECT_EQ(h.f->num_residuals(), 10);
  EXPECT_EQ(h.f->parameter_block_sizes(), (std::vector<int>{12, 3, 3, 3}));
}

TEST(GyroBlockResidualUnit, ResidualIsTheInnerTermsStacked) {
  const Values v;
  for (bool start_term : {false, true}) {
    const Built b = Build(v, true, nullptr, start_term);
    const std::vector<double> got = test::Residuals(*b.f, b.x);
    const std::vector<double> want = StackedInner(v, v.wh[0], start_term);
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i) EXPECT_DOUBLE_EQ(got[i], want[i]) << i;
  }
  // Held wh: read from the pointer, and a change there changes the residual as the inner terms'.
  double held = 0.07;
  const Built b = Build(v, false, &held, true);
  EXPECT_EQ(test::Residuals(*b.f, b.x), StackedInner(v, 0.07, true));
  held = -0.02;
  EXPECT_EQ(test::Residuals(*b.f, b.x), StackedInner(v, -0.02, true));
  EXPECT_NE(StackedInner(v, 0.07, true), StackedInner(v, -0.02, true));
}

TEST(GyroBlockResidualUnit, JacobiansMatchCentralDifferences) {
  const Values v;
  const double held = 0.03;
  for (bool fit_wh : {true, false})
    for (bool start_term : {false, true}) {
      SCOPED_TRACE(testing::Message() << "fit_wh " << fit_wh << " start term " << start_term);
      const Built b = Build(v, fit_wh, &held, start_term);
      test::ExpectJacobiansMatchCentralDifferences(*b.f, b.x, 1e-6);
    }
}

// What a constant block looks like to Ceres: its Jacobian pointer is null; the others must be
// what a full evaluation gives, and nothing is written through a null pointer.
TEST(GyroBlockResidualUnit, PartialJacobians) {
  const Values v;
  const Built b = Build(v, true, nullptr, true);
  const int m = b.f->num_residuals();
  const auto& sizes = b.f->parameter_block_sizes();
  std::vector<const double*> ptr;
  for (const auto& blk : b.x) ptr.push_back(blk.data());
  std::vector<std::vector<double>> full(4);
  std::vector<double*> jf;
  for (int k = 0; k < 4; ++k) {
    full[k].assign(static_cast<size_t>(m) * sizes[k], 0.0);
    jf.push_back(full[k].data());
  }
  std::vector<double> r_full(m);
  ASSERT_TRUE(b.f->Evaluate(ptr.data(), r_full.data(), jf.data()));
  for (int skip = 0; skip < 4; ++skip) {
    std::vector<std::vector<double>> part(4);
    std::vector<double*> jp;
    for (int k = 0; k < 4; ++k) {
      part[k].assign(static_cast<size_t>(m) * sizes[k], 7.0);  // sentinels
      jp.push_back(k == skip ? nullptr : part[k].data());
    }
    std::vector<double> r(m);
    ASSERT_TRUE(b.f->Evaluate(ptr.data(), r.data(), jp.data()));
    EXPECT_EQ(r, r_full);
    for (int k = 0; k < 4; ++k)
      if (k == skip)
        EXPECT_TRUE(std::all_of(part[k].begin(), part[k].end(), [](double x) { return x == 7.0; }));
      else
        EXPECT_EQ(part[k], full[k]) << "skip " << skip << " block " << k;
  }
  // Only the gyro block: the row of the other start's w0 stays zero (each row touches one start).
  const int w0_other = Layout(true, nullptr).w0_begin + kStartDriftSize * 1;
  for (int i = 0; i < 2; ++i)  // row 0 is in start 0
    for (int c = 0; c < 2; ++c) EXPECT_EQ(full[0][i * sizes[0] + w0_other + c], 0.0);
}

}  // namespace
}  // namespace dtg

// Export with the stand's locking repeatability: the export writes what it measured (the
// batch-means sigma of the samples, the lock repeatability in its own column, each visit's first
// sample time); the estimators add the lock term s_lock * sqrt(sum_k (dJ/d angle_k)^2) from
// their own gyro model. The reference derivative here is a central finite difference of the
// exact steady-state currents of the true gyro (not the closed form the estimators use), and
// the estimator only sees the exported rows: it must find the gyro model itself.
#include <gtest/gtest.h>

#include <cmath>

#include "dtg/estimators/calibrate.h"
#include "dtg/estimators/noise_terms.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/export.h"
#include "dtg/units.h"
#include "fake_rig.h"
#include "support/test_support.h"

namespace dtg::hw {
namespace {

constexpr double kLockArcsec = 30.0;
const std::map<std::string, Eigen::Vector2d> kW0 = {{"s1", {-1.1, -0.87}}, {"s2", {-1.05, -0.9}}};

// A session of the given positions with noise-free, constant samples (batch-means sigma 0).
void StoreSession(Archive& archive, const std::vector<test::SyntheticPosition>& plan,
                  const Site& site) {
  std::vector<PositionRecord> records;
  for (const test::SyntheticPosition& p : plan) {
    PositionRecord r;
    r.seq = static_cast<int>(records.size());
    r.start_id = p.start;
    r.label = p.label;
    r.theta_deg = p.theta_deg;
    r.phi_deg = p.phi_deg;
    r.planned_samples = 64;
    records.push_back(r);
  }
  const std::int64_t id = archive.CreateSession(fake::TestSession("run1"), records);
  const MeasurementSet truth =
      test::SyntheticMeasurements(plan, test::Table2Gyro(), kW0, StandPassport{}, site);
  std::map<std::string, std::string> turn_on;
  const std::vector<PositionRecord> positions = archive.Positions(id);
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!turn_on.count(plan[i].start))
      turn_on[plan[i].start] = archive.NewTurnOn(id, plan[i].start);
    const std::int64_t m = archive.BeginMeasurement(positions[i].id, turn_on[plan[i].start]);
    std::vector<CurrentSample> samples;
    for (int k = 0; k < 64; ++k)
      samples.push_back(
          {static_cast<std::uint64_t>(k), 0.01 * k, truth.rows[i].J_mA(0), truth.rows[i].J_mA(1)});
    archive.AppendChunk(m, samples);
    archive.CompleteMeasurement(m);
  }
}

// |dJ/d angles| per axis by central differences of the true currents, times s_lock.
Eigen::Vector2d ReferenceLockSigma_mA(const test::SyntheticPosition& p, const Site& site) {
  const double h = 1e-6;  // rad; the currents are smooth, error O(h^2)
  Eigen::Vector2d var = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k) {
    StandPassport plus, minus;
    plus.positions[p.label].angles_rad[k] = h;
    minus.positions[p.label].angles_rad[k] = -h;
    const Eigen::Vector2d jp =
        test::SyntheticMeasurements({p}, test::Table2Gyro(), kW0, plus, site).rows[0].J_mA;
    const Eigen::Vector2d jm =
        test::SyntheticMeasurements({p}, test::Table2Gyro(), kW0, minus, site).rows[0].J_mA;
    var += ((jp - jm) / (2 * h)).cwiseAbs2();
  }
  return kLockArcsec * kArcsecToRad * var.cwiseSqrt();
}

TEST(ExportLockRepeatability, SigmaIsTheLockScatterOfEachPosition) {
  test::ScratchDir dir;
  Archive archive(dir.File("a.db"), true);
  const Site site = MakeSite(55.75, 150.0);
  const std::vector<test::SyntheticPosition> plan = test::EightPositionPlan();
  StoreSession(archive, plan, site);

  ExportOptions none;
  const ExportResult plain = ExportSession(archive, "run1", none);
  for (const MeasurementRow& r : plain.set.rows)
    EXPECT_LT(r.sigma_J_mA->norm(), 1e-12);  // round-off of constant samples
  EXPECT_FALSE(plain.lock_term);
  for (const MeasurementRow& r : plain.set.rows) EXPECT_FALSE(r.lock_repeatability_arcsec);

  ExportOptions with_lock;
  with_lock.lock_repeatability_arcsec = kLockArcsec;
  const ExportResult e = ExportSession(archive, "run1", with_lock);
  ASSERT_TRUE(e.lock_term);
  ASSERT_EQ(e.set.rows.size(), plan.size());
  for (const MeasurementRow& r : e.set.rows) {
    EXPECT_LT(r.sigma_J_mA->norm(), 1e-12) << "the export adds nothing it would have to infer";
    ASSERT_TRUE(r.lock_repeatability_arcsec);
    EXPECT_EQ(*r.lock_repeatability_arcsec, kLockArcsec);
    ASSERT_TRUE(r.t_start_s);
    EXPECT_EQ(*r.t_start_s, 0.0);  // the first stored sample's time
  }
  EXPECT_NE(e.sigma_note.find("lock_repeatability_arcsec = 30 arcsec"), std::string::npos)
      << e.sigma_note;

  // The estimator's effective sigma, from the gyro it fits to the exported rows (the analytic
  // method of the 8-position plan: exact on these noise-free rows), is the lock scatter.
  std::map<std::string, GyroParameters> fitted;
  const CalibrationResult r = Calibrate(e.set, StandPassport{}, site, CalibrationOptions{});
  fitted[r.gyros[0].id] = r.gyros[0].Values();
  const MeasurementSet effective = WithLockTerm(e.set, fitted, StandPassport{}, site);
  for (size_t i = 0; i < plan.size(); ++i) {
    const Eigen::Vector2d want = ReferenceLockSigma_mA(plan[i], site);
    for (int a = 0; a < 2; ++a) {
      // About 2.9e-5 mA (15 deg/h of Earth rate x 30 arcsec / 75 deg/h/mA): a real term.
      EXPECT_GT(want(a), 1e-6) << plan[i].label;
      EXPECT_NEAR((*effective.rows[i].sigma_J_mA)(a), want(a), 1e-6 * want(a) + 1e-12)
          << plan[i].label;
    }
  }
  // The joint fit takes the same rows (sigma 0 plus the lock term) and finds the same gyro.
  CalibrationOptions joint;
  joint.method = Method::kJoint;
  const CalibrationResult rj = Calibrate(e.set, StandPassport{}, site, joint);
  for (const ParameterInfo& p : kGyroParameterTable) {
    if (!p.seed) continue;
    EXPECT_NEAR(rj.gyros[0].parameters.at(p.name).value, test::Table2Gyro().Value(p), 1e-9)
        << p.name;
  }
  // The round trip through the file keeps the column.
  const MeasurementSet back = ParseMeasurementsCsv(FormatMeasurementsCsv(e.set), "export.csv");
  for (const MeasurementRow& row : back.rows)
    EXPECT_EQ(*row.lock_repeatability_arcsec, kLockArcsec);
}

}  // namespace
}  // namespace dtg::hw

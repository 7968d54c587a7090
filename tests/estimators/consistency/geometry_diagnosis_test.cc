// The geometry diagnosis (dtg/estimators/consistency/geometry_diagnosis.h) on rows built with the
// fault: the currents are computed where the stand really stood (the truth plan: the base at 0
// deg, the frame at theta 0, or two stops exchanged), then the rows are given the labels, angles
// and starts the plan says. Each fault must be named when it is true, nothing on clean rows, and
// nothing where the data cannot tell (a fault the model absorbs; no sigma columns).
#include "dtg/estimators/consistency/geometry_diagnosis.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>
#include <vector>

#include "dtg/error.h"
#include "dtg/estimators/calibrate.h"
#include "estimators/joint/joint_scenarios.h"

namespace dtg {
namespace {

const Site kSite = MakeSite(55.75, 150.0);
constexpr double kNoise_mA = 2e-4;  // ~0.015 deg/h on a 75 deg/h/mA gyro
const std::vector<double> kFourAzimuths = {0, 90, 180, 270};

// A faulty session: currents of a random gyro at the `truth` positions (stand angles `stand`),
// rows labelled as `plan` says (the same rows in the same order), with noise and sigma columns.
MeasurementSet FaultyRows(const std::vector<test::SyntheticPosition>& truth,
                          const std::vector<test::SyntheticPosition>& plan,
                          const StandPassport& stand, unsigned seed) {
  std::mt19937_64 rng(seed);
  const GyroParameters gyro = test::RandomGyro(rng);
  // A start is a turn-on of the gyro whatever the stand did: its drift follows the plan's starts.
  MeasurementSet set =
      test::SyntheticMeasurements(truth, gyro, test::RandomStartDrifts(plan, rng), stand, kSite);
  for (size_t i = 0; i < set.rows.size(); ++i) {
    MeasurementRow& r = set.rows[i];
    r.start = plan[i].start;
    r.position = plan[i].label;
    r.theta_deg = plan[i].theta_deg;
    r.phi_deg = plan[i].phi_deg;
    r.base_azimuth_deg = plan[i].base_azimuth_deg;
  }
  test::AddCurrentNoise(&set, kNoise_mA, rng);
  set.source = "faulty.csv";
  return set;
}

// Stand errors of arcminutes on every stop of the four-azimuth plan.
StandPassport Stand(unsigned seed) {
  std::mt19937_64 rng(seed);
  return test::GaugedRandomPassport(test::AzimuthPlan(kFourAzimuths), 60.0 * kArcsecToRad,
                                    0.02 * kDegToRad, rng);
}

// The base stayed at 0 deg while the rows say 0/90/180/270.
MeasurementSet BaseNotTurned(const StandPassport& stand, unsigned seed) {
  const auto plan = test::AzimuthPlan(kFourAzimuths);
  auto truth = plan;
  for (test::SyntheticPosition& p : truth) p.base_azimuth_deg = 0.0;
  return FaultyRows(truth, plan, stand, seed);
}

// The frame stayed at theta 0 for one start of group 2: its rows stood at the group-1 stop with
// the same phi (label 1A for 2A, ...).
MeasurementSet FrameNotTurned(const std::string& start, const StandPassport& stand, unsigned seed) {
  const auto plan = test::AzimuthPlan(kFourAzimuths);
  auto truth = plan;
  for (test::SyntheticPosition& p : truth)
    if (p.start == start) {
      p.theta_deg = 0.0;
      p.label[0] = '1';
    }
  return FaultyRows(truth, plan, stand, seed);
}

// In one start the visits labelled x and y were made at each other's stop.
MeasurementSet SwappedInStart(const std::string& start, const std::string& x, const std::string& y,
                              const StandPassport& stand, unsigned seed) {
  const auto plan = test::AzimuthPlan(kFourAzimuths);
  auto truth = plan;
  const auto stop_of = [&](const std::string& label) {
    for (const test::SyntheticPosition& p : plan)
      if (p.label == label) return p;
    ADD_FAILURE() << "no label " << label;
    return plan.front();
  };
  const test::SyntheticPosition px = stop_of(x), py = stop_of(y);
  for (test::SyntheticPosition& p : truth) {
    if (p.start != start) continue;
    const test::SyntheticPosition* to = p.label == x ? &py : p.label == y ? &px : nullptr;
    if (!to) continue;
    p.label = to->label;
    p.theta_deg = to->theta_deg;
    p.phi_deg = to->phi_deg;
  }
  return FaultyRows(truth, plan, stand, seed);
}

CalibrationOptions Analytic() { return CalibrationOptions{}; }

// The joint fit with the passport estimated under 900-arcsec level priors (passport estimate).
CalibrationOptions EstimatedPassport() {
  CalibrationOptions o;
  o.method = Method::kJoint;
  o.joint.estimate_passport = true;
  return o;
}

StandPassport LevelPriors(const StandPassport& stand) {
  return test::TiltPriorPassport(stand, 900.0 * kArcsecToRad);
}

// What Calibrate throws on `set` (a test failure when it answers).
Error Refusal(const MeasurementSet& set, const StandPassport& passport,
              const CalibrationOptions& options) {
  try {
    Calibrate(set, passport, kSite, options);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected an exit-3 refusal";
  return Error(ErrorKind::kUnanswerable, "none", "");
}

void ExpectNamed(const Error& e, const std::string& cause) {
  EXPECT_EQ(e.kind(), ErrorKind::kUnanswerable);
  const std::set<std::string> ids = {"fit.inconsistent", "joint.no-convergence",
                                     "joint.unobservable"};
  EXPECT_TRUE(ids.count(e.id())) << e.id();
  EXPECT_NE(std::string(e.what()).find("diagnosis: likely cause: " + cause), std::string::npos)
      << e.what();
}

GeometryDiagnosis Diagnose(const MeasurementSet& set, const StandPassport& passport,
                           const JointOptions& fit = {}) {
  return DiagnoseGeometry(GeometryDiagnosisInput(set, passport, kSite, fit));
}

TEST(GeometryDiagnosis, HypothesesOfTheFourAzimuthPlan) {
  const MeasurementSet set = BaseNotTurned(Stand(1), 2);
  const std::vector<GeometryHypothesis> h = GeometryHypotheses(set, 1000);
  // Base: never turned, and not turned to 90, 180, 270. Frame: never turned, and each of the 7
  // starts after the first at the theta of the start before. Swaps: the pairs of one theta group
  // (2 x 6; the groups are never visited in one start), everywhere and in each of their 4 starts.
  int base = 0, frame = 0, swaps = 0;
  for (const GeometryHypothesis& g : h) {
    base += g.fault == GeometryFault::kBaseNotTurned;
    frame += g.fault == GeometryFault::kFrameNotTurned;
    swaps += g.fault == GeometryFault::kPositionsSwapped;
  }
  EXPECT_EQ(base, 4);
  EXPECT_EQ(frame, 8);
  EXPECT_EQ(swaps, 12 + 12 * 4);
  ASSERT_EQ(h.size(), 72u);
  for (const MeasurementRow& r : h[0].rows.rows) EXPECT_EQ(r.base_azimuth_deg, 0.0);
  // No hypothesis repeats the rows or another hypothesis, and each keeps a label's stop unique
  // (the rows stay a valid set).
  std::set<std::string> keys;
  auto key = [](const MeasurementSet& s) {
    std::string k;
    for (const MeasurementRow& r : s.rows)
      k += r.position + "|" + std::to_string(r.theta_deg) + "|" + std::to_string(r.phi_deg) + "|" +
           std::to_string(r.base_azimuth_deg) + ";";
    return k;
  };
  keys.insert(key(set));
  for (const GeometryHypothesis& g : h) {
    EXPECT_TRUE(keys.insert(key(g.rows)).second) << g.description;
    EXPECT_NO_THROW(ValidateMeasurementSet(g.rows)) << g.description;
  }
  // The frame stuck for start s2a1r0: its rows at theta 0 with the group-1 labels, nothing else
  // moved.
  const GeometryHypothesis* stuck = nullptr;
  for (const GeometryHypothesis& g : h)
    if (g.description.find("frame was not turned for start s2a1r0") != std::string::npos)
      stuck = &g;
  ASSERT_NE(stuck, nullptr);
  for (size_t i = 0; i < set.rows.size(); ++i) {
    const MeasurementRow &a = set.rows[i], &b = stuck->rows.rows[i];
    if (a.start != "s2a1r0") {
      EXPECT_EQ(b.position, a.position);
      continue;
    }
    EXPECT_EQ(b.theta_deg, 0.0);
    EXPECT_EQ(b.position, "1" + a.position.str().substr(1));
    EXPECT_EQ(b.phi_deg, a.phi_deg);
  }
  // The cap keeps the first ones.
  EXPECT_EQ(GeometryHypotheses(set, 5).size(), 5u);
}

TEST(GeometryDiagnosis, NamesTheBaseNotTurned) {
  const StandPassport stand = Stand(3);
  const MeasurementSet set = BaseNotTurned(stand, 4);
  // The stand's angles known (held), the seed's method: the gate refuses and names the cause.
  ExpectNamed(Refusal(set, stand, Analytic()),
              "the base was not turned (every row at base azimuth 0 deg, the first)");
  const GeometryDiagnosis d = Diagnose(set, stand);
  ASSERT_NE(d.Cause(), nullptr) << d.summary;
  EXPECT_EQ(d.Cause()->fault, GeometryFault::kBaseNotTurned);
  EXPECT_FALSE(d.original.consistent);
  EXPECT_TRUE(d.Cause()->fit.consistent);
  // The passport estimated (the four-azimuth calibration of the stand): the joint fit's own
  // refusal, whichever it is, names it too.
  ExpectNamed(Refusal(set, LevelPriors(stand), EstimatedPassport()),
              "the base was not turned (every row at base azimuth 0 deg, the first)");
}

TEST(GeometryDiagnosis, NamesTheFrameNotTurnedForOneStart) {
  const StandPassport stand = Stand(5);
  const MeasurementSet set = FrameNotTurned("s2a1r0", stand, 6);
  const std::string cause = "the frame was not turned for start s2a1r0 (its rows at theta 0 deg";
  ExpectNamed(Refusal(set, stand, Analytic()), cause);
  ExpectNamed(Refusal(set, LevelPriors(stand), EstimatedPassport()), cause);
  const GeometryDiagnosis d = Diagnose(set, stand);
  ASSERT_NE(d.Cause(), nullptr) << d.summary;
  EXPECT_EQ(d.Cause()->fault, GeometryFault::kFrameNotTurned);
}

TEST(GeometryDiagnosis, NamesTwoPositionsSwappedInOneStart) {
  const StandPassport stand = Stand(7);
  const MeasurementSet set = SwappedInStart("s1a2r0", "1B", "1D", stand, 8);
  const std::string cause = "positions 1B and 1D swapped in start s1a2r0";
  ExpectNamed(Refusal(set, stand, Analytic()), cause);
  ExpectNamed(Refusal(set, LevelPriors(stand), EstimatedPassport()), cause);
  const GeometryDiagnosis d = Diagnose(set, stand);
  ASSERT_NE(d.Cause(), nullptr) << d.summary;
  EXPECT_EQ(d.Cause()->fault, GeometryFault::kPositionsSwapped);
}

TEST(GeometryDiagnosis, NamesNothingOnCleanRows) {
  for (unsigned seed : {9u, 10u, 11u}) {
    const StandPassport stand = Stand(seed);
    const auto plan = test::AzimuthPlan(kFourAzimuths);
    const MeasurementSet set = FaultyRows(plan, plan, stand, seed + 100);
    EXPECT_NO_THROW(Calibrate(set, stand, kSite, Analytic()));
    EXPECT_NO_THROW(Calibrate(set, LevelPriors(stand), kSite, EstimatedPassport()));
    // Asked anyway: the rows as labelled are consistent, so no fault is tested or named.
    const GeometryDiagnosis d = Diagnose(set, stand);
    EXPECT_FALSE(d.ran);
    EXPECT_EQ(d.Cause(), nullptr);
    EXPECT_TRUE(d.original.consistent);
    EXPECT_NE(d.summary.find("no geometry fault can be told"), std::string::npos) << d.summary;
  }
}

// The seed's eight positions with the frame stuck at theta 0 for start s2: the model absorbs it
// (the rows are consistent as labelled), so nothing is named. Without sigma columns no fault can
// be tested against the noise, and the diagnosis says so instead of naming one.
TEST(GeometryDiagnosis, SaysSoWhereTheDataCannotTell) {
  std::mt19937_64 rng(12);
  const auto plan = test::EightPositionPlan();
  auto truth = plan;
  for (test::SyntheticPosition& p : truth)
    if (p.start == "s2") {
      p.theta_deg = 0.0;
      p.label[0] = '1';
    }
  const StandPassport stand = test::GaugedRandomPassport(plan, 60.0 * kArcsecToRad, 0.0, rng);
  const MeasurementSet absorbed = FaultyRows(truth, plan, stand, 13);
  const GeometryDiagnosis d = Diagnose(absorbed, stand);
  EXPECT_EQ(d.Cause(), nullptr) << d.summary;
  EXPECT_TRUE(d.original.consistent) << d.summary;
  EXPECT_EQ(d.summary.find("likely cause"), std::string::npos) << d.summary;

  MeasurementSet bare = BaseNotTurned(Stand(14), 15);
  for (MeasurementRow& r : bare.rows) r.sigma_J_mA.reset();
  const GeometryDiagnosis b = Diagnose(bare, Stand(14));
  EXPECT_EQ(b.Cause(), nullptr);
  EXPECT_NE(b.summary.find("no sigma columns"), std::string::npos) << b.summary;

  // The joint fit's error paths pass the failing fit's own misfit: when it is consistent (an
  // unobservable plan, not a fault), there is nothing to add.
  const MeasurementSet faulty = BaseNotTurned(Stand(16), 17);
  GeometryDiagnosisInput in(faulty, Stand(16), kSite);
  in.original = Misfit{30.0, 33};
  const GeometryDiagnosis consistent = DiagnoseGeometry(in);
  EXPECT_TRUE(consistent.summary.empty()) << consistent.summary;
  EXPECT_FALSE(consistent.ran);
  // No redundancy at all (the seed's plan with the passport estimated): nothing can be
  // inconsistent, so nothing is tested.
  in.original = Misfit{5e4, 0};
  const GeometryDiagnosis unfalsifiable = DiagnoseGeometry(in);
  EXPECT_TRUE(unfalsifiable.summary.empty()) << unfalsifiable.summary;
  EXPECT_FALSE(unfalsifiable.ran);
}

}  // namespace
}  // namespace dtg

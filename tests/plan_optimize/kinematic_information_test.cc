// The closed-form information with the kinematic stand model (dtg/plan_optimize/information.h,
// StandModel::kKinematic) against what it must equal: the two-stage estimate (the free model's
// angle covariance reduced by FitKinematicStand, the estimator `passport estimate --model
// kinematic` runs), the held passport in the limit of tight angle priors, and finite differences
// of the exact composition (KinematicStand::AnglesAt) through the simulator's steady state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "dtg/estimators/kinematic/kinematic_fit.h"
#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/plan_optimize/information.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg::plan_opt {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";

sim::GyroDescription Gyro() { return hw::LoadSimGyro(kData + "gyros/table2.yaml"); }
const Site kSite = MakeSite(55.75, 0.0);

InformationModel Model(StandModel m, std::optional<double> level_arcsec = 900.0,
                       const StandPassport& passport = {}) {
  InformationOptions io;
  io.estimate_passport = true;
  io.stand_model = m;
  io.level_prior_arcsec = level_arcsec;
  io.stand_covariance = true;
  return InformationModel(Gyro(), passport, kSite, FullStandSpace({0, 90, 180, 270}), VisitRules{},
                          io);
}

// The plan's stops in the information model's label order (by frame, then platform stop).
std::vector<StandStop> StopsOf(const TestPlan& plan) {
  std::map<std::pair<int, int>, StandStop> by;
  for (const PlannedStart& s : plan.starts)
    for (const PlannedPosition& p : s.positions) {
      const int xi = static_cast<int>(std::lround(p.theta_deg / 45.0));
      const int z = static_cast<int>(std::lround(p.phi_deg / 45.0)) % 8;
      by[{xi, z}] = {PositionLabel(xi, z), 45.0 * xi, 45.0 * z};
    }
  std::vector<StandStop> out;
  for (const auto& [k, s] : by) out.push_back(s);
  return out;
}

// The tilted plan's starts at four base azimuths (data/plans/tilted-45.yaml): at the two of
// tests/support/tilted_plan.h a passport from its own data leaves Kxy, Kyx with a common gamma.
TestPlan Tilted() { return ReadTestPlanYaml(kData + "plans/tilted-45.yaml"); }

// One stage equals two stages: the kinematic information's covariance of the minimal set is the
// GLS reduction of the free angles' covariance (the gyro parameters and drifts profiled out), on
// noise-free data exactly, as both minimise the same quadratic form (physics.md 9a).
void ExpectTwoStage(const TestPlan& plan) {
  const std::optional<Evaluation> free = Model(StandModel::kFree).EvaluatePlan(plan);
  const std::optional<Evaluation> kin = Model(StandModel::kKinematic).EvaluatePlan(plan);
  ASSERT_TRUE(free && kin) << plan.name;
  const std::vector<StandStop> stops = StopsOf(plan);
  ASSERT_EQ(free->stand_names.size(), 3 * stops.size());
  for (std::size_t i = 0; i < stops.size(); ++i)
    EXPECT_EQ(free->stand_names[3 * i + 2], "gamma[" + stops[i].label + "]");
  const KinematicFit fit = FitKinematicStand(
      stops, Eigen::VectorXd::Zero(3 * static_cast<int>(stops.size())), free->stand_cov, false);
  ASSERT_EQ(fit.parameterization.names, kin->stand_names) << plan.name;
  const Eigen::MatrixXd& two = fit.covariance_rad2;
  const Eigen::MatrixXd& one = kin->stand_cov;
  for (int i = 0; i < one.rows(); ++i) {
    EXPECT_NEAR(std::sqrt(one(i, i)) / std::sqrt(two(i, i)), 1.0, 1e-6)
        << plan.name << " " << kin->stand_names[static_cast<std::size_t>(i)];
  }
  EXPECT_LT((one - two).norm(), 1e-6 * two.norm()) << plan.name;
}

TEST(KinematicInformation, OneStageEqualsTwoStagesOnFourAzimuths) {
  ExpectTwoStage(ReadTestPlanYaml(kData + "plans/four-azimuths.yaml"));
}

TEST(KinematicInformation, OneStageEqualsTwoStagesOnTheTiltedPlan) { ExpectTwoStage(Tilted()); }

// Fewer stand parameters: no gyro parameter is less certain with the kinematic model, and on the
// four-azimuth plan (8 labels, 24 angles against 3 + 2 + 4 = 9 sources) the g-drifts' cross terms
// wkvx, wkvy are more certain by more than 10 % (the free model's gammas mix with them).
TEST(KinematicInformation, GyroSigmasAreAtMostTheFreeModels) {
  for (const char* file : {"four-azimuths.yaml", "tilted-45.yaml"}) {
    const TestPlan plan = ReadTestPlanYaml(kData + "plans/" + file);
    const std::optional<Evaluation> free = Model(StandModel::kFree).EvaluatePlan(plan);
    const std::optional<Evaluation> kin = Model(StandModel::kKinematic).EvaluatePlan(plan);
    ASSERT_TRUE(free && kin) << file;
    EXPECT_LT(kin->stand_names.size(), free->stand_names.size());
    for (int k = 0; k < free->cov.rows(); ++k)
      EXPECT_LE(kin->cov(k, k), free->cov(k, k) * (1 + 1e-9)) << file << " " << k;
    if (std::string(file) == "four-azimuths.yaml") {
      for (int k : {6, 7})  // wkvx, wkvy
        EXPECT_LT(std::sqrt(kin->cov(k, k) / free->cov(k, k)), 0.9) << k;
    }
  }
}

// Angles pinned by tight passport priors (1e-4 arcsec on every angle of every label): both models
// must tend to the held passport, whatever their parameters; this fails if the map A or the
// priors' A^T W A are wrong (a kinematic direction left free, or pinned twice).
TEST(KinematicInformation, TightAnglePriorsGiveTheHeldPassport) {
  const TestPlan plan = Tilted();
  StandPassport tight;
  for (const StandStop& s : StopsOf(plan)) {
    PassportEntry p;
    for (int k = 0; k < 3; ++k) p.sigma_rad[k] = 1e-4 * kArcsecToRad;
    tight.positions[s.label] = p;
  }
  InformationOptions held;
  const std::optional<Evaluation> ref =
      InformationModel(Gyro(), tight, kSite, FullStandSpace({0, 90, 180, 270}), VisitRules{}, held)
          .EvaluatePlan(plan);
  ASSERT_TRUE(ref);
  for (StandModel m : {StandModel::kFree, StandModel::kKinematic}) {
    const std::optional<Evaluation> e = Model(m, std::nullopt, tight).EvaluatePlan(plan);
    ASSERT_TRUE(e) << StandModelName(m);
    for (int k = 0; k < ref->cov.rows(); ++k)
      EXPECT_NEAR(std::sqrt(e->cov(k, k) / ref->cov(k, k)), 1.0, 1e-6)
          << StandModelName(m) << " " << k;
  }
}

// The mapped columns dJ/dp against central differences of the steady-state currents at the
// angles of the exact composition, for every visit and every parameter of the minimal set.
TEST(KinematicInformation, MappedColumnsMatchFiniteDifferencesOfTheComposition) {
  const TestPlan plan = Tilted();
  const sim::GyroDescription gyro = Gyro();
  const InformationModel model = Model(StandModel::kKinematic);
  std::vector<InformationModel::Visit> visits;
  for (std::size_t s = 0; s < plan.starts.size(); ++s)
    for (const PlannedPosition& p : plan.starts[s].positions)
      visits.push_back({static_cast<int>(s), static_cast<int>(std::lround(p.theta_deg / 45.0)),
                        static_cast<int>(std::lround(p.phi_deg / 45.0)) % 8,
                        static_cast<int>(std::lround(plan.starts[s].base_azimuth_deg / 90.0)), 60.0,
                        30.0});
  const std::vector<InformationModel::VisitColumns> cols =
      model.MappedColumns(visits, static_cast<int>(plan.starts.size()));
  const KinematicParameterization set = MinimalKinematicSet(StopsOf(plan));
  ASSERT_EQ(model.StandNames(visits), set.names);
  const int ng = model.GyroCount();
  const int first = ng + 2 * static_cast<int>(plan.starts.size());
  const double azimuths_deg[] = {0, 90, 180, 270};
  constexpr double h = 1e-6;
  for (std::size_t v = 0; v < visits.size(); ++v) {
    const InformationModel::Visit& vi = visits[v];
    const double theta_deg = 45.0 * vi.xi, phi_deg = 45.0 * vi.z;
    ASSERT_EQ(static_cast<int>(cols[v].columns.size()), ng + 2 + set.size());
    for (int k = 0; k < set.size(); ++k) {
      ASSERT_EQ(cols[v].columns[static_cast<std::size_t>(ng + 2 + k)], first + k);
      Eigen::Vector2d J[2];
      for (int sgn = 0; sgn < 2; ++sgn) {
        Eigen::VectorXd p = Eigen::VectorXd::Zero(set.size());
        p[k] = sgn ? -h : h;
        const Eigen::Vector3d a = set.StandOf(p).AnglesAt(theta_deg, phi_deg);
        J[sgn] = sim::SteadyStateCurrents_mA(
            gyro.parameters, gyro.w0_mean_deg_h, theta_deg * kDegToRad, phi_deg * kDegToRad,
            azimuths_deg[vi.azimuth] * kDegToRad, {a(0), a(1), a(2)}, kSite);
      }
      const Eigen::Vector2d fd = (J[0] - J[1]) / (2 * h);
      const Eigen::Vector2d col = cols[v].G.col(ng + 2 + k);
      EXPECT_LT((fd - col).norm(), 1e-6 * std::max(1.0, col.norm()))
          << "visit " << v << " " << set.names[static_cast<std::size_t>(k)];
    }
  }
}

// The kinematic gauge is the kinematic fit's: mean gamma of H p over the labels = 0, so a common
// platform index (a rotation about case z) has no variance in the predicted gammas' mean.
TEST(KinematicInformation, GaugeIsTheMeanGammaOfThePredictedAngles) {
  const TestPlan plan = ReadTestPlanYaml(kData + "plans/four-azimuths.yaml");
  const std::optional<Evaluation> kin = Model(StandModel::kKinematic).EvaluatePlan(plan);
  ASSERT_TRUE(kin);
  const std::vector<StandStop> stops = StopsOf(plan);
  const Eigen::MatrixXd H = MinimalKinematicSet(stops).Jacobian(stops);
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(H.cols());
  for (int i = 2; i < H.rows(); i += 3) c += H.row(i);
  EXPECT_LT(std::sqrt(std::fabs((c * kin->stand_cov * c.transpose())(0, 0))),
            1e-6 * std::sqrt(kin->stand_cov.diagonal().maxCoeff()) * c.norm());
}

}  // namespace
}  // namespace dtg::plan_opt

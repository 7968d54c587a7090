// The plan report's unobservable parameters agree with its directions (issue 25): a parameter
// the report gives no sigma ("unobservable" in `dtgcal plan`) is named in a null direction, and
// a parameter a null direction names has no sigma. Checked for the free passport (the joint fit's
// Jacobian analysis) and the kinematic stand (the closed-form information), with and without a
// level prior, on the seed's plan, whose unobservable directions drag the gyro's parameters
// along by a few per cent only.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "dtg/app/plan_evaluate.h"
#include "dtg/parameters.h"

namespace dtg::app {
namespace {

const std::string kSeedPlan = std::string(DTG_SOURCE_DIR) + "/data/plans/eight-position.yaml";

// The joint fit's default: below it a direction is null, above it weak (listed, with sigmas).
constexpr double kNullThreshold = 1e-8;

struct Case {
  std::string stand_model;
  std::optional<double> level_prior_arcsec;
};

class PlanUnobservable : public ::testing::TestWithParam<Case> {};

TEST_P(PlanUnobservable, ParametersWithoutSigmaAreTheNullDirectionsOnes) {
  PlanRequest r;
  r.plans = {kSeedPlan};
  r.site.latitude_text = "55.75";
  r.estimate_passport = true;
  r.stand_model = GetParam().stand_model;
  r.level_prior_arcsec = GetParam().level_prior_arcsec;
  const PlanOutcome out = EvaluatePlans(r);
  ASSERT_EQ(out.reports.size(), 1u);
  const PlanReport& report = out.reports.front();
  const bool kinematic = report.stand_model == StandModel::kKinematic;

  std::set<std::string> named;
  for (const UnobservableDirection& d : report.prediction.unobservable)
    if (kinematic || d.relative_singular_value < kNullThreshold)
      named.insert(d.parameters.begin(), d.parameters.end());
  ASSERT_FALSE(named.empty()) << "the seed's plan cannot give a passport";

  std::set<std::string> without_sigma;
  const GyroCalibration& g = report.prediction.gyros.front();
  for (const ParameterEstimates::ConstEntry& e : g.parameters.Entries())
    if (e.estimate.fitted && !e.estimate.sigma) without_sigma.insert(e.info.name);
  // The drifts and the stand's parameters under the names the directions use: the free fit's
  // w0x[start] and alpha[label]; the information's w0x[k] (k the start's index) and its own
  // stand names.
  int k = 0;
  for (const PlannedStart& s : report.plan.starts) {
    const std::array<Estimate, 2>& w0 = g.drift_deg_h.at(s.id);
    for (const ParameterInfo& info : kStartDriftTable)
      if (!w0[info.index].sigma)
        without_sigma.insert(std::string(info.name) + "[" + (kinematic ? std::to_string(k) : s.id) +
                             "]");
    ++k;
  }
  for (std::size_t i = 0; i < report.stand_names.size(); ++i)
    if (!report.stand_sigma_rad[i]) without_sigma.insert(report.stand_names[i]);
  EXPECT_EQ(named, without_sigma);
}

INSTANTIATE_TEST_SUITE_P(SeedPlan, PlanUnobservable,
                         ::testing::Values(Case{"free", std::nullopt}, Case{"free", 10.0},
                                           Case{"kinematic", std::nullopt},
                                           Case{"kinematic", 10.0}));

}  // namespace
}  // namespace dtg::app

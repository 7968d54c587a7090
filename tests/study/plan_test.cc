// `dtgcal plan`: its Cramér–Rao sigmas against the Monte Carlo scatter of the joint estimator
// (the shipped study data/studies/plan-crb.yaml, 2000 trials), and the observability facts of
// model.md section 5.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "study/plan_design.h"
#include "study/study_output.h"
#include "study/study_runner.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";

TEST(Plan, PredictedSigmasMatchJointMonteCarloWithinTenPercent) {
  const study::StudySpec spec = study::ReadStudySpec(kData + "studies/plan-crb.yaml");
  ASSERT_GE(spec.TotalTrials(), 2000);
  const std::string csv = study::TrialsCsvHeader(spec) +
                          study::FormatTrialsCsvRows(spec, study::RunTrials(spec, {}));
  const nlohmann::json s = nlohmann::json::parse(study::SummarizeTrialsCsv(spec, csv));
  const nlohmann::json& joint = s["points"][0]["methods"]["joint"];
  ASSERT_EQ(joint["failures"], 0);

  ScratchDir dir;
  const CommandResult r = RunDtgcal({"plan", kData + "plans/four-azimuths.yaml", "--lat", "55.75",
                                     "--height", "150", "--gyro", kData + "gyros/table2-white.yaml",
                                     "--json", dir.File("p.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json plan = nlohmann::json::parse(ReadFile(dir.File("p.json")));
  EXPECT_EQ(plan["format"], "dtg-plan-report/1");
  EXPECT_EQ(plan["rank"], 24);
  for (const char* p : study::kScoredParameters) {
    const double predicted = plan["parameters"][p]["sigma"];
    const double scatter = joint["parameters"][p]["scatter"];
    EXPECT_NEAR(scatter / predicted, 1.0, 0.10) << p << " predicted " << predicted << " MC " << scatter;
  }
}

// model.md section 5: the seed's plan cannot estimate the passport; 4 azimuths + a 10-arcsec
// level prior can.
TEST(Plan, PassportObservabilityOfTheSeedPlanAndOfFourAzimuths) {
  ScratchDir dir;
  const CommandResult r = RunDtgcal({"plan", kData + "plans/eight-position.yaml",
                                     kData + "plans/four-azimuths.yaml", "--lat", "55.75",
                                     "--estimate-passport", "--level-prior-arcsec", "10", "--json",
                                     dir.File("p.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("p.json")));
  ASSERT_EQ(j.size(), 2u);
  EXPECT_FALSE(j[0]["unobservable"].empty());
  EXPECT_LT(j[0]["rank"].get<int>(), j[0]["parameter_count"].get<int>());
  EXPECT_EQ(j[1]["rank"], j[1]["parameter_count"]);
  EXPECT_EQ(j[1]["parameter_count"], 8 + 8 * 2 + 8 * 3);
  EXPECT_TRUE(j[1]["passport"]["2C"]["gamma_deg"]["sigma"].is_number());
  EXPECT_GT(j[1]["duration_s"].get<double>(), 32 * 90.0);
}

TEST(Plan, BadInputRefused) {
  EXPECT_EQ(RunDtgcal({"plan", kData + "plans/eight-position.yaml"}).exit_code, 2);  // no site
  EXPECT_EQ(RunDtgcal({"plan", "/nonexistent.yaml", "--lat", "55"}).exit_code, 2);
  EXPECT_EQ(RunDtgcal({"plan", kData + "plans/eight-position.yaml", "--lat", "55",
                       "--sigma-current-mA", "0"})
                .exit_code,
            2);
}

}  // namespace
}  // namespace dtg::test

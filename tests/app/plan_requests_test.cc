// The plan workflows' file inputs (dtg/app/plan_evaluate.h, plan_optimize.h): the entry reads the
// Allan analysis and the gyro specification it is given by path, so a front end hands over the
// path and the mistakes in the file come back naming the file (and line) as the readers word them.
#include <gtest/gtest.h>

#include <string>

#include "dtg/app/plan_evaluate.h"
#include "dtg/app/plan_optimize.h"
#include "dtg/error.h"
#include "support/request_errors.h"
#include "support/test_support.h"

namespace dtg::app {
namespace {

using test::ErrorOf;
using test::ExpectField;

const std::string kSeedPlan = std::string(DTG_SOURCE_DIR) + "/data/plans/eight-position.yaml";

PlanRequest SeedPlan() {
  PlanRequest r;
  r.plans = {kSeedPlan};
  r.site.latitude_text = "55.75";
  return r;
}

bool Contains(const Error& e, const std::string& text) {
  return std::string(e.what()).find(text) != std::string::npos;
}

TEST(PlanRequest, TheAllanFileIsReadByTheEntry) {
  test::ScratchDir dir;
  dir.Write("a.json",
            R"({"format": "dtg-allan/1", "dwell": {"recommended_s": 120, "bottom_reached": true,)"
            R"( "series": "1/1A/x"}})");
  PlanRequest r = SeedPlan();
  r.allan = dir.File("a.json");
  const PlanOutcome out = EvaluatePlans(r);
  ASSERT_TRUE(out.dwell.has_value());
  EXPECT_EQ(out.dwell->dwell_s, 120.0);
  EXPECT_TRUE(out.dwell->bottom_reached);
  EXPECT_EQ(out.json["dwell"]["recommended_s"].get<double>(), 120.0);
  EXPECT_EQ(out.json["dwell"]["series"], "1/1A/x");
  // The shipped seed plan dwells 60 s at every position.
  EXPECT_EQ(out.json["dwell"]["plan_min_s"].get<double>(), 60.0);
  EXPECT_EQ(out.json["dwell"]["plan_max_s"].get<double>(), 60.0);
}

TEST(PlanRequest, ABadAllanFileIsNamedWithItsField) {
  test::ScratchDir dir;
  PlanRequest r = SeedPlan();
  dir.Write("report.json", R"({"format": "dtg-plan-report/1"})");
  r.allan = dir.File("report.json");
  const Error other = ErrorOf([&] { EvaluatePlans(r); });
  EXPECT_EQ(other.id(), "allan.format");
  EXPECT_TRUE(Contains(other, r.allan)) << other.what();
  dir.Write("neg.json",
            R"({"format": "dtg-allan/1", "dwell": {"recommended_s": -5, "bottom_reached": true}})");
  r.allan = dir.File("neg.json");
  const Error negative = ErrorOf([&] { EvaluatePlans(r); });
  EXPECT_EQ(negative.id(), "allan.dwell");
  EXPECT_TRUE(Contains(negative, r.allan + ": dwell.recommended_s")) << negative.what();
  // A file and a value read already: which one is meant is the caller's to say.
  r.allan_dwell = allan::DwellRecommendation{60.0, true, "x"};
  ExpectField(ErrorOf([&] { r.Validate(); }), "request.allan", "allan");
  // The report written over the analysis: refused before either is touched.
  r.allan_dwell.reset();
  r.json = r.allan;
  EXPECT_EQ(ErrorOf([&] { EvaluatePlans(r); }).id(), "request.output-clash");
  EXPECT_EQ(test::ReadFile(r.allan),
            R"({"format": "dtg-allan/1", "dwell": {"recommended_s": -5, "bottom_reached": true}})");
}

PlanOptimizeRequest SmallSearch() {
  PlanOptimizeRequest r;
  r.site.latitude_text = "55.75";
  r.theta_deg = {0.0, 90.0};
  r.restarts = 3;
  return r;
}

TEST(PlanOptimizeRequest, TheSpecificationIsReadByTheEntry) {
  test::ScratchDir dir;
  dir.Write("spec.yaml",
            "format: dtg-gyro-spec/1\nparameters:\n  Kx: {nominal: 75, tolerance: 0.5}\n"
            "  wgx: {nominal: 2, tolerance: 0.1}\n  w0x: {nominal: 0, tolerance: 2}\n");
  PlanOptimizeRequest r = SmallSearch();
  r.spec = dir.File("spec.yaml");
  const PlanOptimizeOutcome out = OptimizePlan(r);
  // Each listed tolerance scales its sigma; the others are not scored.
  EXPECT_EQ(out.search.scale.at("Kx"), 0.5);
  EXPECT_EQ(out.search.scale.at("wgx"), 0.1);
  EXPECT_EQ(out.search.scale.count("Ky"), 0u);
  const nlohmann::ordered_json& factor = out.report.json["optimize"]["scale_factor"];
  EXPECT_DOUBLE_EQ(factor["Kx"].get<double>(), 1 / 0.5);
  EXPECT_DOUBLE_EQ(factor["wgx"].get<double>(), 1 / 0.1);
  EXPECT_EQ(factor["Ky"].get<double>(), 0.0);
}

TEST(PlanOptimizeRequest, ABadSpecificationIsNamedWithItsLine) {
  test::ScratchDir dir;
  dir.Write("spec.yaml",
            "format: dtg-gyro-spec/1\nparameters:\n  Kx: {nominal: 75, tolerance: 0.5}\n"
            "  Kz: {nominal: 1, tolerance: 1}\n");
  PlanOptimizeRequest r = SmallSearch();
  r.spec = dir.File("spec.yaml");
  const Error e = ErrorOf([&] { OptimizePlan(r); });
  EXPECT_EQ(e.id(), "spec.parameter");
  EXPECT_TRUE(Contains(e, r.spec + ":4:3: 'Kz'")) << e.what();
  // A specification and tolerances by name exclude each other.
  r.scale = {{"Kx", 0.5}};
  ExpectField(ErrorOf([&] { r.Validate(); }), "request.spec", "spec");
  // The plan written over the specification: refused before it is read.
  r.scale.clear();
  r.out = r.spec;
  EXPECT_EQ(ErrorOf([&] { OptimizePlan(r); }).id(), "request.output-clash");
}

}  // namespace
}  // namespace dtg::app

// What the plan workflow (dtg/app/plan_evaluate.h) reports for one test plan: the Cramér–Rao
// prediction of plan design (dtg/study/plan_design.h) with the stand time of the plan as the
// sequencer would run it, and its dtg-plan-report/1 JSON (docs/formats.md).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "dtg/calibration.h"
#include "dtg/plan.h"
#include "dtg/stand_time.h"
#include "dtg/study/plan_design.h"

namespace dtg::app {

struct PlanReport {
  std::string path;  // the plan's file, as given ("" for a plan made in memory)
  TestPlan plan;
  CalibrationResult prediction;
  Eigen::Vector2d row_sigma_mA = Eigen::Vector2d::Zero();
  double duration_s = 0;  // planned stand time from the home position, default rig timing
  StandTimeSplit time;    // its split (dtg/stand_time.h)
  // With the passport estimated: the stand model, its parameters' names and 1-sigma (rad; free:
  // alpha/beta/gamma per label, also in prediction.passport_deg; kinematic: the minimal set,
  // nullopt where not determined).
  StandModel stand_model = StandModel::kFree;
  std::vector<std::string> stand_names;
  std::vector<std::optional<double>> stand_sigma_rad;
};

// With options.estimate_passport and the kinematic stand model the prediction is the closed-form
// information (plan_opt::InformationModel::AnalysePlan: the same bound, which the joint fit
// cannot give for a kinematic stand), else plan design's joint fit. `passport_source` names the
// passport in a refusal (PassportForFit: a free one that lacks a position of the plan).
PlanReport MakePlanReport(const std::string& path, const TestPlan& plan,
                          const sim::GyroDescription& gyro, const StandPassport& passport,
                          const Site& site, const study::PlanDesignOptions& options,
                          const std::string& passport_source = "passport");

nlohmann::ordered_json PlanReportJson(const PlanReport& report);

// {"travel", "spin_up", "settle", "dwell", "operator" (s), "index_steps", "base_turns"}.
nlohmann::ordered_json StandTimeJson(const StandTimeSplit& t);

}  // namespace dtg::app

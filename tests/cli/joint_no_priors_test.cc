// Eight base azimuths with the passport estimated and no priors leave the group tilts weak
// (docs/physics.md section 11): the cost is nearly flat there, and the fit ran out of iterations
// until inner constraints held them (a fit out of iterations is tested in
// tests/estimators/calibrate_test.cc, Calibrate.FitOutOfIterationsIsNeverAnAnswer).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

#include "support/test_support.h"

namespace dtg::test {
namespace {

TEST(JointNoPriors, WeakGroupTiltsAreHeldAndTheFitConverges) {
  ScratchDir dir;
  const std::string data = std::string(DTG_SOURCE_DIR) + "/data/";
  std::string plan = ReadFile(data + "plans/four-azimuths.yaml");
  const std::string from = "base_azimuths_deg: [0, 90, 180, 270]";
  ASSERT_NE(plan.find(from), std::string::npos);
  plan.replace(plan.find(from), from.size(),
               "base_azimuths_deg: [0, 45, 90, 135, 180, 225, 270, 315]");
  dir.Write("p8.yaml", plan);
  const CommandResult sim = RunDtgcal({"simulate", "--plan", dir.File("p8.yaml"), "--gyro",
                                       data + "gyros/table2-white.yaml", "--lat", "55.75", "--seed",
                                       "3", "--level", "means", "--csv", dir.File("m.csv")});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  // No priors: the fit holds the stand's common rotation about z and the tilt common to each
  // start's positions (the two theta groups: 2 x 2) by inner constraints and converges; the
  // simulated stand is ideal, so every angle is within 4.5 sigma of 0 and each held tilt's mean
  // is 0 to round-off.
  const CommandResult r = RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--method",
                                     "joint", "--estimate-passport", "--json", dir.File("o.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("o.json")));
  EXPECT_EQ(j["fit"]["inner_constraints"].size(), 5u) << j["fit"].dump();
  double mean_alpha_1 = 0.0;
  for (const auto& [label, e] : j["passport"].items()) {
    for (const char* k : {"alpha_deg", "beta_deg", "gamma_deg"})
      EXPECT_LT(std::fabs(e[k]["value"].get<double>()), 4.5 * e[k]["sigma"].get<double>())
          << label << " " << k;
    if (label[0] == '1') mean_alpha_1 += e["alpha_deg"]["value"].get<double>() / 4;
  }
  EXPECT_LT(std::fabs(mean_alpha_1), 1e-9);
}

}  // namespace
}  // namespace dtg::test

// A joint fit that runs out of iterations is not an answer: exit 3 naming the weak directions,
// or the last iterate with --allow-unobservable. Eight base azimuths with the passport estimated
// and no priors leave the group tilts weak (docs/physics.md section 11): the cost is nearly flat
// there.
#include <gtest/gtest.h>

#include <fstream>

#include "support/test_support.h"

namespace dtg::test {
namespace {

TEST(JointNoConvergence, ExitThreeEvenWithAllowUnobservable) {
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
  const CommandResult r = RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--method",
                                     "joint", "--estimate-passport", "--json", dir.File("o.json")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("alpha["), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(dir.File("o.json")));
  const CommandResult allowed =
      RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--method", "joint",
                 "--estimate-passport", "--allow-unobservable", "--json", dir.File("o.json")});
  // --allow-unobservable admits unobservable directions in a converged fit only: a fit that did
  // not converge is never an answer (exit 3, no file).
  EXPECT_EQ(allowed.exit_code, 3) << allowed.err;
  EXPECT_NE(allowed.err.find("did not converge"), std::string::npos) << allowed.err;
  EXPECT_FALSE(FileExists(dir.File("o.json")));
}

}  // namespace
}  // namespace dtg::test

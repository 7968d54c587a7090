// Certify in process (dtg/app/certify.h) on the sim backend: the first-order world, the shipped
// eight-position plan, a scratch archive. The stored result's Kx is scored against the Table 2
// gyro the simulator measured, read through the simulator's own gyro reader.
#include "dtg/app/certify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/sim/gyro_description.h"
#include "support/test_support.h"

namespace dtg::app {
namespace {

CertifyRequest FirstOrderCertify(const test::ScratchDir& dir) {
  CertifyRequest o;
  o.run.backend = "sim";
  o.run.sim_model = "first-order";
  o.run.archive = dir.File("archive.db");
  return o;
}

TEST(Certify, SimFirstOrderStoresOneResultWithinFiveSigmaOfTheTable2Gyro) {
  test::ScratchDir dir;
  const CertifyRequest o = FirstOrderCertify(dir);
  int finished = 0;
  CertifyHooks hooks;
  hooks.run_finished = [&](const RunStatus& s) {
    ++finished;
    EXPECT_EQ(s.outcome, RunOutcome::kComplete);
  };
  const CertifyResult r = Certify(o, hooks);
  EXPECT_EQ(finished, 1);
  EXPECT_EQ(r.run.outcome, RunOutcome::kComplete);
  EXPECT_EQ(r.session_name.rfind("certify-", 0), 0u) << r.session_name;
  EXPECT_EQ(r.result.method, Method::kAnalytic);

  hw::Archive archive(o.run.archive, false);
  const std::optional<hw::SessionRecord> session = archive.FindSession(r.session_name);
  ASSERT_TRUE(session);
  EXPECT_EQ(session->state, "complete");
  const std::vector<hw::ResultRecord> results = archive.Results(session->id);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].id, r.result_id);

  const sim::GyroDescription truth =
      sim::ReadGyroDescriptionYaml(std::string(DTG_SOURCE_DIR) + "/data/gyros/table2.yaml");
  const nlohmann::json stored = nlohmann::json::parse(results[0].json);
  ASSERT_EQ(stored.at("gyros").size(), 1u);
  const nlohmann::json& kx = stored.at("gyros").at(0).at("parameters").at("Kx");
  const double value = kx.at("value").get<double>();
  const double sigma = kx.at("sigma").get<double>();
  ASSERT_GT(sigma, 0.0);
  EXPECT_LT(std::abs(value - truth.parameters.scale_deg_h_mA[kKx]), 5.0 * sigma)
      << "Kx " << value << " +- " << sigma << ", truth " << truth.parameters.scale_deg_h_mA[kKx];
  EXPECT_EQ(stored.at("fit").at("session").get<std::string>(), r.session_name);
}

TEST(Certify, ResumeOfACompletedSessionRunsNothingAndSolvesAgain) {
  test::ScratchDir dir;
  CertifyRequest o = FirstOrderCertify(dir);
  const CertifyResult first = Certify(o);
  ASSERT_EQ(first.run.outcome, RunOutcome::kComplete);

  RunOptions resume;
  resume.archive = o.run.archive;
  resume.resume = first.session_name;
  const RunStatus again = RunSession(resume);
  EXPECT_EQ(again.outcome, RunOutcome::kAlreadyComplete);
  EXPECT_EQ(again.session_name, first.session_name);
  EXPECT_EQ(again.report.measured, 0);

  o.run.resume = first.session_name;
  const CertifyResult second = Certify(o);
  EXPECT_EQ(second.run.outcome, RunOutcome::kAlreadyComplete);
  EXPECT_EQ(second.session_name, first.session_name);
  EXPECT_NE(second.result_id, first.result_id);
  hw::Archive archive(o.run.archive, false);
  EXPECT_EQ(archive.Sessions().size(), 1u);
  EXPECT_EQ(archive.Results(archive.FindSession(first.session_name)->id).size(), 2u);
  // The same measurements give the same calibration.
  EXPECT_EQ(second.result.gyros.at(0).parameters.at("Kx").value,
            first.result.gyros.at(0).parameters.at("Kx").value);
}

TEST(Certify, ResumeOfAnUnknownSessionIsBadInput) {
  test::ScratchDir dir;
  CertifyRequest o = FirstOrderCertify(dir);
  Certify(o);
  RunOptions resume;
  resume.archive = o.run.archive;
  resume.resume = "no-such-session";
  try {
    RunSession(resume);
    FAIL() << "resumed";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "archive.no-session");
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
  }
}

}  // namespace
}  // namespace dtg::app

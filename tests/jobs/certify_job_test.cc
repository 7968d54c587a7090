// The certify job (dtg/jobs/certify_job.h): a bad field of the job, of certify or of the
// certificate is refused before the run (no archive is created), and a job with out_dir stores
// the result, says so, then writes the certificate of the session its run named.
#include "dtg/jobs/certify_job.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "dtg/error.h"
#include "support/request_errors.h"
#include "support/test_support.h"

namespace dtg::jobs {
namespace {

using test::ErrorOf;
using test::ExpectField;

CertifyJobRequest FirstOrderJob(const test::ScratchDir& dir) {
  CertifyJobRequest r;
  r.certify.run.backend = "sim";
  r.certify.run.sim_model = "first-order";
  r.certify.run.archive = dir.File("archive.db");
  r.out_dir = dir.File("cert");
  r.pdf = false;  // no Chromium needed
  return r;
}

TEST(CertifyJobRequest, EachBadFieldIsRefusedBeforeTheRun) {
  test::ScratchDir dir;
  dir.Write("spec.yaml",
            "format: dtg-gyro-spec/1\nparameters:\n  Kx: {nominal: 75, tolerance: 0.5}\n");
  EXPECT_NO_THROW(FirstOrderJob(dir).Validate());
  auto refused = [&](const std::function<void(CertifyJobRequest&)>& edit) {
    CertifyJobRequest r = FirstOrderJob(dir);
    edit(r);
    const Error e = ErrorOf([&] { Certify(r); });
    EXPECT_FALSE(test::FileExists(r.certify.run.archive)) << e.what();
    return e;
  };
  // A specification without a certificate: certify's plausibility check alone, no refusal.
  {
    CertifyJobRequest r = FirstOrderJob(dir);
    r.out_dir.clear();
    r.certify.spec_file = dir.File("spec.yaml");
    EXPECT_NO_THROW(r.Validate());
  }
  // Certify's own fields and the certificate's are the job's too.
  ExpectField(refused([](auto& r) { r.certify.method = "quantum"; }), "request.method", "method");
  ExpectField(refused([](auto& r) { r.certify.fit.consistency_alpha = 2.0; }),
              "request.consistency_alpha", "consistency_alpha");
  // Certify's json written where the certificate's JSON goes, or its csv over the specification.
  const Error json =
      refused([](auto& r) { r.certify.json_file = r.out_dir + "/certificate.json"; });
  EXPECT_EQ(json.id(), "request.output-clash");
  EXPECT_NE(std::string(json.what()).find("json"), std::string::npos) << json.what();
  EXPECT_NE(std::string(json.what()).find("out_dir"), std::string::npos) << json.what();
  const Error csv = refused([&](auto& r) {
    r.certify.spec_file = dir.File("spec.yaml");
    r.certify.csv_file = r.certify.spec_file;
  });
  EXPECT_EQ(csv.id(), "request.output-clash");
  EXPECT_NE(std::string(csv.what()).find("spec_file"), std::string::npos) << csv.what();
  // What the certificate's targets allow to know: an existing certificate, a bad specification.
  std::filesystem::create_directories(dir.File("old"));
  dir.Write("old/certificate.html", "");
  ExpectField(refused([&](auto& r) { r.out_dir = dir.File("old"); }), "report.exists", "out_dir");
  dir.Write("bad.yaml", "format: dtg-gyro-spec/1\nparameters:\n  Kz: {nominal: 1, tolerance: 1}\n");
  EXPECT_EQ(refused([&](auto& r) { r.certify.spec_file = dir.File("bad.yaml"); }).id(),
            "spec.parameter");
  // A specification with plausible ranges only has nothing for the certificate to decide on.
  dir.Write("plausible.yaml",
            "format: dtg-gyro-spec/1\nparameters:\n  Kx: {plausible: [50, 100]}\n");
  EXPECT_EQ(refused([&](auto& r) { r.certify.spec_file = dir.File("plausible.yaml"); }).id(),
            "spec.no-limits");
}

TEST(CertifyJob, StoresTheResultThenWritesTheCertificateOfItsSession) {
  test::ScratchDir dir;
  const CertifyJobRequest r = FirstOrderJob(dir);
  int certified = 0;
  CertifyJobHooks hooks;
  hooks.certified = [&](const app::CertifyResult& c) {
    ++certified;
    EXPECT_GT(c.result_id, 0);
    // Said before the certificate is written.
    EXPECT_FALSE(test::FileExists(dir.File("cert/certificate.json")));
  };
  const CertifyJobOutcome out = Certify(r, hooks);
  EXPECT_EQ(certified, 1);
  EXPECT_EQ(out.certify.run.outcome, app::RunOutcome::kComplete);
  ASSERT_TRUE(out.report.has_value());
  EXPECT_EQ(out.report->json, dir.File("cert/certificate.json"));
  EXPECT_TRUE(test::FileExists(out.report->html));
  EXPECT_TRUE(out.report->pdf.empty());
  const nlohmann::json c = nlohmann::json::parse(test::ReadFile(out.report->json));
  EXPECT_EQ(c["session"]["name"], out.certify.session_name);
  EXPECT_EQ(c["session"]["archive"], r.certify.run.archive);
  EXPECT_EQ(c["result"]["id"].get<std::int64_t>(), out.certify.result_id);
  EXPECT_EQ(c["certificate_number"], out.report->certificate_number);
}

TEST(CertifyJob, WithoutAnOutputDirectoryNoCertificateIsWritten) {
  test::ScratchDir dir;
  CertifyJobRequest r = FirstOrderJob(dir);
  r.out_dir.clear();
  const CertifyJobOutcome out = Certify(r);
  EXPECT_GT(out.certify.result_id, 0);
  EXPECT_FALSE(out.report.has_value());
  EXPECT_FALSE(test::FileExists(dir.File("cert")));
}

}  // namespace
}  // namespace dtg::jobs

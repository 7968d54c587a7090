// The report and history requests (dtg/report/report_writer.h, history.h): each bad field is bad
// input naming it, an output that is the archive is refused before it is opened, and an existing
// certificate or a missing Chromium name the field that helps.
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <string>

#include "dtg/error.h"
#include "dtg/report/history.h"
#include "dtg/report/report_writer.h"
#include "support/request_errors.h"
#include "support/test_support.h"

namespace dtg::report {
namespace {

using test::ErrorOf;
using test::ExpectField;

ReportRequest GoodReport(const test::ScratchDir& dir) {
  ReportRequest r;
  r.certificate.archive = dir.File("a.db");
  r.certificate.session = "run1";
  r.out_dir = dir.File("cert");
  r.pdf = false;
  return r;
}

TEST(ReportRequest, EachBadFieldIsNamed) {
  test::ScratchDir dir;
  EXPECT_NO_THROW(GoodReport(dir).Validate());
  auto with = [&](const std::function<void(ReportRequest&)>& edit) {
    ReportRequest r = GoodReport(dir);
    edit(r);
    return ErrorOf([&] { r.Validate(); });
  };
  ExpectField(with([](auto& r) { r.certificate.archive.clear(); }), "request.archive", "archive");
  // The session is the certificate's to check (certify names it after its run).
  ReportRequest no_session = GoodReport(dir);
  no_session.certificate.session.clear();
  EXPECT_NO_THROW(no_session.Validate());
  ExpectField(ErrorOf([&] { WriteReport(no_session); }), "request.session", "session");
  ExpectField(with([](auto& r) { r.out_dir.clear(); }), "request.out_dir", "out_dir");
  const Error clash =
      with([&](auto& r) { r.certificate.spec_file = r.out_dir + "/certificate.json"; });
  EXPECT_EQ(clash.id(), "request.output-clash");
  EXPECT_NE(std::string(clash.what()).find("spec_file"), std::string::npos) << clash.what();
  EXPECT_NE(std::string(clash.what()).find("out_dir"), std::string::npos) << clash.what();
}

TEST(ReportRequest, AnExistingCertificateNamesTheOutputDirectory) {
  test::ScratchDir dir;
  ReportRequest r = GoodReport(dir);
  r.out_dir = dir.path();
  dir.Write("certificate.json", "{}\n");
  const Error e = ErrorOf([&] { CheckReportTargets(r); });
  ExpectField(e, "report.exists", "out_dir");
  ASSERT_EQ(e.facts().remedies.size(), 1u);
  EXPECT_EQ(e.facts().remedies[0].field, "out_dir");
}

TEST(ReportRequest, NoChromiumNamesTheSwitchThatLeavesThePdfOut) {
  test::ScratchDir dir;
  ::setenv("DTGCAL_CHROMIUM", dir.File("no-such-chromium").c_str(), 1);
  ReportRequest r = GoodReport(dir);
  r.pdf = true;
  const Error e = ErrorOf([&] { CheckReportTargets(r); });
  ::unsetenv("DTGCAL_CHROMIUM");
  ExpectField(e, "report.chromium", "pdf");
  ASSERT_EQ(e.facts().remedies.size(), 1u);
  EXPECT_EQ(e.facts().remedies[0].field, "pdf");
  EXPECT_EQ(e.facts().remedies[0].value, "false");
  EXPECT_NE(std::string(e.what()).find("pdf=false"), std::string::npos) << e.what();
}

TEST(HistoryRequest, EachBadFieldIsNamed) {
  test::ScratchDir dir;
  HistoryRequest r;
  r.archive = dir.File("a.db");
  r.gyro = "SN1";
  EXPECT_NO_THROW(r.Validate());
  HistoryRequest no_gyro = r;
  no_gyro.gyro.clear();
  ExpectField(ErrorOf([&] { History(no_gyro); }), "request.gyro", "gyro");
  HistoryRequest no_archive = r;
  no_archive.archive.clear();
  ExpectField(ErrorOf([&] { History(no_archive); }), "request.archive", "archive");
  HistoryRequest clash = r;
  clash.json = dir.File("h.json");
  clash.plot = clash.json;
  const Error e = ErrorOf([&] { History(clash); });
  EXPECT_EQ(e.id(), "request.output-clash");
  EXPECT_FALSE(test::FileExists(r.archive));  // refused before the archive was opened
}

}  // namespace
}  // namespace dtg::report

// The workflow requests of dtg_app (export, sessions, passports, emulator, run's backend, allan's
// entry): a bad value of a field is bad input with the id request.<field> (or the area's
// established id) and the facts naming the field, before any file is read or written.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "dtg/allan/allan_run.h"
#include "dtg/app/allan.h"
#include "dtg/app/backend.h"
#include "dtg/app/emulator.h"
#include "dtg/app/passport_list.h"
#include "dtg/app/session_export.h"
#include "dtg/app/session_list.h"
#include "dtg/app/session_run.h"
#include "dtg/error.h"
#include "support/request_errors.h"
#include "support/test_support.h"

namespace dtg::app {
namespace {

using test::ErrorOf;
using test::ExpectField;

SessionExportRequest GoodExport(const test::ScratchDir& dir) {
  SessionExportRequest r;
  r.archive = dir.File("a.db");
  r.session = "s";
  r.csv = dir.File("m.csv");
  return r;
}

TEST(ExportRequest, EachBadFieldIsNamed) {
  test::ScratchDir dir;
  EXPECT_NO_THROW(GoodExport(dir).Validate());
  auto with = [&](const std::function<void(SessionExportRequest&)>& edit) {
    SessionExportRequest r = GoodExport(dir);
    edit(r);
    return ErrorOf([&] { r.Validate(); });
  };
  ExpectField(with([](auto& r) { r.batches = 1; }), "request.batches", "batches");
  ExpectField(with([](auto& r) { r.batches = 1001; }), "request.batches", "batches");
  ExpectField(with([](auto& r) { r.lock_repeatability_arcsec = -1.0; }),
              "request.lock_repeatability_arcsec", "lock_repeatability_arcsec");
  ExpectField(with([](auto& r) { r.lock_repeatability_arcsec = std::nan(""); }),
              "request.lock_repeatability_arcsec", "lock_repeatability_arcsec");
  ExpectField(with([](auto& r) { r.archive.clear(); }), "request.archive", "archive");
  ExpectField(with([](auto& r) { r.session.clear(); }), "request.session", "session");
  // The range's facts: [2, 1000] as the export's options state it.
  const Error batches = with([](auto& r) { r.batches = 0; });
  EXPECT_EQ(batches.facts().value, "0");
  EXPECT_EQ(batches.facts().allowed, "[2, 1000]");
  // An output that is the archive: refused by the request, before the archive is opened.
  const Error clash = with([&](auto& r) { r.samples = r.archive; });
  EXPECT_EQ(clash.id(), "request.output-clash");
  EXPECT_NE(std::string(clash.what()).find("samples"), std::string::npos) << clash.what();
  // Export validates first: no file is created for a bad request.
  SessionExportRequest bad = GoodExport(dir);
  bad.batches = 1;
  EXPECT_THROW(Export(bad), Error);
  EXPECT_FALSE(test::FileExists(bad.csv));
}

TEST(SessionListRequest, TheArchiveIsRequired) {
  ExpectField(ErrorOf([] { ListSessions(SessionListRequest{}); }), "request.archive", "archive");
}

TEST(PassportListRequest, TheArchiveIsRequiredAndTheFitIsReadFromEachVersion) {
  ExpectField(ErrorOf([] { ListPassports(PassportListRequest{}); }), "request.archive", "archive");
  test::ScratchDir dir;
  PassportListRequest r;
  r.archive = dir.File("a.db");
  {
    hw::Archive archive(r.archive, true);
    archive.AppendPassport(
        "S1", "free", R"(["run1", "run2"])",
        R"({"estimation": {"rows": 48, "chi2": 30.5, "dof": 25, "p_value": 0.2}})");
    archive.AppendPassport("S2", "kinematic", "[]", R"({"stand": "S2"})");  // no estimation
  }
  const std::vector<PassportListing> all = ListPassports(r);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].record.stand_serial, "S1");
  EXPECT_EQ(all[0].record.version, 1);
  EXPECT_EQ(all[0].rows, 48.0);
  EXPECT_EQ(all[0].chi2, 30.5);
  EXPECT_EQ(all[0].dof, 25.0);
  EXPECT_EQ(all[0].p_value, 0.2);
  EXPECT_EQ(all[0].sources, (std::vector<std::string>{"run1", "run2"}));
  EXPECT_TRUE(std::isnan(all[1].chi2));
  EXPECT_TRUE(all[1].sources.empty());
  r.stand = "S2";
  ASSERT_EQ(ListPassports(r).size(), 1u);
  EXPECT_EQ(ListPassports(r)[0].record.model, "kinematic");
}

EmulatorRequest GoodEmulator() {
  EmulatorRequest r;
  r.address = "127.0.0.1:0";
  r.sim_model = "first-order";
  return r;
}

TEST(EmulatorRequest, EachBadFieldIsNamed) {
  EXPECT_NO_THROW(GoodEmulator().Validate());
  auto with = [](const std::function<void(EmulatorRequest&)>& edit) {
    EmulatorRequest r = GoodEmulator();
    edit(r);
    return ErrorOf([&] { r.Validate(); });
  };
  const Error neither = with([](auto& r) { r.address.clear(); });
  ExpectField(neither, "request.address", "address");
  ASSERT_EQ(neither.facts().remedies.size(), 2u);  // address or pty=true
  EXPECT_EQ(neither.facts().remedies[1].field, "pty");
  EXPECT_EQ(neither.facts().remedies[1].value, "true");
  ExpectField(with([](auto& r) { r.pty = true; }), "request.address", "address");
  ExpectField(with([](auto& r) { r.sample_rate_hz = 0.0; }), "request.sample_rate_hz",
              "sample_rate_hz");
  ExpectField(with([](auto& r) { r.sample_rate_hz = 20000.0; }), "request.sample_rate_hz",
              "sample_rate_hz");
  ExpectField(with([](auto& r) { r.idle_timeout_s = -1.0; }), "request.idle_timeout_s",
              "idle_timeout_s");
  ExpectField(with([](auto& r) { r.time_scale = "fast"; }), "request.time_scale", "time_scale");
  ExpectField(with([](auto& r) { r.time_scale = "-2"; }), "request.time_scale", "time_scale");
  ExpectField(with([](auto& r) { r.sim_model = "quantum"; }), "sim.model", "sim_model");
  ExpectField(with([](auto& r) { r.faults = "garble:p=2"; }), "faults.bad-number", "faults");
  ExpectField(with([](auto& r) { r.faults = "meteor"; }), "faults.unknown", "faults");
  ExpectField(with([](auto& r) {
                r.site.latitude_text = "55";
                r.site.site_file = "site.yaml";
              }),
              "request.site", "lat_deg");
}

// emulator --firmware (docs/firmware.md): the chip is wired to the dynamic model, and only the
// link faults apply; a program without simavr (this test links no dtg_hil) names the field.
TEST(EmulatorRequest, WhatAFirmwareAllowsIsNamed) {
  EmulatorRequest r = GoodEmulator();
  r.firmware = "fw.elf";
  ExpectField(ErrorOf([&] { r.Validate(); }), "request.sim_model", "sim_model");
  r.sim_model = "physics";
  r.faults = "stuck:move=2";
  ExpectField(ErrorOf([&] { r.Validate(); }), "request.faults", "faults");
  r.faults = "garble:p=0.1";
  EXPECT_NO_THROW(r.Validate());
  ExpectField(ErrorOf([&] { OpenEmulator(r); }), "request.firmware", "firmware");
}

TEST(EmulatorRequest, AnAddressOffTheLoopbackIsNamed) {
  EmulatorRequest r = GoodEmulator();
  r.address = "10.0.0.1:5025";
  ExpectField(ErrorOf([&] { OpenEmulator(r); }), "emulator.address", "address");
}

TEST(BackendRequest, SpecAndOptionsNameTheirFields) {
  ExpectField(ErrorOf([] { ParseBackendSpec("usb:/dev/x"); }), "request.backend", "backend");
  ExpectField(ErrorOf([] { ParseBackendSpec("tcp:host:"); }), "request.backend", "backend");
  BackendSpec serial;
  serial.kind = BackendSpec::Kind::kSerial;
  ExpectField(ErrorOf([&] { serial.Validate(); }), "request.backend", "backend");
  auto with = [](const std::function<void(BackendOptions&)>& edit) {
    BackendOptions b;
    edit(b);
    return ErrorOf([&] { b.Validate(); });
  };
  EXPECT_NO_THROW(BackendOptions{}.Validate());
  ExpectField(with([](auto& b) { b.reply_timeout_s = 0.0; }), "request.reply_timeout_s",
              "reply_timeout_s");
  ExpectField(with([](auto& b) { b.link_timeout_s = 1e6; }), "request.link_timeout_s",
              "link_timeout_s");
  ExpectField(with([](auto& b) { b.run_number = -1; }), "request.run_number", "run_number");
  ExpectField(with([](auto& b) { b.faults = "stuck"; }), "faults.missing-key", "faults");
}

TEST(RunRequest, TheBackendAndItsOptionsAreCheckedBeforeTheArchiveIsCreated) {
  test::ScratchDir dir;
  RunOptions o;
  o.archive = dir.File("a.db");
  o.backend = "sim";
  o.time_scale = "0";
  ExpectField(ErrorOf([&] { RunSession(o); }), "request.time_scale", "time_scale");
  o.time_scale = "max";
  o.backend = "modem:1";
  ExpectField(ErrorOf([&] { RunSession(o); }), "request.backend", "backend");
  EXPECT_FALSE(test::FileExists(o.archive));
}

TEST(AllanEntry, AnOutputThatIsTheSamplesIsRefusedBeforeReading) {
  test::ScratchDir dir;
  dir.Write("raw.csv", "start,position,t_s,Jx_mA,Jy_mA\n");
  allan::AllanRequest r;
  r.samples = dir.File("raw.csv");
  r.json = r.samples;
  const Error e = ErrorOf([&] { Allan(r); });
  EXPECT_EQ(e.id(), "request.output-clash");
  EXPECT_NE(std::string(e.what()).find("json"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("samples"), std::string::npos) << e.what();
}

TEST(AllanEntry, ASeriesInMemoryIsAnalysedWithoutAFile) {
  allan::AllanRequest r;
  r.series = allan::SampleSeries{};
  for (int i = 0; i < 64; ++i) r.series->Jx_mA.push_back(i % 2 ? 1.0 : -1.0);  // +-1 mA
  r.rate_hz = 10.0;
  const AllanOutcome out = Allan(r);
  ASSERT_EQ(out.run.series.size(), 1u);  // one current: axis x alone
  EXPECT_EQ(out.run.series[0].axis, "x");
  // Alternating +-1 averaged over one sample: the deviation of the first differences / sqrt(2).
  EXPECT_NEAR(out.run.series[0].points[0].adev, std::sqrt(2.0), 1e-12);
}

}  // namespace
}  // namespace dtg::app

// The equipment register from the command line (issue 30, item 5): `dtgcal equipment add-* /
// list`, certify checking the chain's instruments against their due dates under the lab file's
// equipment_policy (warn: a warning on standard error; refuse: exit 2, equipment.past-due,
// nothing measured or stored), the certificate citing the register's instrument and its
// certificate, the gyros' due dates, and `archive copy` carrying the register (both ways with a
// PostgreSQL server). "Today" is fixed by DTGCAL_TODAY; the due dates are worked out here by hand.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "dtg/hw/archive/archive.h"
#include "support/pg_test_db.h"
#include "support/test_support.h"

// The PostgreSQL build of this file (cli_equipment_pg_test) names its suite apart, so that ctest
// keeps the two executables' tests (and the pg fixture of the second) apart.
#ifdef DTG_EQUIPMENT_PG_ONLY
#define EQUIPMENT_SUITE EquipmentCliPg
#else
#define EQUIPMENT_SUITE EquipmentCli
#endif

namespace dtg::test {
namespace {

// DTGCAL_TODAY for the commands this test runs (they inherit the environment).
class Today {
 public:
  explicit Today(const std::string& date) { setenv("DTGCAL_TODAY", date.c_str(), 1); }
  ~Today() { unsetenv("DTGCAL_TODAY"); }
};

CommandResult Certify(const std::string& db, const std::string& session, const std::string& lab,
                      const std::string& out_dir = "") {
  std::vector<std::string> args = {
      "certify",   "--backend", "sim",    "--sim-model", "first-order", "--archive", db,
      "--session", session,     "--seed", "5",           "--lab",       lab};
  if (!out_dir.empty()) args.insert(args.end(), {"--report", out_dir, "--no-pdf"});
  return RunDtgcal(args);
}

TEST(EQUIPMENT_SUITE, PastDueInstrumentWarnsOrRefusesAndTheCertificateCitesTheRegister) {
#ifdef DTG_EQUIPMENT_PG_ONLY
  GTEST_SKIP() << "SQLite only: cli_equipment_test runs it";
#endif
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  const std::string example = ReadFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml");
  dir.Write("warn.yaml", example);
  dir.Write("refuse.yaml", example + "\nequipment_policy: {past_due: refuse}\n");

  const CommandResult added = RunDtgcal(
      {"equipment", "add-instrument", db, "--id", "SH-9", "--description", "shunt 10 ohm",
       "--certificate", "CAL-2025-117", "--issuer", "Example Metrology", "--due", "2026-03-31"});
  ASSERT_EQ(added.exit_code, 0) << added.err;
  EXPECT_NE(added.out.find("version 1"), std::string::npos) << added.out;
  const CommandResult gyro =
      RunDtgcal({"equipment", "add-gyro", db, "--serial", "GVK6-T2", "--model", "GVK-6", "--owner",
                 "Example Navigation", "--interval-months", "12"});
  ASSERT_EQ(gyro.exit_code, 0) << gyro.err;

  {
    // Due 2026-03-31: still in date on that day, so no warning.
    Today today("2026-03-31");
    const CommandResult c = Certify(db, "in-date", dir.File("warn.yaml"));
    ASSERT_EQ(c.exit_code, 0) << c.err;
    EXPECT_EQ(c.err.find("SH-9"), std::string::npos) << c.err;
  }
  {
    // A day later it is past due: warn (the default policy), and the certificate cites it.
    Today today("2026-04-01");
    const CommandResult c = Certify(db, "warned", dir.File("warn.yaml"), dir.File("cert"));
    ASSERT_EQ(c.exit_code, 0) << c.err;
    EXPECT_NE(c.err.find("dtgcal: warning: instrument SH-9"), std::string::npos) << c.err;
    EXPECT_NE(c.err.find("2026-03-31"), std::string::npos) << c.err;
    const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("cert/certificate.json")));
    int chain = 0;
    for (const auto& t : j["traceability"]) {
      if (t["quantity"] != "torquer current") continue;
      ++chain;
      EXPECT_NE(t["value"].get<std::string>().find("SH-9"), std::string::npos) << t.dump();
      EXPECT_NE(t["source"].get<std::string>().find("CAL-2025-117"), std::string::npos) << t.dump();
      EXPECT_NE(t["source"].get<std::string>().find("2026-03-31"), std::string::npos) << t.dump();
    }
    EXPECT_EQ(chain, 1) << j["traceability"].dump();  // the register's, not the lab file's two
    EXPECT_EQ(j.dump().find("EX-R-0042"), std::string::npos);
    // The DCC's measuring equipment is the same instrument (the element dcc_export_test.py checks
    // against schema 3.3.0's content model).
    const std::string dcc = ReadFile(dir.File("cert/certificate.dcc.xml"));
    const std::size_t eq = dcc.find("<dcc:measuringEquipment>");
    ASSERT_NE(eq, std::string::npos) << dcc;
    const std::string item = dcc.substr(eq, dcc.find("</dcc:measuringEquipment>", eq) - eq);
    EXPECT_NE(item.find("SH-9: shunt 10 ohm"), std::string::npos) << item;
    EXPECT_NE(item.find("CAL-2025-117"), std::string::npos) << item;
    EXPECT_EQ(dcc.find("EX-R-0042"), std::string::npos);

    // The policy refuse: nothing measured, no session stored.
    const CommandResult r = Certify(db, "refused", dir.File("refuse.yaml"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("[equipment.past-due]"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("SH-9"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("2026-03-31"), std::string::npos) << r.err;
    EXPECT_FALSE(hw::Archive(db, hw::OpenMode::kReadOnly).FindSession("refused").has_value());

    // The register lists what is past due; the gyro is due 12 months after its certificate.
    const CommandResult l = RunDtgcal({"equipment", "list", db, "--json"});
    ASSERT_EQ(l.exit_code, 0) << l.err;
    const nlohmann::json reg = nlohmann::json::parse(l.out);
    EXPECT_EQ(reg["today"], "2026-04-01");
    ASSERT_EQ(reg["instruments"].size(), 1u);
    EXPECT_EQ(reg["instruments"][0]["id"], "SH-9");
    EXPECT_EQ(reg["instruments"][0]["past_due"], true);
    ASSERT_EQ(reg["gyros"].size(), 1u);
    const std::string issued = hw::Archive(db, hw::OpenMode::kReadOnly)
                                   .CertificateNumbers()
                                   .back()
                                   .created_utc.substr(0, 10);
    std::string due = std::to_string(std::stoi(issued.substr(0, 4)) + 1) + issued.substr(4);
    if (due.substr(5) == "02-29") due = due.substr(0, 5) + "02-28";
    EXPECT_EQ(reg["gyros"][0]["due"], due);
    EXPECT_EQ(reg["gyros"][0]["last_certificate"], "EX-2026-0001");
  }
  {
    // A new version of the instrument (recalibrated): the refusing lab certifies again.
    Today today("2026-04-01");
    const CommandResult v2 = RunDtgcal(
        {"equipment", "add-instrument", db, "--id", "SH-9", "--description", "shunt 10 ohm",
         "--certificate", "CAL-2026-031", "--issuer", "Example Metrology", "--due", "2027-03-31"});
    ASSERT_EQ(v2.exit_code, 0) << v2.err;
    EXPECT_NE(v2.out.find("version 2"), std::string::npos) << v2.out;
    const CommandResult c = Certify(db, "after", dir.File("refuse.yaml"));
    EXPECT_EQ(c.exit_code, 0) << c.err;
    EXPECT_EQ(c.err.find("SH-9"), std::string::npos) << c.err;
  }
  // Every change is in the audit trail.
  const CommandResult audit = RunDtgcal({"audit", db});
  ASSERT_EQ(audit.exit_code, 0) << audit.err;
  EXPECT_NE(audit.out.find("equipment.instrument"), std::string::npos) << audit.out;
  EXPECT_NE(audit.out.find("equipment.gyro"), std::string::npos) << audit.out;
}

CommandResult SimRun(const std::string& db, const std::vector<std::string>& more) {
  std::vector<std::string> args = {
      "run", "--backend", "sim", "--sim-model", "first-order", "--archive", db, "--seed", "5"};
  args.insert(args.end(), more.begin(), more.end());
  return RunDtgcal(args);
}

// The rows of the session's measurements (SQLite, read here as counts of hw::Archive's records).
std::size_t MeasurementRows(const std::string& db, const std::string& session) {
  hw::Archive a(db, hw::OpenMode::kReadOnly);
  std::size_t n = 0;
  for (const hw::PositionRecord& p : a.Positions(a.FindSession(session)->id))
    n += a.Measurements(p.id).size();
  return n;
}

// `dtgcal run` checks the register as certify does, under the policy of the lab the archive keeps
// (run takes no lab file): no lab kept, a warning; a kept lab that refuses, exit 2 before a new
// session is stored or a resumed one measures again.
TEST(EQUIPMENT_SUITE, RunChecksTheRegisterUnderTheKeptLabsPolicy) {
#ifdef DTG_EQUIPMENT_PG_ONLY
  GTEST_SKIP() << "SQLite only: cli_equipment_test runs it";
#endif
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  const std::string example = ReadFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml");
  dir.Write("refuse.yaml", example + "\nequipment_policy: {past_due: refuse}\n");
  ASSERT_EQ(RunDtgcal({"equipment", "add-instrument", db, "--id", "SH-9", "--description",
                       "shunt 10 ohm", "--certificate", "CAL-2025-117", "--issuer",
                       "Example Metrology", "--due", "2026-03-31"})
                .exit_code,
            0);
  {
    // No lab kept yet: past due is a warning, and the run measures.
    Today today("2026-04-01");
    const CommandResult r = SimRun(db, {"--session", "warned"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("dtgcal: warning: instrument SH-9"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("was due for calibration on 2026-03-31"), std::string::npos) << r.err;
  }
  {
    // In date: the refusing lab is kept by a certification, and a run stops part-way.
    Today today("2026-03-31");
    const CommandResult c = Certify(db, "kept", dir.File("refuse.yaml"));
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const CommandResult cut = SimRun(db, {"--session", "cut", "--faults", "rotor-stop:at=300"});
    ASSERT_EQ(cut.exit_code, 4) << cut.err;
    EXPECT_EQ(cut.err.find("SH-9"), std::string::npos) << cut.err;
  }
  Today today("2026-04-01");
  const std::size_t before = MeasurementRows(db, "cut");
  const CommandResult refused = SimRun(db, {"--session", "refused"});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("[equipment.past-due]"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("SH-9"), std::string::npos) << refused.err;
  EXPECT_FALSE(hw::Archive(db, hw::OpenMode::kReadOnly).FindSession("refused").has_value());
  const CommandResult resume = RunDtgcal({"run", "--resume", "cut", "--archive", db});
  EXPECT_EQ(resume.exit_code, 2) << resume.err;
  EXPECT_NE(resume.err.find("[equipment.past-due]"), std::string::npos) << resume.err;
  EXPECT_EQ(MeasurementRows(db, "cut"), before);
  EXPECT_NE(hw::Archive(db, hw::OpenMode::kReadOnly).FindSession("cut")->state, "complete");
  // A complete session resumed is nothing to measure: no check, no refusal.
  const CommandResult done = RunDtgcal({"run", "--resume", "warned", "--archive", db});
  EXPECT_EQ(done.exit_code, 0) << done.err;
  EXPECT_NE(done.err.find("already complete"), std::string::npos) << done.err;
  // The instrument recalibrated (its next version): the run measures again.
  ASSERT_EQ(RunDtgcal({"equipment", "add-instrument", db, "--id", "SH-9", "--description",
                       "shunt 10 ohm", "--certificate", "CAL-2026-031", "--issuer",
                       "Example Metrology", "--due", "2027-03-31"})
                .exit_code,
            0);
  const CommandResult again = RunDtgcal({"run", "--resume", "cut", "--archive", db});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.err.find("SH-9"), std::string::npos) << again.err;
}

// The example lab file without its current_chain (the lines from its comment to `customer:`).
std::string WithoutChain(const std::string& lab) {
  const std::size_t from = lab.find("# The chain that measures");
  return lab.substr(0, from) + lab.substr(lab.find("customer:"));
}

// A lab file may leave current_chain to the register: certified with the register's instrument,
// the certificate cites it; with an empty register the certificate is refused before the run,
// naming the file and the field (lab.no-chain), nothing measured.
TEST(EQUIPMENT_SUITE, TheRegisterStandsForTheLabFilesChain) {
#ifdef DTG_EQUIPMENT_PG_ONLY
  GTEST_SKIP() << "SQLite only: cli_equipment_test runs it";
#endif
  ScratchDir dir;
  const std::string lab =
      WithoutChain(ReadFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml"));
  ASSERT_EQ(lab.find("current_chain"), std::string::npos) << lab;
  dir.Write("lab.yaml", lab);
  Today today("2026-04-01");

  const std::string empty = dir.File("empty.db");
  const CommandResult refused = Certify(empty, "s1", dir.File("lab.yaml"), dir.File("c1"));
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("[lab.no-chain]"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find(dir.File("lab.yaml") + ": current_chain"), std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(empty));  // refused before the run made the archive
  // report of an existing archive without instruments: refused too, no number taken.
  const std::string db = dir.File("a.db");
  ASSERT_EQ(SimRun(db, {"--session", "s2"}).exit_code, 0);
  const CommandResult report = RunDtgcal({"report", db, "--session", "s2", "--out", dir.File("c2"),
                                          "--no-pdf", "--lab", dir.File("lab.yaml")});
  EXPECT_EQ(report.exit_code, 2) << report.err;
  EXPECT_NE(report.err.find("[lab.no-chain]"), std::string::npos) << report.err;
  EXPECT_TRUE(hw::Archive(db, hw::OpenMode::kReadOnly).CertificateNumbers().empty());

  ASSERT_EQ(RunDtgcal({"equipment", "add-instrument", db, "--id", "SH-9", "--description",
                       "shunt 10 ohm", "--certificate", "CAL-2026-031", "--issuer",
                       "Example Metrology", "--due", "2027-03-31"})
                .exit_code,
            0);
  const CommandResult c = Certify(db, "s3", dir.File("lab.yaml"), dir.File("c3"));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("c3/certificate.json")));
  std::vector<std::string> chain;
  for (const auto& t : j["traceability"])
    if (t["quantity"] == "torquer current") chain.push_back(t["value"].get<std::string>());
  ASSERT_EQ(chain.size(), 1u) << j["traceability"].dump();
  EXPECT_EQ(chain[0], "SH-9: shunt 10 ohm");
  // The kept lab (no chain) serves a later report without --lab, through the register.
  const CommandResult again =
      RunDtgcal({"report", db, "--session", "s3", "--out", dir.File("c4"), "--no-pdf"});
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST(EQUIPMENT_SUITE, ErrorsNameTheField) {
#ifdef DTG_EQUIPMENT_PG_ONLY
  GTEST_SKIP() << "SQLite only: cli_equipment_test runs it";
#endif
  ScratchDir dir;
  const CommandResult bad_due =
      RunDtgcal({"equipment", "add-instrument", dir.File("a.db"), "--id", "X", "--description", "d",
                 "--certificate", "C", "--issuer", "I", "--due", "2026-02-30"});
  EXPECT_EQ(bad_due.exit_code, 2);
  EXPECT_NE(bad_due.err.find("--due"), std::string::npos) << bad_due.err;
  EXPECT_NE(bad_due.err.find("[request.due]"), std::string::npos) << bad_due.err;
  const CommandResult bad_interval =
      RunDtgcal({"equipment", "add-gyro", dir.File("a.db"), "--serial", "G", "--model", "M",
                 "--owner", "O", "--interval-months", "0"});
  EXPECT_EQ(bad_interval.exit_code, 2);
  EXPECT_NE(bad_interval.err.find("--interval-months"), std::string::npos) << bad_interval.err;
  const CommandResult missing =
      RunDtgcal({"equipment", "add-stand", dir.File("a.db"), "--serial", "S"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--description"), std::string::npos) << missing.err;
  dir.Write("bad-lab.yaml", ReadFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml") +
                                "\nequipment_policy: {past_due: maybe}\n");
  const CommandResult lab = Certify(dir.File("b.db"), "x", dir.File("bad-lab.yaml"));
  EXPECT_EQ(lab.exit_code, 2);
  EXPECT_NE(lab.err.find("equipment_policy.past_due"), std::string::npos) << lab.err;
  EXPECT_NE(lab.err.find("[lab.schema]"), std::string::npos) << lab.err;
}

std::string ListJson(const std::string& archive) {
  const CommandResult l =
      RunDtgcal({"equipment", "list", archive, "--json", "--today", "2026-01-01"});
  EXPECT_EQ(l.exit_code, 0) << l.err;
  return l.out;
}

TEST(EQUIPMENT_SUITE, ArchiveCopyCarriesTheRegister) {
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  ASSERT_EQ(RunDtgcal({"equipment", "add-stand", db, "--serial", "ST-1", "--description",
                       "two-axis stand"})
                .exit_code,
            0);
  for (const char* due : {"2026-06-30", "2027-06-30"})
    ASSERT_EQ(
        RunDtgcal({"equipment", "add-instrument", db, "--id", "DVM-7", "--description", "voltmeter",
                   "--certificate", std::string("C-") + due, "--issuer", "I", "--due", due})
            .exit_code,
        0);
  const std::string before = ListJson(db);
  EXPECT_NE(before.find("C-2027-06-30"), std::string::npos) << before;
  const CommandResult c = RunDtgcal({"archive", "copy", db, dir.File("b.db")});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("equipment"), std::string::npos) << c.out;
  EXPECT_EQ(ListJson(dir.File("b.db")), before);
  EXPECT_EQ(hw::Archive(dir.File("b.db"), hw::OpenMode::kReadOnly).EquipmentHistory("", "").size(),
            3u);

  PgTestDatabase pg;  // cli_equipment_pg_test: on the test cluster
  if (!pg.available()) GTEST_SKIP() << pg.why();
  const CommandResult to_pg = RunDtgcal({"archive", "copy", db, pg.uri()});
  ASSERT_EQ(to_pg.exit_code, 0) << to_pg.err;
  EXPECT_EQ(ListJson(pg.uri()), before);
  const CommandResult back = RunDtgcal({"archive", "copy", pg.uri(), dir.File("c.db")});
  ASSERT_EQ(back.exit_code, 0) << back.err;
  EXPECT_EQ(ListJson(dir.File("c.db")), before);
}

}  // namespace
}  // namespace dtg::test

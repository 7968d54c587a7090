// The equipment register's semantics (issue 30, item 5), one suite run against each backend as
// archive_semantics_test.cc is: compiled into hw_archive_equipment_test ("sqlite") and
// hw_archive_equipment_pg_test ("postgresql", label pg). Versions, the latest per item, the audit
// entry of each change, the database refusing to rewrite a version, and on PostgreSQL only
// dtg_admin writing (a dtg_operator refused with archive.permission), everyone reading.
#include <gtest/gtest.h>

#include <memory>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/pg_db.h"
#include "dtg/hw/archive/pg_roles.h"
#include "dtg/hw/archive/sql_db.h"
#include "support/pg_test_db.h"
#include "support/test_support.h"

#ifndef DTG_ARCHIVE_BACKEND
#error "compile with -DDTG_ARCHIVE_BACKEND=\"sqlite\" or \"postgresql\""
#endif

namespace dtg::hw {
namespace {

class EquipmentRegister : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "postgresql") {
      pg_ = std::make_unique<dtg::test::PgTestDatabase>();
      if (!pg_->available()) GTEST_SKIP() << pg_->why();
      location_ = pg_->uri();
    } else {
      location_ = dir_.File("a.db");
    }
  }
  bool pg() const { return GetParam() == "postgresql"; }

  dtg::test::ScratchDir dir_;
  std::unique_ptr<dtg::test::PgTestDatabase> pg_;
  std::string location_;
};

EquipmentRecord Instrument(const std::string& id, const std::string& certificate,
                           const std::string& due) {
  EquipmentRecord r;
  r.kind = "instrument";
  r.serial = id;
  r.description = "precision shunt 10 ohm";
  r.certificate = certificate;
  r.issuer = "Example Metrology";
  r.due = due;
  return r;
}

EquipmentRecord Gyro(const std::string& serial, int months) {
  EquipmentRecord r;
  r.kind = "gyro";
  r.serial = serial;
  r.model = "DTG-20";
  r.owner = "Example Customer";
  r.interval_months = months;
  return r;
}

TEST_P(EquipmentRegister, VersionsLatestAndAuditEntries) {
  Archive a(location_, OpenMode::kCreate);
  EXPECT_EQ(a.AppendEquipment(Instrument("SH-1", "C-100", "2026-06-30")), 1);
  EXPECT_EQ(a.AppendEquipment(Gyro("G7", 12)), 1);
  EXPECT_EQ(a.AppendEquipment(Instrument("SH-1", "C-200", "2027-06-30")), 2);
  EXPECT_EQ(a.AppendEquipment(Instrument("DMM-2", "C-300", "2026-12-31")), 1);
  EquipmentRecord stand;
  stand.kind = "stand";
  stand.serial = "ST-1";
  stand.description = "two-axis stand, room 2";
  EXPECT_EQ(a.AppendEquipment(stand), 1);

  const std::vector<EquipmentRecord> history = a.EquipmentHistory("instrument", "SH-1");
  ASSERT_EQ(history.size(), 2u);
  EXPECT_EQ(history[0].certificate, "C-100");
  EXPECT_EQ(history[1].certificate, "C-200");
  EXPECT_EQ(history[1].version, 2);
  EXPECT_FALSE(history[1].changed_utc.empty());
  EXPECT_FALSE(history[1].changed_by.empty());

  const std::vector<EquipmentRecord> current = a.Equipment("instrument");
  ASSERT_EQ(current.size(), 2u);  // by id: DMM-2, SH-1 (its latest version only)
  EXPECT_EQ(current[0].serial, "DMM-2");
  EXPECT_EQ(current[1].serial, "SH-1");
  EXPECT_EQ(current[1].due, "2027-06-30");
  ASSERT_EQ(a.Equipment("gyro").size(), 1u);
  EXPECT_EQ(a.Equipment("gyro")[0].interval_months, 12);
  EXPECT_EQ(a.Equipment("").size(), 4u);

  int instrument_entries = 0, gyro_entries = 0, stand_entries = 0;
  for (const AuditRecord& r : a.AuditTrail()) {
    if (r.action == "equipment.instrument") ++instrument_entries;
    if (r.action == "equipment.gyro") ++gyro_entries;
    if (r.action == "equipment.stand") ++stand_entries;
    if (r.action == "equipment.instrument" && r.detail.find("C-200") != std::string::npos) {
      EXPECT_NE(r.detail.find("version 2"), std::string::npos) << r.detail;
    }
  }
  EXPECT_EQ(instrument_entries, 3);
  EXPECT_EQ(gyro_entries, 1);
  EXPECT_EQ(stand_entries, 1);
}

TEST_P(EquipmentRegister, AVersionIsNeverRewrittenInTheDatabase) {
  Archive a(location_, OpenMode::kCreate);
  a.AppendEquipment(Instrument("SH-1", "C-100", "2026-06-30"));
  for (const char* sql : {"UPDATE equipment SET due = '2099-01-01'", "DELETE FROM equipment"})
    EXPECT_THROW(a.db().Exec(sql), dtg::Error) << sql;
  // (kind, serial, version) is unique: a second version 1 is refused by the table itself.
  EXPECT_THROW(a.db().Exec("INSERT INTO equipment (kind, serial, version, model, owner, "
                           "interval_months, description, certificate, issuer, due, "
                           "changed_utc, changed_by) VALUES ('instrument', 'SH-1', 1, '', '', 0, "
                           "'x', 'C-999', 'x', '2030-01-01', 'now', 'me')"),
               dtg::Error);
  EXPECT_EQ(a.Equipment("instrument")[0].certificate, "C-100");
  if (pg()) {
    EXPECT_THROW(a.db().Exec("TRUNCATE equipment"), dtg::Error);
  }
}

TEST_P(EquipmentRegister, OnPostgresqlOnlyTheAdministratorWritesAndEveryoneReads) {
  if (!pg()) GTEST_SKIP() << "a SQLite file has no roles: its file permissions decide";
  {
    Archive owner(location_, OpenMode::kCreate);
    GrantArchiveRoles(owner.db());
  }
  const std::string op = pg_->name() + "_o", admin = pg_->name() + "_a",
                    viewer = pg_->name() + "_v";
  {
    PgDb db(location_, OpenMode::kReadWrite);
    db.Exec("CREATE ROLE " + op + " LOGIN IN ROLE dtg_operator; CREATE ROLE " + admin +
            " LOGIN IN ROLE dtg_admin; CREATE ROLE " + viewer + " LOGIN IN ROLE dtg_viewer");
  }
  ASSERT_NE(location_.find("://dtg@"), std::string::npos) << location_;
  auto as = [&](const std::string& user) {
    std::string uri = location_;
    uri.replace(uri.find("://dtg@"), 7, "://" + user + "@");
    return uri;
  };
  {
    Archive a(as(admin), OpenMode::kReadWrite);
    EXPECT_EQ(a.AppendEquipment(Instrument("SH-1", "C-100", "2026-06-30")), 1);
  }
  for (const std::string& user : {op, viewer}) {
    Archive a(as(user), user == viewer ? OpenMode::kReadOnly : OpenMode::kReadWrite);
    try {
      a.AppendEquipment(Instrument("SH-1", "C-666", "2099-01-01"));
      ADD_FAILURE() << user << " changed the register";
    } catch (const dtg::Error& e) {
      if (user == op) {
        EXPECT_EQ(e.id(), "archive.permission") << e.what();
      }
    }
    // Reading is everyone's.
    ASSERT_EQ(a.Equipment("instrument").size(), 1u) << user;
    EXPECT_EQ(a.Equipment("instrument")[0].certificate, "C-100");
  }
  // Who changed it is the server's word, in the register and in the audit trail.
  Archive a(location_, OpenMode::kReadOnly);
  EXPECT_EQ(a.Equipment("instrument")[0].changed_by, admin);
  bool audited = false;
  for (const AuditRecord& r : a.AuditTrail())
    if (r.action == "equipment.instrument") {
      audited = true;
      EXPECT_EQ(r.db_user, admin);
    }
  EXPECT_TRUE(audited);
  EXPECT_EQ(a.EquipmentHistory("", "").size(), 1u);  // the refused writes left nothing
}

INSTANTIATE_TEST_SUITE_P(Backend, EquipmentRegister, ::testing::Values(DTG_ARCHIVE_BACKEND));

}  // namespace
}  // namespace dtg::hw

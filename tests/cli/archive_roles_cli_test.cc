// The lab's roles and the audit trail on PostgreSQL (issue 30, item 4), as the lab meets them:
// `dtgcal archive init` by the archive's owner, then one login per person in dtg_operator,
// dtg_signatory or dtg_viewer. The server enforces what each may do: the viewer reads but cannot
// run a session nor approve (archive.permission, exit 2, nothing stored), the operator certifies
// but cannot approve, the signatory approves. `dtgcal audit` shows who did each, with the
// server's own user name, and nobody (the owner included) can change or delete an entry, nor
// write the user column. Label pg.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/pg_db.h"
#include "support/pg_test_db.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t p = text.find(from); p != std::string::npos; p = text.find(from, p + to.size()))
    text.replace(p, from.size(), to);
  return text;
}

TEST(ArchiveRoles, EachRoleDoesWhatItMayAndTheAuditTrailSaysWho) {
  PgTestDatabase pg;
  if (!pg.available()) GTEST_SKIP() << pg.why();
  ScratchDir dir;
  const CommandResult init = RunDtgcal({"archive", "init", pg.uri()});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  EXPECT_NE(init.out.find("roles granted"), std::string::npos) << init.out;
  // Roles belong to the cluster: these users are this test's own (its database's name).
  const std::string viewer = pg.name() + "_v", op = pg.name() + "_o", sig = pg.name() + "_s";
  {
    hw::PgDb admin(pg.uri(), hw::OpenMode::kReadWrite);
    admin.Exec("CREATE ROLE " + viewer + " LOGIN IN ROLE dtg_viewer; CREATE ROLE " + op +
               " LOGIN IN ROLE dtg_operator; CREATE ROLE " + sig + " LOGIN IN ROLE dtg_signatory");
  }
  ASSERT_NE(pg.uri().find("://dtg@"), std::string::npos) << pg.uri();
  auto as = [&](const std::string& user) {
    return Replaced(pg.uri(), "://dtg@", "://" + user + "@");
  };

  // The operator certifies.
  const CommandResult c = RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order",
                                     "--archive", as(op), "--session", "run1", "--seed", "3"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  // The viewer reads, and may not write.
  const CommandResult list = RunDtgcal({"sessions", as(viewer)});
  EXPECT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("run1"), std::string::npos);
  const CommandResult refused =
      RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order", "--archive",
                 as(viewer), "--session", "run2", "--seed", "4"});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("[archive.permission]"), std::string::npos) << refused.err;
  EXPECT_FALSE(hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).FindSession("run2").has_value());

  // A signatory's key in the lab file; only the signatory's login may approve with it.
  const CommandResult key =
      RunDtgcal({"keygen", "--signatory", "A. N. Example", "--out", dir.File("a.key")});
  ASSERT_EQ(key.exit_code, 0) << key.err;
  const std::size_t k = key.out.find("ed25519:");
  ASSERT_NE(k, std::string::npos) << key.out;
  const std::string public_key = key.out.substr(k, key.out.find_first_of(" \n", k) - k);
  dir.Write("lab.yaml",
            Replaced(ReadFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml"),
                     "    role: Head of laboratory\n",
                     "    role: Head of laboratory\n    public_key: " + public_key + "\n"));
  auto approve = [&](const std::string& user, const std::string& out) {
    return RunDtgcal({"approve", as(user), "--session", "run1", "--signatory", "A. N. Example",
                      "--key", dir.File("a.key"), "--out", dir.File(out), "--no-pdf", "--lab",
                      dir.File("lab.yaml")});
  };
  for (const std::string& user : {viewer, op}) {
    const CommandResult r = approve(user, "by-" + user);
    EXPECT_EQ(r.exit_code, 2) << user << ": " << r.err;
    EXPECT_NE(r.err.find("[archive.permission]"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.File("by-" + user))) << "files written by " << user;
  }
  EXPECT_TRUE(hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).Approvals().empty());
  const CommandResult ok = approve(sig, "approved");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;

  // The audit trail: who did what, the user as the server knows it.
  const CommandResult audit = RunDtgcal({"audit", as(viewer)});
  ASSERT_EQ(audit.exit_code, 0) << audit.err;
  std::printf("%s", audit.out.c_str());
  const std::vector<hw::AuditRecord> trail =
      hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).AuditTrail();
  auto by = [&](const std::string& action) {
    for (const hw::AuditRecord& a : trail)
      if (a.action == action) return a.db_user;
    return std::string("(none)");
  };
  EXPECT_EQ(by("session.create"), op);
  EXPECT_EQ(by("result.store"), op);
  EXPECT_EQ(by("approval"), sig);
  EXPECT_NE(by("certificate.number"), "(none)");
  for (const hw::AuditRecord& a : trail) {
    EXPECT_EQ(a.time_utc.size(), 20u) << a.time_utc;  // 2026-12-25T11:00:00Z
    EXPECT_FALSE(a.os_user.empty());
  }
  EXPECT_NE(audit.out.find(sig), std::string::npos);

  // Nobody rewrites the trail: not the signatory (no such grant), not the owner (the trigger),
  // and nobody names another user in it.
  EXPECT_THROW(hw::PgDb(as(sig), hw::OpenMode::kReadWrite)
                   .Exec("INSERT INTO audit (db_user, os_user, host, action, detail) VALUES "
                         "('someone', 'x', 'x', 'approval', 'forged')"),
               dtg::Error);
  try {
    hw::PgDb(as(viewer), hw::OpenMode::kReadWrite).Exec("DELETE FROM sessions");
    ADD_FAILURE() << "a viewer deleted";
  } catch (const dtg::Error& e) {
    EXPECT_EQ(e.id(), "archive.permission") << e.what();
  }
  hw::PgDb owner(pg.uri(), hw::OpenMode::kReadWrite);
  EXPECT_THROW(owner.Exec("UPDATE audit SET db_user = 'someone'"), dtg::Error);
  EXPECT_THROW(owner.Exec("DELETE FROM audit"), dtg::Error);
  EXPECT_EQ(hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).AuditTrail().size(), trail.size());
  owner.Exec("DROP OWNED BY " + viewer + ", " + op + ", " + sig + "; DROP ROLE " + viewer + ", " +
             op + ", " + sig);
}

// The same trail on a SQLite file, without database users: the OS user and host say who.
TEST(ArchiveRoles, ASqliteArchiveKeepsTheAuditTrailToo) {
  ScratchDir dir;
  const std::string db = dir.File("a.db");
  ASSERT_EQ(RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
                       "--session", "run1", "--seed", "3"})
                .exit_code,
            0);
  const CommandResult audit = RunDtgcal({"audit", db, "--session", "run1"});
  ASSERT_EQ(audit.exit_code, 0) << audit.err;
  EXPECT_NE(audit.out.find("session.create"), std::string::npos) << audit.out;
  EXPECT_NE(audit.out.find("result.store"), std::string::npos) << audit.out;
  hw::Archive archive(db, false);
  EXPECT_THROW(archive.db().Exec("UPDATE audit SET detail = 'x'"), dtg::Error);
  EXPECT_THROW(archive.db().Exec("DELETE FROM audit"), dtg::Error);
  const CommandResult init = RunDtgcal({"archive", "init", db});
  EXPECT_EQ(init.exit_code, 0) << init.err;
  EXPECT_NE(init.out.find("already an archive"), std::string::npos) << init.out;
  EXPECT_NE(init.out.find("no database roles"), std::string::npos) << init.out;
}

// A login's wrong password in the URI, as userinfo or as password=: the server refuses the
// connection (the test cluster checks the passwords of dtg_password_login's members,
// scripts/pg_test_cluster.sh), the command exits 2 with archive.open (docs/cli.md) naming the
// user, before anything is read or stored, and the password is in none of its output.
TEST(ArchiveRoles, AWrongPasswordIsRefusedAndNeverPrinted) {
  PgTestDatabase pg;
  if (!pg.available()) GTEST_SKIP() << pg.why();
  {
    hw::PgDb db(pg.base(), hw::OpenMode::kReadOnly);
    hw::Statement q(db, "SELECT count(*) FROM pg_roles WHERE rolname = 'dtg_password_login'");
    q.Step();
    if (q.Int(0) != 1)
      GTEST_SKIP() << "the server has no dtg_password_login (scripts/pg_test_cluster.sh makes it)";
  }
  ASSERT_EQ(RunDtgcal({"archive", "init", pg.uri()}).exit_code, 0);
  const std::string op = pg.name() + "_po";
  {
    hw::PgDb admin(pg.uri(), hw::OpenMode::kReadWrite);
    admin.Exec("CREATE ROLE " + op +
               " LOGIN PASSWORD 'Right-9731' IN ROLE dtg_operator, dtg_password_login");
  }
  ASSERT_NE(pg.uri().find("://dtg@"), std::string::npos) << pg.uri();
  const std::string as_userinfo = Replaced(pg.uri(), "://dtg@", "://" + op + ":Wr0ng-4412@");
  const std::string as_parameter =
      Replaced(pg.uri(), "://dtg@", "://" + op + "@") + "&password=Wr0ng-4412";
  for (const std::string& uri : {as_userinfo, as_parameter}) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"sessions", uri},
          std::vector<std::string>{"certify", "--backend", "sim", "--sim-model", "first-order",
                                   "--archive", uri, "--session", "run1", "--seed", "3"}}) {
      const CommandResult r = RunDtgcal(args);
      EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
      EXPECT_NE(r.err.find("[archive.open]"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("password authentication failed for user \"" + op + "\""),
                std::string::npos)
          << r.err;
      EXPECT_EQ(r.err.find("Wr0ng-4412"), std::string::npos) << r.err;
      EXPECT_EQ(r.out.find("Wr0ng-4412"), std::string::npos) << r.out;
    }
  }
  EXPECT_TRUE(hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).Sessions().empty());
  // The right password connects.
  const CommandResult right =
      RunDtgcal({"sessions", Replaced(pg.uri(), "://dtg@", "://" + op + ":Right-9731@")});
  EXPECT_EQ(right.exit_code, 0) << right.err;
}

}  // namespace
}  // namespace dtg::test

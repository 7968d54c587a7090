// dtgcal archive copy (issue 30, item 7), both ways: a SQLite archive with a certified session,
// its approved certificate and a second, unfinished session is copied into a PostgreSQL
// database, and that back into a new SQLite file. On each side the test itself reads what a
// user would compare: `dtgcal export` of every session (the same text, the archive's name in
// the header aside), `dtgcal sessions`, the approved certificates' files (byte for byte, and
// their SHA-256 by sha256sum). A destination that is not empty is refused; the copy takes new
// sessions afterwards (its ids continue after the copied ones). Label pg.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dtg/hw/archive/archive.h"
#include "support/pg_test_db.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t p = text.find(from); p != std::string::npos; p = text.find(from, p + to.size()))
    text.replace(p, from.size(), to);
  return text;
}

// `dtgcal export A --session S --csv F`'s file, with A written as ARCHIVE.
std::string ExportText(const ScratchDir& dir, const std::string& archive,
                       const std::string& session) {
  const std::string csv = dir.File("export.csv");
  std::remove(csv.c_str());
  const CommandResult r = RunDtgcal({"export", archive, "--session", session, "--csv", csv});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return Replaced(ReadFile(csv), archive, "ARCHIVE");
}

std::string Sha256Sum(const ScratchDir& dir, const std::string& bytes) {
  const std::string f = dir.File("hash.bin");
  std::ofstream(f, std::ios::binary) << bytes;
  const std::string out = dir.File("hash.txt");
  EXPECT_EQ(std::system(("sha256sum " + f + " > " + out).c_str()), 0);
  return ReadFile(out).substr(0, 64);
}

TEST(ArchiveCopy, SqliteToPostgresAndBackIsLossless) {
  PgTestDatabase pg;
  if (!pg.available()) GTEST_SKIP() << pg.why();
  ScratchDir dir;
  const std::string a = dir.File("a.db");
  // A certified session, approved; and a second one only started (no complete position).
  ASSERT_EQ(RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order", "--archive", a,
                       "--session", "run1", "--seed", "3"})
                .exit_code,
            0);
  const CommandResult key =
      RunDtgcal({"keygen", "--signatory", "A. N. Example", "--out", dir.File("a.key")});
  ASSERT_EQ(key.exit_code, 0) << key.err;
  std::string public_key;
  for (std::size_t p = key.out.find("ed25519:"); p != std::string::npos;) {
    public_key = key.out.substr(p, key.out.find_first_of(" \n", p) - p);
    break;
  }
  ASSERT_FALSE(public_key.empty()) << key.out;
  const std::string lab =
      Replaced(ReadFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml"),
               "    role: Head of laboratory\n",
               "    role: Head of laboratory\n    public_key: " + public_key + "\n");
  dir.Write("lab.yaml", lab);
  const CommandResult approve = RunDtgcal(
      {"approve", a, "--session", "run1", "--signatory", "A. N. Example", "--key",
       dir.File("a.key"), "--out", dir.File("ok"), "--no-pdf", "--lab", dir.File("lab.yaml")});
  ASSERT_EQ(approve.exit_code, 0) << approve.err;
  {
    hw::Archive archive(a, false);
    hw::SessionRecord s = archive.FindSession("run1").value();
    s.name = "unfinished";
    s.state = "interrupted";
    archive.CreateSession(s, archive.Positions(archive.FindSession("run1")->id));
  }

  // SQLite -> PostgreSQL (16 tables: the equipment register's among them).
  const CommandResult to_pg = RunDtgcal({"archive", "copy", a, pg.uri()});
  ASSERT_EQ(to_pg.exit_code, 0) << to_pg.err;
  EXPECT_NE(to_pg.out.find("verified: every row of 16 tables equal"), std::string::npos)
      << to_pg.out;
  EXPECT_NE(to_pg.out.find("verified: export of session run1: SHA-256 "), std::string::npos)
      << to_pg.out;
  EXPECT_NE(to_pg.out.find("verified: session unfinished: no complete position"), std::string::npos)
      << to_pg.out;
  EXPECT_NE(to_pg.out.find("verified: approval "), std::string::npos) << to_pg.out;
  std::printf("%s", to_pg.out.c_str());

  // PostgreSQL -> a new SQLite file.
  const std::string b = dir.File("b.db");
  const CommandResult back = RunDtgcal({"archive", "copy", pg.uri(), b});
  ASSERT_EQ(back.exit_code, 0) << back.err;

  // What a user compares, read independently on the three archives.
  const std::string export_a = ExportText(dir, a, "run1");
  EXPECT_NE(export_a.find("1A"), std::string::npos);
  EXPECT_EQ(ExportText(dir, pg.uri(), "run1"), export_a);
  EXPECT_EQ(ExportText(dir, b, "run1"), export_a);
  auto sessions = [&](const std::string& archive) {
    const CommandResult r = RunDtgcal({"sessions", archive});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  EXPECT_EQ(sessions(pg.uri()), sessions(a));
  EXPECT_EQ(sessions(b), sessions(a));
  const std::vector<hw::ApprovalRecord> approvals_a =
      hw::Archive(a, hw::OpenMode::kReadOnly).Approvals();
  ASSERT_EQ(approvals_a.size(), 1u);
  // The approved files as `approve` wrote them are the ones stored, on every side.
  EXPECT_EQ(approvals_a[0].html, ReadFile(dir.File("ok/certificate.html")));
  for (const std::string& other : {pg.uri(), b}) {
    const std::vector<hw::ApprovalRecord> approvals =
        hw::Archive(other, hw::OpenMode::kReadOnly).Approvals();
    ASSERT_EQ(approvals.size(), 1u) << other;
    EXPECT_EQ(approvals[0].number, approvals_a[0].number);
    for (auto member :
         {&hw::ApprovalRecord::html, &hw::ApprovalRecord::json, &hw::ApprovalRecord::dcc,
          &hw::ApprovalRecord::manifest, &hw::ApprovalRecord::signature}) {
      EXPECT_EQ(approvals[0].*member, approvals_a[0].*member) << other;
      EXPECT_EQ(Sha256Sum(dir, approvals[0].*member), Sha256Sum(dir, approvals_a[0].*member));
    }
  }
  // The copied certificate still verifies against the lab file.
  EXPECT_EQ(RunDtgcal({"verify", dir.File("ok/certificate.json"), "--archive", b}).exit_code, 0);

  // Never into an archive that holds anything.
  const CommandResult again = RunDtgcal({"archive", "copy", a, pg.uri()});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("[archive.copy-not-empty]"), std::string::npos) << again.err;
  EXPECT_EQ(RunDtgcal({"archive", "copy", pg.uri(), b}).exit_code, 2);
  // The copies go on: a new session on each gets the next id.
  for (const std::string& archive : {pg.uri(), b}) {
    const CommandResult c = RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order",
                                       "--archive", archive, "--session", "run2", "--seed", "4"});
    EXPECT_EQ(c.exit_code, 0) << archive << ": " << c.err;
    hw::Archive copy(archive, hw::OpenMode::kReadOnly);
    EXPECT_EQ(copy.FindSession("run2")->id, 3) << archive;
  }
}

// The source as its own destination, however spelled, is refused as such (not as a destination
// that is not empty), before anything is opened for writing: the file's bytes stay as they were
// and SQLite leaves no journal beside it.
TEST(ArchiveCopy, TheSourceUnderAnotherSpellingIsRefusedAsTheSameArchive) {
  ScratchDir dir;
  const std::string a = dir.File("a.db");
  ASSERT_EQ(RunDtgcal({"equipment", "add-stand", a, "--serial", "ST-1", "--description", "stand"})
                .exit_code,
            0);
  std::filesystem::create_directory(dir.File("sub"));
  std::filesystem::create_symlink(a, dir.File("link.db"));
  std::filesystem::create_hard_link(a, dir.File("hard.db"));
  const std::string before = ReadFile(a);
  const auto modified = std::filesystem::last_write_time(a);
  for (const std::string& other : {a, dir.path() + "/./a.db", dir.File("sub/../a.db"),
                                   dir.File("link.db"), dir.File("hard.db")}) {
    const CommandResult r = RunDtgcal({"archive", "copy", a, other});
    EXPECT_EQ(r.exit_code, 2) << other << ": " << r.err;
    EXPECT_NE(r.err.find("the same archive"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("[archive.copy-same]"), std::string::npos) << r.err;
    // Either way round.
    EXPECT_NE(RunDtgcal({"archive", "copy", other, a}).err.find("[archive.copy-same]"),
              std::string::npos)
        << other;
  }
  EXPECT_EQ(ReadFile(a), before);
  EXPECT_EQ(std::filesystem::last_write_time(a), modified);
  for (const char* side : {"a.db-journal", "a.db-wal", "a.db-shm"})
    EXPECT_FALSE(std::filesystem::exists(dir.File(side))) << side;
  // Another file is another archive: copied.
  EXPECT_EQ(RunDtgcal({"archive", "copy", a, dir.File("b.db")}).exit_code, 0);
}

TEST(ArchiveCopy, TwoUrisOfOneDatabaseAreTheSameArchive) {
  PgTestDatabase pg;
  if (!pg.available()) GTEST_SKIP() << pg.why();
  ASSERT_EQ(RunDtgcal({"archive", "init", pg.uri()}).exit_code, 0);
  const std::size_t audit = hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).AuditTrail().size();
  // The test cluster's URI is postgresql://dtg@/DB?host=SOCKET_DIR: the same database with the
  // socket directory in the authority (percent-encoded) and a trailing '/', the default port
  // written out, another user and another scheme spelling.
  const std::string uri = pg.uri();
  const std::size_t h = uri.find("host=");
  ASSERT_NE(h, std::string::npos) << uri;
  const std::string socket = uri.substr(h + 5, uri.find('&', h) - h - 5);
  std::string encoded;
  for (char c : socket + "/") encoded += c == '/' ? std::string("%2F") : std::string(1, c);
  for (const std::string& other :
       {"postgres://someone@" + encoded + ":5432/" + pg.name(),
        "postgresql:///" + pg.name() + "?host=" + socket + "/&port=5432&user=dtg"}) {
    const CommandResult r = RunDtgcal({"archive", "copy", uri, other});
    EXPECT_EQ(r.exit_code, 2) << other << ": " << r.err;
    EXPECT_NE(r.err.find("[archive.copy-same]"), std::string::npos) << other << ": " << r.err;
  }
  EXPECT_EQ(hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).AuditTrail().size(), audit);
  // Another database of the same server is another archive: copied.
  PgTestDatabase other;
  ASSERT_TRUE(other.available()) << other.why();
  const CommandResult copied = RunDtgcal({"archive", "copy", uri, other.uri()});
  EXPECT_EQ(copied.exit_code, 0) << copied.err;
}

}  // namespace
}  // namespace dtg::test

// `dtgcal serve` on a PostgreSQL archive (label pg): users sign in with their database logins, the
// role is the login's membership in the lab's roles, and what they write goes through their own
// connection, so the database's grants decide. A viewer is refused the approval by the page; a
// viewer whose page were forged into a signatory's (a test authenticator that lies about the
// role) is refused by the database itself (archive.permission), nothing stored; the signatory
// approves, and the audit trail names the signatory's login, filled by the server.
// A wrong password is refused by the server itself: the test cluster checks the passwords of the
// members of dtg_password_login (scripts/pg_test_cluster.sh), and trusts its other logins.
#include <gtest/gtest.h>

#include <memory>
#include <regex>
#include <thread>

#include "dtg/hw/archive/archive.h"
#include "dtg/hw/archive/pg_db.h"
#include "dtg/web/pg_authenticator.h"
#include "dtg/web/server.h"
#include "dtg/web/users_file.h"
#include "support/pg_test_db.h"
#include "support/test_support.h"

// After the project's headers (httplib.h's system headers clash with Eigen's macros).
#include <httplib.h>

namespace dtg::web {
namespace {

using dtg::test::ReadFile;
using dtg::test::RunDtgcal;

const char* const kSignatory = "A. N. Example";

// Signs in as the real authenticator does, then claims the signatory's role: the page's own
// check passes, only the database stands in the way.
class ForgedSignatory : public Authenticator {
 public:
  ForgedSignatory(std::unique_ptr<Authenticator> real, std::string key_file)
      : real_(std::move(real)), key_file_(std::move(key_file)) {}
  std::optional<Identity> SignIn(const std::string& user, const std::string& password) override {
    std::optional<Identity> id = real_->SignIn(user, password);
    if (id) {
      id->role = Role::kSignatory;
      id->signatory = kSignatory;
      id->key_file = key_file_;
    }
    return id;
  }

 private:
  std::unique_ptr<Authenticator> real_;
  std::string key_file_;
};

class PgServe {
 public:
  PgServe(const ServeRequest& r, std::unique_ptr<Authenticator> auth)
      : server_(r, std::move(auth)), port_(server_.Bind()), thread_([this] { server_.Run(); }) {}
  ~PgServe() {
    server_.Stop();
    thread_.join();
  }
  httplib::Client Client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(std::chrono::seconds(120));
    return c;
  }
  std::string SignIn(const std::string& user, const std::string& password, int* status) const {
    httplib::Client c = Client();
    const auto r = c.Post("/signin", httplib::Params{{"user", user}, {"password", password}});
    *status = r ? r->status : 0;
    if (!r || r->status != 303) return "";
    const std::string set = r->get_header_value("Set-Cookie");
    return set.substr(0, set.find(';'));
  }
  httplib::Result Get(const std::string& cookie, const std::string& path) const {
    return Client().Get(path.c_str(), httplib::Headers{{"Cookie", cookie}});
  }
  httplib::Result Post(const std::string& cookie, const std::string& path,
                       const httplib::Params& form) const {
    return Client().Post(path.c_str(), httplib::Headers{{"Cookie", cookie}}, form);
  }

 private:
  WebServer server_;
  int port_;
  std::thread thread_;
};

std::string Csrf(const std::string& html) {
  std::smatch m;
  return std::regex_search(html, m, std::regex("name=\"csrf\" value=\"([0-9a-f]{64})\""))
             ? m[1].str()
             : "";
}

TEST(ServedOnPostgresql, DatabaseLoginsSignInAndTheGrantsDecideTheApproval) {
  test::PgTestDatabase pg;
  if (!pg.available()) GTEST_SKIP() << pg.why();
  test::ScratchDir dir;
  ASSERT_EQ(RunDtgcal({"archive", "init", pg.uri()}).exit_code, 0);
  const std::string viewer = pg.name() + "_v", op = pg.name() + "_o", sig = pg.name() + "_s",
                    stranger = pg.name() + "_x";
  {
    hw::PgDb owner(pg.uri(), hw::OpenMode::kReadWrite);
    owner.Exec("CREATE ROLE " + viewer + " LOGIN PASSWORD 'v-pass' IN ROLE dtg_viewer; " +
               "CREATE ROLE " + op + " LOGIN PASSWORD 'o-pass' IN ROLE dtg_operator; " +
               "CREATE ROLE " + sig + " LOGIN PASSWORD 's-pass' IN ROLE dtg_signatory; " +
               "CREATE ROLE " + stranger + " LOGIN PASSWORD 'x-pass'");
  }
  const test::CommandResult c =
      RunDtgcal({"certify", "--backend", "sim", "--sim-model", "first-order", "--archive",
                 UriWithLogin(pg.uri(), op, "o-pass"), "--session", "run1", "--seed", "3"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const test::CommandResult k =
      RunDtgcal({"keygen", "--signatory", kSignatory, "--out", dir.File("a.key")});
  ASSERT_EQ(k.exit_code, 0) << k.err;
  const std::size_t p = k.out.find("ed25519:");
  ASSERT_NE(p, std::string::npos);
  const std::string public_key = k.out.substr(p, k.out.find_first_of(" \n", p) - p);
  std::string lab = ReadFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml");
  const std::string role = "    role: Head of laboratory\n";
  lab.replace(lab.find(role), role.size(), role + "    public_key: " + public_key + "\n");
  dir.Write("lab.yaml", lab);
  ASSERT_EQ(RunDtgcal({"report", UriWithLogin(pg.uri(), op, "o-pass"), "--session", "run1", "--out",
                       dir.File("draft"), "--no-pdf", "--lab", dir.File("lab.yaml")})
                .exit_code,
            0);
  // The users file only names the signatory's key (its hash is not checked on PostgreSQL).
  AddUser(dir.File("users.yaml"),
          {sig, Role::kSignatory, HashPassword("unused"), kSignatory, "a.key"});

  std::int64_t result_id = 0;
  auto approvals = [&] {
    return hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).Approvals().size();
  };
  {
    hw::Archive a(pg.uri(), hw::OpenMode::kReadOnly);
    result_id = a.Results(a.FindSession("run1")->id).back().id;
  }
  const std::string path = "/results/" + std::to_string(result_id) + "/approve";
  ServeRequest r;
  r.archive = pg.uri();
  r.listen = "127.0.0.1:0";
  r.users_file = dir.File("users.yaml");

  {
    PgServe s(r, std::make_unique<PgLoginAuthenticator>(pg.uri(), dir.File("users.yaml")));
    int status = 0;
    // No such login, a login in none of the lab's roles, an empty password: not signed in.
    EXPECT_EQ(s.SignIn(pg.name() + "_nobody", "x", &status), "");
    EXPECT_EQ(status, 401);
    EXPECT_EQ(s.SignIn(stranger, "x-pass", &status), "");
    EXPECT_EQ(status, 401);
    EXPECT_EQ(s.SignIn(viewer, "", &status), "");
    // The viewer reads, and the page refuses the approval.
    const std::string v = s.SignIn(viewer, "v-pass", &status);
    ASSERT_FALSE(v.empty()) << status;
    const auto gyros = s.Get(v, "/gyros");
    EXPECT_EQ(gyros->status, 200);
    EXPECT_NE(gyros->body.find("viewer"), std::string::npos);
    EXPECT_EQ(s.Post(v, path, {{"csrf", Csrf(gyros->body)}})->status, 403);
    EXPECT_EQ(approvals(), 0u);
    // The signatory (the role read from the database) approves with their own login.
    const std::string sc = s.SignIn(sig, "s-pass", &status);
    ASSERT_FALSE(sc.empty()) << status;
    const std::string page = s.Get(sc, "/results/" + std::to_string(result_id))->body;
    const auto ok = s.Post(sc, path, {{"csrf", Csrf(page)}});
    ASSERT_EQ(ok->status, 303) << ok->body;
    EXPECT_EQ(approvals(), 1u);
    // The certificate names the archive, never the login's password it was written with.
    const hw::ApprovalRecord stored =
        hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).Approvals().back();
    EXPECT_EQ(stored.json.find("s-pass"), std::string::npos)
        << stored.json.substr(stored.json.find("s-pass") - 100, 200);
    EXPECT_EQ(stored.html.find("s-pass"), std::string::npos);
    EXPECT_EQ(stored.dcc.find("s-pass"), std::string::npos);
  }
  {
    // A forged page: the viewer's login claims the signatory's role and key. The database
    // refuses the write (the amendment, here) on the viewer's own connection.
    PgServe s(r, std::make_unique<ForgedSignatory>(
                     std::make_unique<PgLoginAuthenticator>(pg.uri(), ""), dir.File("a.key")));
    int status = 0;
    const std::string v = s.SignIn(viewer, "v-pass", &status);
    ASSERT_FALSE(v.empty()) << status;
    const std::string page = s.Get(v, "/results/" + std::to_string(result_id))->body;
    const auto refused =
        s.Post(v, path, {{"csrf", Csrf(page)}, {"amendment_reason", "forged by a viewer"}});
    EXPECT_EQ(refused->status, 409) << refused->body;
    EXPECT_NE(refused->body.find("archive.permission"), std::string::npos) << refused->body;
    EXPECT_EQ(refused->body.find("v-pass"), std::string::npos) << refused->body;
    EXPECT_EQ(approvals(), 1u);
  }
  // Who approved is the server's word: the signatory's login.
  bool audited = false;
  for (const hw::AuditRecord& a : hw::Archive(pg.uri(), hw::OpenMode::kReadOnly).AuditTrail())
    if (a.action == "approval") {
      audited = true;
      EXPECT_EQ(a.db_user, sig);
    }
  EXPECT_TRUE(audited);
}

// Whether the server checks the passwords of dtg_password_login's members (the test cluster
// does, scripts/pg_test_cluster.sh; another server given as DTG_TEST_PG_URI may not have it).
bool ChecksPasswords(const std::string& uri) {
  hw::PgDb db(uri, hw::OpenMode::kReadOnly);
  hw::Statement q(db, "SELECT count(*) FROM pg_roles WHERE rolname = 'dtg_password_login'");
  q.Step();
  return q.Int(0) == 1;
}

// A database login's wrong password: the server refuses the connection, so the page refuses the
// sign-in (401, no session cookie), the throttle counts it like any other failure (the sixth
// attempt is refused before the password is tried, even the right one), and the password is
// nowhere in the page.
TEST(ServedOnPostgresql, AWrongPasswordIsRefusedAndThrottled) {
  test::PgTestDatabase pg;
  if (!pg.available()) GTEST_SKIP() << pg.why();
  if (!ChecksPasswords(pg.base()))
    GTEST_SKIP() << "the server has no dtg_password_login (scripts/pg_test_cluster.sh makes it)";
  ASSERT_EQ(RunDtgcal({"archive", "init", pg.uri()}).exit_code, 0);
  const std::string viewer = pg.name() + "_pv";
  {
    hw::PgDb owner(pg.uri(), hw::OpenMode::kReadWrite);
    owner.Exec("CREATE ROLE " + viewer +
               " LOGIN PASSWORD 'right-pass' IN ROLE dtg_viewer, dtg_password_login");
  }
  ServeRequest r;
  r.archive = pg.uri();
  r.listen = "127.0.0.1:0";
  PgServe s(r, std::make_unique<PgLoginAuthenticator>(pg.uri(), ""));
  auto post = [&](const std::string& password) {
    httplib::Client c = s.Client();
    httplib::Result res =
        c.Post("/signin", httplib::Params{{"user", viewer}, {"password", password}});
    EXPECT_TRUE(res);
    return res ? res.value() : httplib::Response();
  };
  // The right password signs in (the login is real and checked), a wrong one does not.
  const httplib::Response ok = post("right-pass");
  ASSERT_EQ(ok.status, 303) << ok.body;
  EXPECT_NE(ok.get_header_value("Set-Cookie").find("dtg_session="), std::string::npos);
  for (int i = 0; i < 5; ++i) {
    const httplib::Response wrong = post("wrong-pass-" + std::to_string(i));
    EXPECT_EQ(wrong.status, 401) << i;
    EXPECT_FALSE(wrong.has_header("Set-Cookie")) << i;
    EXPECT_EQ(wrong.body.find("wrong-pass"), std::string::npos) << wrong.body;
  }
  const httplib::Response throttled = post("right-pass");
  EXPECT_EQ(throttled.status, 429);
  EXPECT_FALSE(throttled.has_header("Set-Cookie"));
}

}  // namespace
}  // namespace dtg::web

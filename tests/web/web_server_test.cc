// The web view's handlers (dtg/web/server.h) through cpp-httplib's client on loopback, an
// ephemeral port: sign-in, the roles, the CSRF token, the approval stored in the archive and its
// signature checked by the verify workflow, and the progress JSON against counts read from the
// archive's tables with SQL here (not through hw::Archive or the web view's readers).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "dtg/app/equipment.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/report/verify.h"
#include "dtg/web/archive_reads.h"
#include "dtg/web/pages.h"
#include "dtg/web/server.h"
#include "dtg/web/sign_in_sessions.h"
#include "dtg/web/users_file.h"
#include "support/child_process.h"
#include "support/test_support.h"

// After the project's headers (httplib.h's system headers clash with Eigen's macros).
#include <httplib.h>

namespace dtg::web {
namespace {

using dtg::test::ReadFile;
using dtg::test::RunDtgcal;
using dtg::test::ScratchDir;

const char* const kSignatory = "A. N. Example";

// One certified session (its lab kept, with the signatory's key) and one stopped part-way by a
// fault, built once with the real dtgcal; each test serves its own copy.
class Archives {
 public:
  Archives() {
    db_ = dir_.File("a.db");
    Run({"certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db_, "--session",
         "run1", "--seed", "3", "--gyro-serial", "G-17"});
    const test::CommandResult k =
        RunDtgcal({"keygen", "--signatory", kSignatory, "--out", dir_.File("a.key")});
    EXPECT_EQ(k.exit_code, 0) << k.err;
    std::string public_key;
    for (std::size_t p = k.out.find("ed25519:"); p != std::string::npos;) {
      public_key = k.out.substr(p, k.out.find_first_of(" \n", p) - p);
      break;
    }
    std::string lab = ReadFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml");
    const std::string role = "    role: Head of laboratory\n";
    lab.replace(lab.find(role), role.size(), role + "    public_key: " + public_key + "\n");
    dir_.Write("lab.yaml", lab);
    Run({"report", db_, "--session", "run1", "--out", dir_.File("draft"), "--no-pdf", "--lab",
         dir_.File("lab.yaml")});
    // Stopped by the simulated rotor at 500 s: some positions measured, the rest not.
    const test::CommandResult part =
        RunDtgcal({"run", "--backend", "sim", "--sim-model", "first-order", "--archive", db_,
                   "--session", "part", "--faults", "rotor-stop:at=500"});
    EXPECT_EQ(part.exit_code, 4) << part.err;
    AddUser(dir_.File("users.yaml"), {"vera", Role::kViewer, HashPassword("v-pass"), "", ""});
    AddUser(dir_.File("users.yaml"), {"otto", Role::kOperator, HashPassword("o-pass"), "", ""});
    AddUser(dir_.File("users.yaml"),
            {"sina", Role::kSignatory, HashPassword("s-pass"), kSignatory, "a.key"});
  }
  const std::string& db() const { return db_; }
  std::string File(const std::string& name) const { return dir_.File(name); }

 private:
  static void Run(const std::vector<std::string>& args) {
    const test::CommandResult r = RunDtgcal(args);
    ASSERT_EQ(r.exit_code, 0) << args[0] << ": " << r.err;
  }
  ScratchDir dir_;
  std::string db_;
};

const Archives& Shared() {
  static const Archives* a = new Archives();
  return *a;
}

// COUNT/SUM straight from the tables.
std::int64_t Sql(const std::string& db, const std::string& query) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, query.c_str(), -1, &s, nullptr), SQLITE_OK) << query;
  std::int64_t v = -1;
  if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(h);
  return v;
}

class Served : public ::testing::Test {
 protected:
  void SetUp() override {
    const Archives& shared = Shared();
    db_ = dir_.File("a.db");
    std::filesystem::copy_file(shared.db(), db_);
    ServeRequest r;
    r.archive = db_;
    r.listen = "127.0.0.1:0";
    r.users_file = shared.File("users.yaml");
    r.interval_months = 12;
    server_ = std::make_unique<WebServer>(
        r, std::make_unique<UsersFileAuthenticator>(shared.File("users.yaml")));
    port_ = server_->Bind();
    thread_ = std::thread([this] { server_->Run(); });
  }
  void TearDown() override {
    server_->Stop();
    thread_.join();
  }

  httplib::Client Client() {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(std::chrono::seconds(120));
    return c;
  }
  // The session cookie of a sign-in ("" when refused).
  std::string SignIn(const std::string& user, const std::string& password, int* status = nullptr) {
    httplib::Client c = Client();
    const auto r = c.Post("/signin", httplib::Params{{"user", user}, {"password", password}});
    EXPECT_TRUE(r);
    if (status) *status = r->status;
    const std::string set = r->get_header_value("Set-Cookie");
    if (r->status != 303 || set.empty()) return "";
    EXPECT_NE(set.find("HttpOnly"), std::string::npos);
    EXPECT_NE(set.find("SameSite=Strict"), std::string::npos);
    return set.substr(0, set.find(';'));
  }
  httplib::Result Get(const std::string& cookie, const std::string& path) {
    httplib::Client c = Client();
    return c.Get(path.c_str(), httplib::Headers{{"Cookie", cookie}});
  }
  httplib::Result Post(const std::string& cookie, const std::string& path,
                       const httplib::Params& form) {
    httplib::Client c = Client();
    return c.Post(path.c_str(), httplib::Headers{{"Cookie", cookie}}, form);
  }
  static std::string Csrf(const std::string& html) {
    std::smatch m;
    return std::regex_search(html, m, std::regex("name=\"csrf\" value=\"([0-9a-f]{64})\""))
               ? m[1].str()
               : "";
  }
  std::int64_t ResultId() {
    return Sql(db_,
               "SELECT max(r.id) FROM results r JOIN sessions s ON s.id = r.session_id "
               "WHERE s.name = 'run1'");
  }
  std::int64_t Approvals() { return Sql(db_, "SELECT count(*) FROM approvals"); }

  ScratchDir dir_;
  std::string db_;
  std::unique_ptr<WebServer> server_;
  std::thread thread_;
  int port_ = 0;
};

TEST_F(Served, PagesNeedASignIn) {
  for (const char* path : {"/gyros", "/sessions", "/results", "/audit", "/passports"}) {
    const auto r = Get("", path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 303) << path;
    EXPECT_EQ(r->get_header_value("Location").rfind("/signin?next=", 0), 0u) << path;
  }
  const auto api = Get("", "/api/sessions");
  EXPECT_EQ(api->status, 401);
  EXPECT_EQ(Get("dtg_session=" + std::string(64, 'a'), "/gyros")->status, 303);
}

TEST_F(Served, WrongPasswordsAreRefusedAndThrottled) {
  int status = 0;
  EXPECT_EQ(SignIn("vera", "wrong", &status), "");
  EXPECT_EQ(status, 401);
  EXPECT_EQ(SignIn("nobody", "v-pass", &status), "");
  EXPECT_EQ(status, 401);
  for (int i = 0; i < 3; ++i) SignIn("vera", "wrong", &status);
  EXPECT_EQ(status, 401);
  // The sixth failure from this address: refused before the password is even checked.
  EXPECT_EQ(SignIn("vera", "v-pass", &status), "");
  EXPECT_EQ(status, 429);
}

TEST_F(Served, PagesShowTheArchive) {
  const std::string cookie = SignIn("vera", "v-pass");
  ASSERT_FALSE(cookie.empty());
  const auto gyros = Get(cookie, "/gyros");
  ASSERT_EQ(gyros->status, 200);
  EXPECT_NE(gyros->body.find("G-17"), std::string::npos);
  EXPECT_NE(gyros->body.find("no certificate yet"), std::string::npos);  // none approved
  EXPECT_NE(gyros->body.find("Current-measurement chain"), std::string::npos);
  const auto sessions = Get(cookie, "/sessions");
  EXPECT_NE(sessions->body.find("run1"), std::string::npos);
  EXPECT_NE(sessions->body.find("part"), std::string::npos);
  EXPECT_EQ(sessions->get_header_value("X-Frame-Options"), "DENY");
  const std::int64_t id = ResultId();
  const auto result = Get(cookie, "/results/" + std::to_string(id));
  ASSERT_EQ(result->status, 200);
  EXPECT_NE(result->body.find("Kx"), std::string::npos);
  EXPECT_EQ(result->body.find("id=\"approve-form\""), std::string::npos);  // not a signatory's
  EXPECT_EQ(Get(cookie, "/results/" + std::to_string(id) + "/draft")->status, 403);
  EXPECT_EQ(Get(cookie, "/results/999999")->status, 404);
  EXPECT_EQ(Get(cookie, "/sessions/nope")->status, 404);
  const auto audit = Get(cookie, "/audit");
  EXPECT_NE(audit->body.find("session created"), std::string::npos);
  EXPECT_NE(audit->body.find("lab file version"), std::string::npos);
  EXPECT_EQ(Get(cookie, "/passports")->status, 200);
}

TEST_F(Served, ProgressMatchesTheArchiveTables) {
  const std::string cookie = SignIn("otto", "o-pass");
  for (const std::string name : {"run1", "part"}) {
    const auto r = Get(cookie, "/api/sessions/" + name + "/progress");
    ASSERT_EQ(r->status, 200);
    const nlohmann::json j = nlohmann::json::parse(r->body);
    const std::string sid = "(SELECT id FROM sessions WHERE name = '" + name + "')";
    const std::int64_t planned_positions =
        Sql(db_, "SELECT count(*) FROM positions WHERE session_id = " + sid);
    const std::int64_t planned_samples = Sql(
        db_, "SELECT coalesce(sum(planned_samples), 0) FROM positions WHERE session_id = " + sid);
    const std::int64_t complete_positions =
        Sql(db_,
            "SELECT count(DISTINCT m.position_id) FROM measurements m JOIN positions p ON "
            "p.id = m.position_id WHERE m.state = 'complete' AND p.session_id = " +
                sid);
    // No measurement is under way in either (run1 complete, part stopped): the samples are the
    // complete measurements' chunks.
    const std::int64_t measured =
        Sql(db_,
            "SELECT coalesce(sum(c.count), 0) FROM sample_chunks c JOIN measurements m ON m.id = "
            "c.measurement_id JOIN positions p ON p.id = m.position_id WHERE m.state = "
            "'complete' AND p.session_id = " +
                sid);
    EXPECT_EQ(j["planned_positions"], planned_positions) << name;
    EXPECT_EQ(j["planned_samples"], planned_samples) << name;
    EXPECT_EQ(j["complete_positions"], complete_positions) << name;
    EXPECT_EQ(j["measured_samples"], measured) << name;
    if (name == "run1") {
      EXPECT_EQ(j["state"], "complete");
      EXPECT_EQ(complete_positions, planned_positions);
    } else {
      EXPECT_NE(j["state"], "complete");
      EXPECT_LT(complete_positions, planned_positions);
      EXPECT_GT(complete_positions, 0);  // stopped part-way, not at the start
      EXPECT_GT(planned_samples, 0);
    }
  }
  const auto all = Get(cookie, "/api/sessions");
  EXPECT_EQ(nlohmann::json::parse(all->body).size(),
            static_cast<std::size_t>(Sql(db_, "SELECT count(*) FROM sessions")));
}

// Every row of `query` as integers (each column read as an int64).
std::vector<std::vector<std::int64_t>> SqlRows(const std::string& db, const std::string& query) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_busy_timeout(h, 10000);  // a session writes meanwhile
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, query.c_str(), -1, &s, nullptr), SQLITE_OK) << query;
  std::vector<std::vector<std::int64_t>> rows;
  while (sqlite3_step(s) == SQLITE_ROW) {
    rows.emplace_back();
    for (int c = 0; c < sqlite3_column_count(s); ++c)
      rows.back().push_back(sqlite3_column_int64(s, c));
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return rows;
}

// A position's state as a rank that only grows while a session measures without faults:
// planned 0, aborted 1, measuring 2, complete 3.
int StateRank(const std::string& state) {
  return state == "complete" ? 3 : state == "measuring" ? 2 : state == "aborted" ? 1 : 0;
}

// Per position of session `name` in execution order, from the tables: {seq, state rank, samples
// (of the complete measurement, else of the one under way), attempts}.
std::vector<std::vector<std::int64_t>> PositionRows(const std::string& db,
                                                    const std::string& name) {
  const std::string sum =
      "(SELECT sum(c.count) FROM sample_chunks c JOIN measurements m ON m.id = c.measurement_id "
      "WHERE m.position_id = p.id AND m.state = ";
  return SqlRows(
      db,
      "SELECT p.seq, CASE WHEN EXISTS (SELECT 1 FROM measurements m WHERE m.position_id = p.id "
      "AND m.state = 'complete') THEN 3 WHEN (SELECT m.state FROM measurements m WHERE "
      "m.position_id = p.id ORDER BY m.id DESC LIMIT 1) = 'measuring' THEN 2 WHEN EXISTS (SELECT 1 "
      "FROM measurements m WHERE m.position_id = p.id) THEN 1 ELSE 0 END, coalesce(" +
          sum + "'complete'), " + sum +
          "'measuring'), 0), (SELECT count(*) FROM measurements m WHERE m.position_id = p.id) "
          "FROM positions p WHERE p.session_id = (SELECT id FROM sessions WHERE name = '" +
          name + "') ORDER BY p.seq");
}

// The progress JSON's positions as PositionRows has them.
std::vector<std::vector<std::int64_t>> JsonRows(const nlohmann::json& j) {
  std::vector<std::vector<std::int64_t>> rows;
  for (const nlohmann::json& q : j["positions"])
    rows.push_back({q["seq"].get<std::int64_t>(), StateRank(q["state"]),
                    q["samples"].get<std::int64_t>(), q["attempts"].get<std::int64_t>()});
  return rows;
}

// The session page's positions table as PositionRows has it (data-seq, data-pos cells).
std::vector<std::vector<std::int64_t>> PageRows(const std::string& html) {
  std::vector<std::vector<std::int64_t>> rows;
  const std::regex row(
      "<tr data-seq=\"(\\d+)\">.*?data-pos=\"state\">([a-z]+)<.*?data-pos=\"samples\">(\\d+)<"
      ".*?data-pos=\"attempts\">(\\d+)<");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), row); it != std::sregex_iterator();
       ++it)
    rows.push_back(
        {std::stoll((*it)[1]), StateRank((*it)[2]), std::stoll((*it)[3]), std::stoll((*it)[4])});
  return rows;
}

// `mid` lies between the tables read before and after it, position by position (what a running
// session writes only grows).
void ExpectBetween(const std::vector<std::vector<std::int64_t>>& before,
                   const std::vector<std::vector<std::int64_t>>& mid,
                   const std::vector<std::vector<std::int64_t>>& after, const std::string& what) {
  ASSERT_EQ(mid.size(), before.size()) << what;
  ASSERT_EQ(mid.size(), after.size()) << what;
  for (std::size_t i = 0; i < mid.size(); ++i) {
    EXPECT_EQ(mid[i][0], before[i][0]) << what;
    for (std::size_t c = 1; c < mid[i].size(); ++c) {
      EXPECT_LE(before[i][c], mid[i][c]) << what << ": position " << i << " column " << c;
      EXPECT_LE(mid[i][c], after[i][c]) << what << ": position " << i << " column " << c;
    }
  }
}

// The session page's positions table while a session writes into the served archive (another
// process, `dtgcal run`): the polled JSON's positions and the page's rows lie between the tables
// read just before and just after them, they grow from one poll to the next, and once the run is
// stopped they equal the tables.
TEST_F(Served, ThePositionsTableFollowsARunningSession) {
  const std::string cookie = SignIn("otto", "o-pass");
  hw::test::ChildProcess run({"run", "--backend", "sim", "--sim-model", "first-order", "--archive",
                              db_, "--session", "live", "--time-scale", "40", "--seed", "7"});
  const std::string url = "/api/sessions/live/progress";
  std::int64_t first_total = -1;
  nlohmann::json first;
  bool grew = false;
  for (int k = 0; k < 400 && !grew; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto before = PositionRows(db_, "live");
    const auto r = Get(cookie, url);
    const auto page = Get(cookie, "/sessions/live");
    const auto after = PositionRows(db_, "live");
    if (r->status == 404) continue;  // not created yet
    ASSERT_EQ(r->status, 200) << r->body;
    const nlohmann::json j = nlohmann::json::parse(r->body);
    if (j["state"] != "running" || before.empty()) continue;
    ExpectBetween(before, JsonRows(j), after, "JSON");
    if (page->status == 200) {
      EXPECT_NE(page->body.find("<table id=\"positions\" data-positions=\"live\">"),
                std::string::npos);
      EXPECT_NE(page->body.find(url), std::string::npos);  // the page polls its progress
    }
    std::int64_t total = 0;
    for (const auto& q : JsonRows(j)) total += q[2];
    if (total == 0) continue;
    if (first_total < 0) {
      first_total = total;
      first = j;
    } else if (total > first_total) {
      grew = JsonRows(j) != JsonRows(first);
    }
  }
  EXPECT_TRUE(grew) << "the positions did not change while the session ran";
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(60), 130);
  const auto tables = PositionRows(db_, "live");
  EXPECT_EQ(JsonRows(nlohmann::json::parse(Get(cookie, url)->body)), tables);
  EXPECT_EQ(PageRows(Get(cookie, "/sessions/live")->body), tables);
  EXPECT_EQ(tables.size(), 8u);
}

// The progress of a session is read in one statement (not one per position), and reads what the
// archive's per-position reads give: the sessions page is the same, byte for byte.
TEST_F(Served, ProgressIsOneStatementPerSessionWithTheSameOutput) {
  std::unique_ptr<hw::Archive> a = OpenForReading(db_);
  std::vector<SessionProgress> all;
  std::vector<std::string> statements;
  sqlite3_trace_v2(
      a->sqlite_db().handle(), SQLITE_TRACE_STMT,
      [](unsigned, void* list, void* stmt, void*) {
        static_cast<std::vector<std::string>*>(list)->push_back(
            sqlite3_sql(static_cast<sqlite3_stmt*>(stmt)));
        return 0;
      },
      &statements);
  const std::vector<hw::SessionRecord> sessions = a->Sessions();
  statements.clear();
  for (const hw::SessionRecord& s : sessions) all.push_back(ProgressOf(*a, s));
  sqlite3_trace_v2(a->sqlite_db().handle(), 0, nullptr, nullptr);
  EXPECT_EQ(statements.size(), sessions.size());
  // The same progress through the per-position reads (Positions, then Measurements of each).
  std::vector<SessionProgress> per_position;
  for (const hw::SessionRecord& s : sessions) {
    SessionProgress p;
    p.session = s;
    for (const hw::PositionRecord& pos : a->Positions(s.id)) {
      PositionProgress pp;
      pp.position = pos;
      const std::vector<hw::MeasurementRecord> ms = a->Measurements(pos.id);
      pp.attempts = static_cast<int>(ms.size());
      for (const hw::MeasurementRecord& m : ms)
        if (m.state == "complete") {
          pp.state = "complete";
          pp.samples = m.samples;
        }
      if (pp.state != "complete" && !ms.empty()) {
        pp.state = ms.back().state == "measuring" ? "measuring" : "aborted";
        pp.samples = ms.back().state == "measuring" ? ms.back().samples : 0;
      }
      p.planned_samples += pos.planned_samples;
      p.measured_samples += pp.samples;
      p.complete_positions += pp.state == "complete";
      p.positions.push_back(pp);
    }
    p.planned_positions = static_cast<int>(p.positions.size());
    per_position.push_back(p);
  }
  EXPECT_EQ(SessionsBody(all), SessionsBody(per_position));
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(SessionBody(all[i], {}, {}), SessionBody(per_position[i], {}, {}));
    EXPECT_EQ(PositionsJson(all[i]), PositionsJson(per_position[i]));
  }
  const std::string cookie = SignIn("vera", "v-pass");
  const auto page = Get(cookie, "/sessions");
  EXPECT_NE(page->body.find(SessionsBody(per_position)), std::string::npos);
}

TEST_F(Served, OnlyASignatoryWithTheSessionsTokenApproves) {
  const std::string path = "/results/" + std::to_string(ResultId()) + "/approve";
  for (const auto& [user, password] :
       std::vector<std::pair<std::string, std::string>>{{"vera", "v-pass"}, {"otto", "o-pass"}}) {
    const std::string cookie = SignIn(user, password);
    const std::string csrf = Csrf(Get(cookie, "/gyros")->body);  // the sign-out form's
    ASSERT_FALSE(csrf.empty());
    const auto r = Post(cookie, path, {{"csrf", csrf}});
    EXPECT_EQ(r->status, 403) << user;
  }
  EXPECT_EQ(Approvals(), 0);

  const std::string cookie = SignIn("sina", "s-pass");
  const std::string page = Get(cookie, "/results/" + std::to_string(ResultId()))->body;
  EXPECT_NE(page.find("id=\"approve-form\""), std::string::npos);
  const std::string csrf = Csrf(page);
  EXPECT_EQ(Post(cookie, path, {})->status, 403);                                // no token
  EXPECT_EQ(Post(cookie, path, {{"csrf", std::string(64, '0')}})->status, 403);  // another
  EXPECT_EQ(Post("", path, {{"csrf", csrf}})->status, 403);                      // no session
  // Another session's token (the viewer's) is not this one's.
  const std::string other = Csrf(Get(SignIn("vera", "v-pass"), "/gyros")->body);
  EXPECT_EQ(Post(cookie, path, {{"csrf", other}})->status, 403);
  httplib::Client c = Client();
  const auto cross =
      c.Post(path.c_str(), httplib::Headers{{"Cookie", cookie}, {"Origin", "http://evil.example"}},
             httplib::Params{{"csrf", csrf}});
  EXPECT_EQ(cross->status, 403);
  EXPECT_EQ(Approvals(), 0);

  const auto ok = Post(cookie, path, {{"csrf", csrf}});
  ASSERT_EQ(ok->status, 303) << ok->body;
  const std::string location = ok->get_header_value("Location");
  ASSERT_EQ(location.rfind("/certificates/", 0), 0u);
  EXPECT_EQ(Approvals(), 1);
  hw::Archive archive(db_, hw::OpenMode::kReadOnly);
  const std::vector<hw::ApprovalRecord> stored = archive.Approvals();
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].signatory, kSignatory);
  EXPECT_EQ(stored[0].result_id, ResultId());
  EXPECT_EQ("/certificates/" + stored[0].number, location);

  // The page serves the signed HTML; its copy verifies against the archive's approval.
  const auto cert = Get(cookie, location);
  ASSERT_EQ(cert->status, 200);
  EXPECT_EQ(cert->body, stored[0].html);
  const std::string copy = dir_.File("copy.html");
  std::ofstream(copy, std::ios::binary) << cert->body;
  report::VerifyRequest v;
  v.file = copy;
  v.archive = db_;
  const report::VerifyOutcome out = report::Verify(v);
  EXPECT_TRUE(out.valid) << out.reason;
  EXPECT_EQ(out.signatory, kSignatory);
  const test::CommandResult cli = RunDtgcal({"verify", copy, "--archive", db_});
  EXPECT_EQ(cli.exit_code, 0) << cli.out << cli.err;
  // The JSON as downloaded and the signature file beside it verify without the archive's help.
  std::filesystem::create_directory(dir_.File("dl"));
  std::ofstream(dir_.File("dl/certificate.json"), std::ios::binary)
      << Get(cookie, location + "/certificate.json")->body;
  std::ofstream(dir_.File("dl/certificate.sig"), std::ios::binary)
      << Get(cookie, location + "/certificate.sig")->body;
  const test::CommandResult sig =
      RunDtgcal({"verify", dir_.File("dl/certificate.json"), "--lab", Shared().File("lab.yaml")});
  EXPECT_EQ(sig.exit_code, 0) << sig.out << sig.err;
  EXPECT_EQ(Get(cookie, location + "/certificate.pdf")->status, 404);  // approved without it

  // Approved once: a second approval without a reason is refused, nothing more stored.
  const auto again = Post(cookie, path, {{"csrf", csrf}});
  EXPECT_EQ(again->status, 409);
  EXPECT_NE(again->body.find("approve.approved"), std::string::npos);
  EXPECT_EQ(Approvals(), 1);
  EXPECT_NE(again->body.find("the reason for the amendment"), std::string::npos);  // its words
  // An amendment through the same form, with its reason: version 2, substituting the first.
  const auto amended =
      Post(cookie, path, {{"csrf", csrf}, {"amendment_reason", "customer address corrected"}});
  ASSERT_EQ(amended->status, 303) << amended->body;
  EXPECT_EQ(Sql(db_, "SELECT count(*) FROM approvals WHERE version = 2 AND amends = '" +
                         stored[0].number + "' AND reason = 'customer address corrected'"),
            1);
  const auto gyros = Get(cookie, "/gyros");
  EXPECT_NE(gyros->body.find(stored[0].number + "-A1"), std::string::npos);
  EXPECT_NE(gyros->body.find("in date"), std::string::npos);  // 12 months from today

  // Due 12 months after the certificate's date: in date on that day, overdue the day after.
  // The newest approval (the amendment) is the gyro's last certificate.
  const hw::ApprovalRecord last = archive.Approvals().back();
  EXPECT_EQ(last.version, 2);
  const std::string signed_day = last.signed_utc.substr(0, 10);
  const int year = std::stoi(signed_day.substr(0, 4));
  const std::string due = std::to_string(year + 1) + signed_day.substr(4);
  const std::string after = std::to_string(year + 2) + "-01-01";
  // The stopped session's gyro (the simulator's own serial) has no certificate.
  auto g17 = [&](std::optional<int> months, const std::string& today) {
    for (const GyroSummary& g : GyroSummaries(archive, months, today))
      if (g.serial == "G-17") return g;
    ADD_FAILURE() << "no G-17";
    return GyroSummary{};
  };
  const GyroSummary g = g17(12, due);
  EXPECT_EQ(g.last_certificate, last.number);
  if (signed_day.substr(5) != "02-29") {
    EXPECT_EQ(g.due, due);
  }
  EXPECT_FALSE(g.overdue);
  EXPECT_TRUE(g17(12, after).overdue);
  EXPECT_FALSE(g17(std::nullopt, after).interval_months);

  // The equipment register's interval wins over the lab-wide one: 6 months after the same date;
  // the page names the register's instrument instead of the lab file's chain.
  {
    hw::Archive writer(db_, hw::OpenMode::kReadWrite);
    hw::EquipmentRecord e;
    e.kind = "gyro";
    e.serial = "G-17";
    e.model = "DTG-20";
    e.owner = "Example Owner";
    e.interval_months = 6;
    writer.AppendEquipment(e);
    hw::EquipmentRecord i;
    i.kind = "instrument";
    i.serial = "SH-77";
    i.description = "shunt";
    i.certificate = "CAL-77";
    i.issuer = "Example Metrology";
    i.due = "2020-01-31";
    writer.AppendEquipment(i);
  }
  const int month = std::stoi(signed_day.substr(5, 2));
  char six[16];
  std::snprintf(six, sizeof six, "%04d-%02d-", month > 6 ? year + 1 : year,
                month > 6 ? month - 6 : month + 6);
  const GyroSummary r = g17(12, due);
  EXPECT_TRUE(r.registered);
  EXPECT_EQ(r.interval_months, 6);
  EXPECT_EQ(r.model, "DTG-20");
  if (std::stoi(signed_day.substr(8, 2)) <= 28) {
    EXPECT_EQ(r.due, six + signed_day.substr(8, 2));
  }
  const auto registered = Get(cookie, "/gyros");
  EXPECT_NE(registered->body.find("6 months, register"), std::string::npos) << registered->body;
  EXPECT_NE(registered->body.find("SH-77: shunt"), std::string::npos);
  EXPECT_NE(registered->body.find("CAL-77"), std::string::npos);
}

TEST(SignInSessions, EndAfterIdleTimeAndAtSignOut) {
  SignInSessions sessions(std::chrono::milliseconds(200));
  const std::string a = sessions.Open({"a", Role::kViewer, "", ""});
  const std::string b = sessions.Open({"b", Role::kSignatory, "S", "k"});
  ASSERT_EQ(a.size(), 64u);
  EXPECT_NE(a, b);
  const std::optional<SignedIn> in = sessions.Find(b);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->who.user, "b");
  EXPECT_NE(in->csrf, sessions.Find(a)->csrf);  // each session its own token
  EXPECT_FALSE(sessions.Find(std::string(64, '0')));
  sessions.Close(a);
  EXPECT_FALSE(sessions.Find(a));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(sessions.Find(b));  // idle too long
  EXPECT_TRUE(SameSecret(in->csrf, in->csrf));
  EXPECT_FALSE(SameSecret(in->csrf, in->csrf.substr(1)));
  EXPECT_FALSE(SameSecret("", ""));
}

TEST(SignInThrottle, RefusesAfterTheFailuresUntilTheWindowPassed) {
  SignInThrottle t(3, std::chrono::milliseconds(200));
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(t.Allowed("u", "1.2.3.4"));
    t.Failed("u", "1.2.3.4");
  }
  EXPECT_FALSE(t.Allowed("u", "5.6.7.8"));  // the user name's count
  EXPECT_FALSE(t.Allowed("v", "1.2.3.4"));  // the address's count
  EXPECT_TRUE(t.Allowed("v", "5.6.7.8"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(t.Allowed("u", "1.2.3.4"));
}

TEST(Dates, MonthsAddedClampToTheMonthsLastDay) {
  EXPECT_EQ(app::AddMonths("2026-01-31", 1), "2026-02-28");
  EXPECT_EQ(app::AddMonths("2028-01-31", 1), "2028-02-29");  // leap year
  EXPECT_EQ(app::AddMonths("2100-01-31", 1), "2100-02-28");  // not a leap year (century)
  EXPECT_EQ(app::AddMonths("2026-11-15", 14), "2028-01-15");
  EXPECT_EQ(app::AddMonths("2026-12-25", 12), "2027-12-25");
  EXPECT_EQ(app::AddMonths("not a date", 1), "");
}

TEST_F(Served, SignInGoesBackOnlyToThisSite) {
  httplib::Client c = Client();
  for (const char* next :
       {"//evil.example/x", "/\\evil.example", "http://evil.example/", "/\t/evil.example"}) {
    const std::string n = next;
    const auto r =
        c.Post("/signin", httplib::Params{{"user", "vera"}, {"password", "v-pass"}, {"next", n}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->get_header_value("Location"), "/gyros") << next;
  }
  const auto r = c.Post(
      "/signin", httplib::Params{{"user", "vera"}, {"password", "v-pass"}, {"next", "/audit"}});
  EXPECT_EQ(r->get_header_value("Location"), "/audit");
}

TEST_F(Served, SignOutEndsTheSession) {
  const std::string cookie = SignIn("otto", "o-pass");
  const std::string csrf = Csrf(Get(cookie, "/gyros")->body);
  EXPECT_EQ(Post(cookie, "/signout", {{"csrf", csrf}})->status, 303);
  EXPECT_EQ(Get(cookie, "/gyros")->status, 303);
}

TEST(ServeRequest, ListenIsCheckedAndLoopbackByDefault) {
  EXPECT_EQ(ParseListen("127.0.0.1:8080").port, 8080);
  EXPECT_EQ(ParseListen("[::1]:0").host, "::1");
  for (const char* bad : {"8080", "host:", ":80", "1.2.3.4:70000", "::1:80", "a b:80"})
    EXPECT_THROW(ParseListen(bad), Error) << bad;
  EXPECT_TRUE(IsLoopback("127.1.2.3"));
  EXPECT_FALSE(IsLoopback("0.0.0.0"));
  EXPECT_FALSE(IsLoopback("192.168.1.5"));
  ServeRequest r;
  r.archive = "a.db";
  r.users_file = "u.yaml";
  r.listen = "0.0.0.0:8080";
  try {
    r.Validate();
    ADD_FAILURE() << "a non-loopback address was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "request.listen");
    EXPECT_NE(std::string(e.what()).find("reverse-proxy"), std::string::npos);
  }
  r.allow_remote = true;
  EXPECT_NO_THROW(r.Validate());
}

TEST(UsersFile, HashesVerifyAndTheFileIsTheOwners) {
  ScratchDir dir;
  const std::string path = dir.File("u.yaml");
  AddUser(path, {"ada", Role::kAdministrator, HashPassword("pw"), "", ""});
  EXPECT_EQ(std::filesystem::status(path).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  EXPECT_EQ(ReadFile(path).find("pw\""), std::string::npos);
  EXPECT_THROW(AddUser(path, {"ada", Role::kViewer, HashPassword("x"), "", ""}), Error);
  UsersFileAuthenticator auth(path);
  EXPECT_TRUE(auth.SignIn("ada", "pw"));
  EXPECT_EQ(auth.SignIn("ada", "pw")->role, Role::kAdministrator);
  EXPECT_FALSE(auth.SignIn("ada", "pW"));
  EXPECT_FALSE(auth.SignIn("eve", "pw"));
  EXPECT_THROW(ParseUsersFile("format: dtg-web-users/1\nusers:\n  - {name: s, role: signatory, "
                              "password_hash: \"" +
                                  HashPassword("a") + "\"}\n",
                              "t"),
               Error);  // a signatory without a key
  EXPECT_THROW(ParseUsersFile("format: dtg-web-users/1\nusers:\n  - {name: s, role: viewer, "
                              "password_hash: plain}\n",
                              "t"),
               Error);
}

// The command's exit codes (docs/cli.md): a port in use 4, a bad or remote address and a missing
// archive 2, SIGINT a clean stop (0).
TEST(ServeCommand, ExitCodesAndACleanStop) {
  const Archives& shared = Shared();
  hw::test::ChildProcess serve({"serve", "--archive", shared.db(), "--users",
                                shared.File("users.yaml"), "--listen", "127.0.0.1:0"});
  const std::string line = serve.ReadLine(30);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(line, m, std::regex("http://127\\.0\\.0\\.1:(\\d+)/"))) << line;
  const std::string taken = "127.0.0.1:" + m[1].str();
  const test::CommandResult busy = RunDtgcal(
      {"serve", "--archive", shared.db(), "--users", shared.File("users.yaml"), "--listen", taken});
  EXPECT_EQ(busy.exit_code, 4) << busy.err;
  EXPECT_NE(busy.err.find("[serve.listen]"), std::string::npos) << busy.err;
  EXPECT_NE(busy.err.find("in use"), std::string::npos) << busy.err;
  const test::CommandResult remote =
      RunDtgcal({"serve", "--archive", shared.db(), "--users", shared.File("users.yaml"),
                 "--listen", "0.0.0.0:0"});
  EXPECT_EQ(remote.exit_code, 2);
  EXPECT_NE(remote.err.find("--allow-remote"), std::string::npos) << remote.err;
  EXPECT_NE(remote.err.find("[request.listen]"), std::string::npos) << remote.err;
  const test::CommandResult missing =
      RunDtgcal({"serve", "--archive", shared.File("nope.db"), "--users", shared.File("users.yaml"),
                 "--listen", "127.0.0.1:0"});
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  const test::CommandResult no_users =
      RunDtgcal({"serve", "--archive", shared.db(), "--users", shared.File("none.yaml"), "--listen",
                 "127.0.0.1:0"});
  EXPECT_EQ(no_users.exit_code, 2);
  EXPECT_NE(no_users.err.find("[web.users.open]"), std::string::npos) << no_users.err;
  EXPECT_FALSE(std::filesystem::exists(shared.File("nope.db")));  // not created by a reader
  serve.Signal(SIGINT);
  EXPECT_EQ(serve.Wait(30), 0);
}

}  // namespace
}  // namespace dtg::web

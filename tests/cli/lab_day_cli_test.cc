// The lab's day as one path (issue 27, item 4): `latest` is the archive's newest session by
// creation time, `report --gyro` that gyro's latest result, `--gyro-serial` the serial the
// archive records, the simulator draws a new seed per session and records it, and
// `dtgcal --help` lists the commands in the lab's order. The facts are read back from the
// archive with SQLite and from the result files, not from the command's own report.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "shipped_paths.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

// The fast simulator: the first-order loop, so that a session takes a fraction of a second.
std::vector<std::string> SimRun(const std::string& command, const std::string& db,
                                const std::string& session, std::vector<std::string> more = {}) {
  std::vector<std::string> args = {command, "--archive",   db,           "--session",
                                   session, "--sim-model", "first-order"};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// Runs one SQL statement on the archive (a test's own edit or query); returns the first column
// of every row.
std::vector<std::string> Sql(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  std::vector<std::string> rows;
  EXPECT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &q, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  while (q && sqlite3_step(q) == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(q, 0);
    rows.push_back(text ? reinterpret_cast<const char*>(text) : "");
  }
  sqlite3_finalize(q);
  sqlite3_close(db);
  return rows;
}

// The session named in an exported CSV's comment ("..., session NAME").
std::string ExportedSession(const std::string& db, const std::string& session,
                            const ScratchDir& d) {
  static int exports = 0;
  const std::string csv = d.File("latest-" + std::to_string(++exports) + ".csv");
  const CommandResult r = RunDtgcal({"export", db, "--session", session, "--csv", csv});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string text = ReadFile(csv);
  const std::size_t at = text.find(", session ");
  if (at == std::string::npos) return "";
  return text.substr(at + 10, text.find('\n', at) - at - 10);
}

TEST(LabDay, LatestIsTheNewestSessionByCreationTime) {
  ScratchDir d;
  const std::string db = d.File("a.db");
  // Created in this order; the names sort the other way, so neither name nor alphabet decides.
  for (const char* name : {"zeta", "alpha"})
    ASSERT_EQ(RunDtgcal(SimRun("run", db, name, {"--seed", "1"})).exit_code, 0);
  EXPECT_EQ(ExportedSession(db, "latest", d), "alpha");
  // The creation time decides, not the row order: zeta made newer by its time.
  Sql(db, "UPDATE sessions SET created_utc = '2099-01-01T00:00:00Z' WHERE name = 'zeta'");
  EXPECT_EQ(ExportedSession(db, "latest", d), "zeta");
  // A tie in the second: the one created later.
  Sql(db, "UPDATE sessions SET created_utc = '2099-01-01T00:00:00Z'");
  EXPECT_EQ(ExportedSession(db, "latest", d), "alpha");
  // The other readers of a session take it too.
  const CommandResult allan = RunDtgcal({"allan", db, "--session", "latest", "--taus", "decade"});
  EXPECT_EQ(allan.exit_code, 0) << allan.err;
  const CommandResult solve =
      RunDtgcal({"solve", "--archive", db, "--session", "latest", "--json", d.File("r.json")});
  ASSERT_EQ(solve.exit_code, 0) << solve.err;
  EXPECT_EQ(nlohmann::json::parse(ReadFile(d.File("r.json")))["fit"]["sessions"],
            nlohmann::json::array({"alpha"}));
  // A new session cannot be named so: it would shadow the keyword.
  const CommandResult named = RunDtgcal(SimRun("run", db, "latest", {"--seed", "1"}));
  EXPECT_EQ(named.exit_code, 2);
  EXPECT_NE(named.err.find("[request.session]"), std::string::npos) << named.err;
  EXPECT_TRUE(Sql(db, "SELECT name FROM sessions WHERE name = 'latest'").empty());
}

TEST(LabDay, ReportOfAGyroIsItsLatestResult) {
  ScratchDir d;
  const std::string db = d.File("a.db");
  // GA, GB, then GA again: GA's latest result is the third session's, the archive's latest
  // session is also the third; GB's latest is the second.
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"c1", "GA"}, {"c2", "GB"}, {"c3", "GA"}};
  for (std::size_t i = 0; i < runs.size(); ++i)
    ASSERT_EQ(RunDtgcal(SimRun("certify", db, runs[i].first,
                               {"--gyro-serial", runs[i].second, "--seed", std::to_string(i + 1)}))
                  .exit_code,
              0);
  auto certified = [&](std::vector<std::string> which, const std::string& out) {
    std::vector<std::string> args = {"report", db, "--out", d.File(out), "--no-pdf"};
    args.insert(args.end(), which.begin(), which.end());
    const CommandResult r = RunDtgcal(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    if (r.exit_code != 0) return nlohmann::json();
    return nlohmann::json::parse(ReadFile(d.File(out + "/certificate.json")))["session"];
  };
  EXPECT_EQ(certified({"--gyro", "GA"}, "ga")["name"], "c3");
  EXPECT_EQ(certified({"--gyro", "GB"}, "gb")["name"], "c2");
  EXPECT_EQ(certified({"--session", "latest"}, "latest")["name"], "c3");
  EXPECT_EQ(certified({"--session", "latest", "--gyro", "GB"}, "latest-gb")["name"], "c2");
  EXPECT_EQ(certified({"--gyro", "GB"}, "gb2")["gyro"], "GB");
  // A gyro without results, and a session of another gyro than the one named.
  const CommandResult none =
      RunDtgcal({"report", db, "--gyro", "GC", "--out", d.File("gc"), "--no-pdf"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("gyros with results: GA, GB"), std::string::npos) << none.err;
  const CommandResult no_session = RunDtgcal(
      {"report", db, "--session", "latest", "--gyro", "GC", "--out", d.File("gc2"), "--no-pdf"});
  EXPECT_EQ(no_session.exit_code, 2);
  EXPECT_NE(no_session.err.find("no session of gyro 'GC'"), std::string::npos) << no_session.err;
  EXPECT_NE(no_session.err.find("gyros with sessions: GA, GB"), std::string::npos)
      << no_session.err;
  const CommandResult other = RunDtgcal(
      {"report", db, "--session", "c2", "--gyro", "GA", "--out", d.File("other"), "--no-pdf"});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("[request.gyro]"), std::string::npos) << other.err;
}

TEST(LabDay, TheGyroSerialGivenIsTheOneRecorded) {
  ScratchDir d;
  const std::string db = d.File("a.db");
  const CommandResult c = RunDtgcal(SimRun(
      "certify", db, "s", {"--gyro-serial", "SN-0107", "--seed", "1", "--json", d.File("r.json")}));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(Sql(db, "SELECT g.serial FROM sessions s JOIN gyros g ON g.id = s.gyro_id"),
            std::vector<std::string>{"SN-0107"});
  // The simulator's own serial is the description's id: kept beside the operator's.
  const nlohmann::json options = nlohmann::json::parse(
      Sql(db, "SELECT backend_options_json FROM sessions WHERE name = 's'").at(0));
  EXPECT_EQ(options["reported_gyro_serial"], "GVK6-T2");
  EXPECT_EQ(nlohmann::json::parse(ReadFile(d.File("r.json")))["gyros"][0]["id"], "SN-0107");
  EXPECT_EQ(RunDtgcal({"history", db, "--gyro", "SN-0107"}).exit_code, 0);
  EXPECT_NE(RunDtgcal({"sessions", db}).out.find("SN-0107"), std::string::npos);
  // A serial the measurements file's gyro column could not hold.
  for (const std::string& bad :
       std::vector<std::string>{"a,b", "with \"quote\"", std::string(65, 'g')}) {
    const CommandResult r = RunDtgcal(SimRun("run", db, "bad", {"--gyro-serial", bad}));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("[request.gyro_serial]"), std::string::npos) << r.err;
  }
}

TEST(LabDay, AResumeOfAnOperatorNamedGyroChecksTheControllersSerial) {
  ScratchDir d;
  const std::string db = d.File("a.db");
  // The rotor stops after 100 s of device time: exit 4, resumable.
  const CommandResult first = RunDtgcal({"run", "--archive", db, "--session", "r", "--gyro-serial",
                                         "SN-9", "--seed", "1", "--faults", "rotor-stop:at=100"});
  ASSERT_EQ(first.exit_code, 4) << first.err;
  // Another serial than the session's is refused before anything runs.
  const CommandResult wrong =
      RunDtgcal({"run", "--archive", db, "--resume", "r", "--gyro-serial", "SN-8"});
  EXPECT_EQ(wrong.exit_code, 2) << wrong.err;
  EXPECT_NE(wrong.err.find("session 'r' measured gyro 'SN-9', not --gyro-serial 'SN-8'"),
            std::string::npos)
      << wrong.err;
  EXPECT_NE(wrong.err.find("[request.gyro_serial]"), std::string::npos) << wrong.err;
  // The same gyro: the simulator reports its own serial, which is the one it reported at the
  // start, so the session goes on (before, GVK6-T2 was compared with SN-9: hw.wrong-gyro).
  const CommandResult resumed =
      RunDtgcal({"run", "--archive", db, "--resume", "latest", "--gyro-serial", "SN-9"});
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(Sql(db, "SELECT state FROM sessions WHERE name = 'r'"),
            std::vector<std::string>{"complete"});
}

// A JSON file the command wrote.
nlohmann::json Result(const ScratchDir& d, const std::string& name) {
  return nlohmann::json::parse(ReadFile(d.File(name)));
}

TEST(LabDay, EverySimulatedSessionDrawsItsSeedAndRecordsIt) {
  ScratchDir d;
  const std::string db = d.File("a.db");
  for (const char* n : {"1", "2"}) {
    // Stored even when a draw fails the consistency gate (p < 1e-3, now and then).
    const CommandResult c =
        RunDtgcal(SimRun("certify", db, std::string("c") + n,
                         {"--json", d.File(std::string("r") + n), "--accept-inconsistent"}));
    ASSERT_EQ(c.exit_code, 0) << c.err;
    EXPECT_NE(c.err.find("seed "), std::string::npos) << c.err;
    EXPECT_NE(c.err.find("drawn for this session"), std::string::npos) << c.err;
  }
  const nlohmann::json r1 = Result(d, "r1"), r2 = Result(d, "r2");
  ASSERT_TRUE(r1["fit"]["sim_seed"].is_number_unsigned());
  ASSERT_TRUE(r2["fit"]["sim_seed"].is_number_unsigned());
  EXPECT_NE(r1["fit"]["sim_seed"], r2["fit"]["sim_seed"]);
  // Independent sessions: their estimates differ (before: seed 1 both times, the same bytes).
  EXPECT_NE(r1["gyros"][0]["parameters"]["Kx"]["value"],
            r2["gyros"][0]["parameters"]["Kx"]["value"]);
  // The archive records the seed with the session, as the result does.
  const nlohmann::json options = nlohmann::json::parse(
      Sql(db, "SELECT backend_options_json FROM sessions WHERE name = 'c1'").at(0));
  EXPECT_EQ(options["seed"], r1["fit"]["sim_seed"]);
  // The recorded seed repeats the session: the same estimates, to the bit.
  const std::string seed = std::to_string(r1["fit"]["sim_seed"].get<std::uint64_t>());
  const CommandResult again = RunDtgcal(SimRun(
      "certify", db, "again", {"--seed", seed, "--json", d.File("r3"), "--accept-inconsistent"}));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.err.find("drawn for this session"), std::string::npos) << again.err;
  const nlohmann::json r3 = Result(d, "r3");
  EXPECT_EQ(r3["gyros"][0]["parameters"], r1["gyros"][0]["parameters"]);
  EXPECT_EQ(r3["fit"]["sim_seed"], r1["fit"]["sim_seed"]);
  // With the draws, a gyro's repeatability over sessions is no longer exactly 0.
  const CommandResult h =
      RunDtgcal({"history", db, "--gyro", r1["gyros"][0]["id"], "--json", d.File("h.json")});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  const nlohmann::json hist = Result(d, "h.json");
  EXPECT_GT(hist["repeatability"]["parameters"]["Kx"]["sd"].get<double>(), 0.0) << hist.dump();
}

TEST(LabDay, HelpListsTheCommandsInTheLabsOrder) {
  const CommandResult h = RunDtgcal({"--help"});
  ASSERT_EQ(h.exit_code, 0);
  // The order docs/lab-day.md follows: acquire, the stand, analyse, report, the tools.
  const std::vector<std::string> order = {
      "Acquire",       "\n  run ",      "\n  certify ", "\n  sessions ", "The stand",
      "\n  passport ", "Analyse",       "\n  solve ",   "\n  allan ",    "\n  plan ",
      "Report",        "\n  report ",   "\n  history ", "\n  export ",   "Tools",
      "\n  emulator ", "\n  simulate ", "\n  study "};
  std::size_t at = 0;
  for (const std::string& word : order) {
    const std::size_t found = h.out.find(word, at);
    ASSERT_NE(found, std::string::npos) << "'" << word << "' after offset " << at << "\n" << h.out;
    at = found;
  }
  EXPECT_NE(h.out.find("docs/lab-day.md"), std::string::npos);
}

}  // namespace
}  // namespace dtg::test

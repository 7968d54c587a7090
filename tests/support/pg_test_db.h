// A fresh PostgreSQL database for one test, on the server the test run was given: the URI in
// $DTG_TEST_PG_URI, or in the first line of the file $DTG_TEST_PG_URI_FILE names (written by
// scripts/pg_test_cluster.sh, the `pg` tests' ctest fixture). Without one, available() is false
// and why() says so (the test skips with that message). The database is dropped afterwards.
// Header-only: the tests that use it link dtg_hw (the archive's libpq connection).
#pragma once

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>

#include "dtg/error.h"
#include "dtg/hw/archive/pg_db.h"

namespace dtg::test {

// The server's base URI (its maintenance database), "" when none was given.
inline std::string PgTestBaseUri() {
  if (const char* uri = std::getenv("DTG_TEST_PG_URI"); uri && *uri) return uri;
  if (const char* file = std::getenv("DTG_TEST_PG_URI_FILE"); file && *file) {
    std::ifstream in(file);
    std::string line;
    if (std::getline(in, line)) return line;
  }
  return "";
}

// `uri` with its database (the URI's path) replaced by `db`.
inline std::string PgUriWithDatabase(const std::string& uri, const std::string& db) {
  const std::size_t scheme = uri.find("://");
  const std::size_t path = uri.find('/', scheme + 3);
  const std::size_t query = uri.find('?', scheme + 3);
  const std::size_t authority_end = std::min(path, query);
  const std::string head =
      uri.substr(0, authority_end == std::string::npos ? uri.size() : authority_end);
  const std::string tail = query == std::string::npos ? "" : uri.substr(query);
  return head + "/" + db + tail;
}

class PgTestDatabase {
 public:
  PgTestDatabase() {
    base_ = PgTestBaseUri();
    if (base_.empty()) {
      why_ =
          "no PostgreSQL server for the tests: set DTG_TEST_PG_URI, or run them through ctest "
          "(its pg fixture starts one with scripts/pg_test_cluster.sh)";
      return;
    }
    static std::atomic<int> counter{0};
    name_ = "dtg_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++) + "_" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count() % 1000000);
    try {
      hw::PgDb admin(base_, hw::OpenMode::kReadWrite);
      admin.Exec("CREATE DATABASE " + name_);
      uri_ = PgUriWithDatabase(base_, name_);
    } catch (const dtg::Error& e) {
      why_ = std::string("the PostgreSQL server for the tests cannot be used: ") + e.what();
    }
  }
  ~PgTestDatabase() {
    if (uri_.empty()) return;
    try {
      hw::PgDb admin(base_, hw::OpenMode::kReadWrite);
      admin.Exec("DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
    } catch (...) {
      // a leftover database of a throwaway cluster
    }
  }
  PgTestDatabase(const PgTestDatabase&) = delete;
  PgTestDatabase& operator=(const PgTestDatabase&) = delete;

  bool available() const { return !uri_.empty(); }
  const std::string& why() const { return why_; }
  const std::string& uri() const { return uri_; }  // the fresh database
  const std::string& base() const { return base_; }
  const std::string& name() const { return name_; }

 private:
  std::string base_, name_, uri_, why_;
};

}  // namespace dtg::test

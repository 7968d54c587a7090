// A PostgreSQL cluster of one test's own (the shared one of the `pg` fixture serves the other
// tests): started, paused (the server stopped, its data kept: a server that goes away
// mid-session), resumed and removed by scripts/pg_test_cluster.sh. uri() is empty when no
// server binaries are installed (the test then skips, saying so). Header-only.
#pragma once

#include <cstdlib>
#include <fstream>
#include <string>

#include "support/test_support.h"

namespace dtg::test {

class OwnCluster {
 public:
  explicit OwnCluster(const ScratchDir& dir) : state_(dir.File("cluster.state")) {
    if (Script("start") != 0) return;
    std::ifstream in(state_);
    std::getline(in, uri_);
  }
  ~OwnCluster() { Script("stop"); }
  OwnCluster(const OwnCluster&) = delete;
  OwnCluster& operator=(const OwnCluster&) = delete;
  // start | stop | pause | resume; the script's exit status.
  int Script(const std::string& action) const {
    return std::system((std::string(DTG_SOURCE_DIR) + "/scripts/pg_test_cluster.sh " + action +
                        " " + state_ + " >/dev/null")
                           .c_str());
  }
  const std::string& uri() const { return uri_; }

 private:
  std::string state_, uri_;
};

}  // namespace dtg::test

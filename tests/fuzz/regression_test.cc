// Every file of tests/fuzz/regressions/<target>/ (inputs that once crashed a fuzz target) and of
// tests/fuzz/corpus/<target>/ (its seeds) through the target's parse function, under the normal
// and the sanitizer builds: dtg::Error is accepted, any other exception fails the test and a memory
// error stops it under ASan.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "fuzz_targets.h"
#include "support/test_support.h"

namespace dtg::fuzz {

// gtest (and so CTest's test names) print a target as its name.
void PrintTo(const FuzzTarget& target, std::ostream* os) { *os << target.name; }

namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs every file below tests/fuzz/<kind>/<target>/; returns how many.
int ReplayAll(const std::string& kind, const FuzzTarget& target) {
  const fs::path dir = fs::path(DTG_SOURCE_DIR) / "tests/fuzz" / kind / target.name;
  int n = 0;
  if (!fs::is_directory(dir)) return n;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(RunFuzzInput(target, ReadBytes(e.path())));
    ++n;
  }
  return n;
}

class FuzzReplay : public ::testing::TestWithParam<FuzzTarget> {};

TEST_P(FuzzReplay, RegressionsAndSeedsParseOrFailWithDtgError) {
  ReplayAll("regressions", GetParam());
  EXPECT_GT(ReplayAll("corpus", GetParam()), 0) << "no seed corpus for " << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(FuzzTargets()),
                         [](const ::testing::TestParamInfo<FuzzTarget>& info) {
                           return std::string(info.param.name);
                         });

// The CMake list of fuzz executables and the table of fuzz_targets.cc name the same targets.
TEST(FuzzTargets, CMakeListMatchesTheTable) {
  std::string names;
  for (const FuzzTarget& t : FuzzTargets())
    names += (names.empty() ? "" : ",") + std::string(t.name);
  EXPECT_EQ(names, DTG_FUZZ_TARGET_NAMES);
}

}  // namespace
}  // namespace dtg::fuzz

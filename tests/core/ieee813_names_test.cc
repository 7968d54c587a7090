// Every parameter the certificate can list has an IEEE Std 813 term, and it is the one
// docs/report.md documents: the docs' table ("| `Kx` | unit | term |" rows) is read here and
// compared with the code's for every row of the parameter table, gyro and turn-on drift.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <string>

#include "dtg/parameters.h"

namespace dtg {
namespace {

std::map<std::string, std::string> DocumentedTerms() {
  std::ifstream in(std::string(DTG_SOURCE_DIR) + "/docs/report.md");
  const std::regex row(R"(^\| `(\w+)` \| [^|]+ \| (.+) \|$)");
  std::map<std::string, std::string> terms;
  bool in_section = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## IEEE Std 813 names";
    std::smatch m;
    if (in_section && std::regex_match(line, m, row)) terms[m[1]] = m[2];
  }
  return terms;
}

TEST(Ieee813Names, EveryParameterHasTheDocumentedTerm) {
  const std::map<std::string, std::string> documented = DocumentedTerms();
  std::size_t rows = 0;
  auto check = [&](const ParameterInfo& p) {
    ++rows;
    ASSERT_TRUE(documented.count(p.name)) << p.name << " missing from docs/report.md";
    EXPECT_FALSE(std::string(Ieee813Name(p.name)).empty()) << p.name;
    EXPECT_EQ(std::string(Ieee813Name(p.name)), documented.at(p.name)) << p.name;
  };
  for (const ParameterInfo& p : kGyroParameterTable) check(p);
  for (const ParameterInfo& p : kStartDriftTable) check(p);
  EXPECT_EQ(rows, documented.size()) << "the docs list a parameter the table does not have";
  EXPECT_EQ(Ieee813Name("nope"), "");
}

}  // namespace
}  // namespace dtg

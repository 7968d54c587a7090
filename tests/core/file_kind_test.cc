// dtg/file_kind.h: what a file is, by its content. Each shipped file's kind is the format its
// header line or key states (read here with a plain search of the file, not by the sniffer), or
// for the files without one, the columns and keys docs/formats.md gives them.
#include "dtg/file_kind.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "dtg/error.h"

namespace dtg {
namespace {

std::string Shipped(const std::string& relative) {
  std::ifstream in(std::string(DTG_SOURCE_DIR) + "/data/" + relative);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FileKind, EveryShippedFileIsItsFormat) {
  const std::pair<const char*, const char*> files[] = {
      {"plans/eight-position.yaml", "dtg-test-plan/1"},
      {"gyros/table2.yaml", "dtg-gyro/1"},
      {"specs/gvk6.yaml", "dtg-gyro-spec/1"},
      {"examples/kinematic-stand.yaml", "dtg-stand-kinematic/1"},
      {"examples/table3-passport.json", "dtg-stand-passport/1"},
      {"examples/table2-ideal.csv", "dtg-measurements/1"},
      {"studies/misalignment.yaml", "dtg-study/1"},
  };
  for (const auto& [file, tag] : files) {
    const std::string text = Shipped(file);
    ASSERT_FALSE(text.empty()) << file;
    // The file's own statement of its format, where it has one (the CSV: its first comment).
    if (std::string(file).find(".csv") == std::string::npos) {
      EXPECT_NE(text.find(std::string("format") + (text[0] == '{' ? "\": \"" : ": ") + tag),
                std::string::npos)
          << file;
    }
    EXPECT_EQ(SniffFileKind(text).tag, tag) << file;
  }
}

TEST(FileKind, FilesWithoutAFormatKeyByTheirColumnsOrKeys) {
  EXPECT_EQ(SniffFileKind("# raw\nstart,position,t_s,Jx_mA,Jy_mA\ns1,1A,0,1,2\n").tag, kSamplesTag);
  // Column order is free; unknown columns are ignored.
  EXPECT_EQ(SniffFileKind("Jy_mA,phi_deg,extra,theta_deg,position,Jx_mA,start\n").tag,
            kMeasurementsTag);
  EXPECT_EQ(SniffFileKind("name: Moscow\nlatitude_deg: 55.75\n").tag, kSiteTag);
  EXPECT_EQ(SniffFileKind("{\"latitude_deg\": 55.75}").tag, kSiteTag);
  EXPECT_EQ(SniffFileKind("id: G\nKx: 75\nwgx: 2\n").tag, kGyroDescriptionTag);
  EXPECT_EQ(SniffFileKind(std::string("SQLite format 3\0rest", 20)).tag, kSqliteTag);
  // An array of plan reports: its first element's.
  EXPECT_EQ(SniffFileKind("[{\"format\": \"dtg-plan-report/1\"}]").tag, "dtg-plan-report/1");
  // Nothing tells: empty, left to the reader's own words.
  EXPECT_EQ(SniffFileKind("").tag, "");
  EXPECT_EQ(SniffFileKind("a,b,c\n1,2,3\n").tag, "");
  EXPECT_EQ(SniffFileKind("just: a mapping\n").tag, "");
  EXPECT_EQ(SniffFileKind("{not json").tag, "");
  // A nested format key is not the document's.
  EXPECT_EQ(SniffFileKind("name: x\nstand:\n  format: dtg-stand-passport/1\n").tag, "");
}

TEST(FileKind, AForeignFormatIsQuotedAsAnExcerpt) {
  const std::string huge(100000, 'z');
  const FileKind k = SniffFileKind("format: " + huge + "\n");
  EXPECT_LE(k.noun.size(), kExcerptChars + 30);
  EXPECT_EQ(k.noun.rfind("a file of format 'zzz", 0), 0u) << k.noun.substr(0, 100);
}

TEST(FileKind, TheRefusalNamesTheKindAndWhatIsTaken) {
  try {
    RefuseOtherKind("passport.format", "s.yaml", "format: dtg-gyro-spec/1\n",
                    {"dtg-stand-passport/1", "dtg-stand-kinematic/1"});
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "passport.format");
    EXPECT_STREQ(
        e.what(),
        "s.yaml:1:9: this is a dtg-gyro-spec/1 file; the input takes dtg-stand-passport/1 or "
        "dtg-stand-kinematic/1 [passport.format]");
    // The front end spells the input as the option that named s.yaml.
    EXPECT_EQ(
        e.Render([](const FieldRef& r) {
          return r.field.empty() && r.value == "s.yaml" ? "--passport" : "?";
        }),
        "s.yaml:1:9: this is a dtg-gyro-spec/1 file; --passport takes dtg-stand-passport/1 or "
        "dtg-stand-kinematic/1");
  }
  // Its own kind, and a kind nothing tells, pass.
  EXPECT_NO_THROW(
      RefuseOtherKind("plan.format", "p.yaml", "format: dtg-test-plan/1\n", {"dtg-test-plan/1"}));
  EXPECT_NO_THROW(RefuseOtherKind("plan.format", "p.yaml", "name: x\n", {"dtg-test-plan/1"}));
}

}  // namespace
}  // namespace dtg

// dtg::Label (dtg/label.h): a shared, immutable name that reads as the std::string it holds, and
// the reader's and the merge's rows sharing one text per name (what keeps a large file's rows
// small: docs/benchmarks.md, "Memory of solve").
#include "dtg/label.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>

#include "dtg/measurement_merge.h"
#include "dtg/measurements.h"

namespace dtg {
namespace {

TEST(Label, ReadsAsItsText) {
  const Label a("s1"), b(std::string("s1")), c("s2"), empty;
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(a, "s1");
  EXPECT_EQ("s1", a);
  EXPECT_EQ(a, std::string("s1"));
  EXPECT_EQ(std::string("s1"), a);
  EXPECT_NE(a, "s10");
  EXPECT_LT(a, c);
  EXPECT_LT(a, std::string("s2"));
  EXPECT_LT(std::string("s0"), a);
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty, "");
  EXPECT_EQ(Label(""), empty);
  EXPECT_EQ(a.size(), 2u);
  EXPECT_STREQ(a.c_str(), "s1");
  const std::string& text = a;  // the implicit reading
  EXPECT_EQ(text, "s1");
  EXPECT_EQ("start " + a + "/" + c, "start s1/s2");
  EXPECT_EQ(a + '!', "s1!");
  std::ostringstream out;
  out << a;
  EXPECT_EQ(out.str(), "s1");
  EXPECT_EQ(std::hash<Label>()(a), std::hash<std::string_view>()("s1"));
}

TEST(Label, CopiesShareTheTextAndAssignmentsMakeANewOne) {
  Label a("gyro-7");
  const Label copy = a;
  EXPECT_TRUE(copy.SharesText(a));
  a += "b";  // a new text: the copy keeps the old one
  EXPECT_EQ(a, "gyro-7b");
  EXPECT_EQ(copy, "gyro-7");
  EXPECT_FALSE(copy.SharesText(a));
  Label moved = std::move(a);
  EXPECT_EQ(moved, "gyro-7b");
  a = "again";  // a moved-from label is assignable
  EXPECT_EQ(a, "again");
  EXPECT_FALSE(Label("x").SharesText(Label("x")));  // equal texts, made apart
  EXPECT_EQ(Label("x"), Label("x"));
}

TEST(Label, KeysOfStringAndLabelContainers) {
  std::map<std::string, int> by_string;
  by_string[Label("b")] = 2;
  by_string[Label("a")] = 1;
  EXPECT_EQ(by_string.at(Label("b")), 2);
  EXPECT_EQ(by_string.begin()->first, "a");
  std::set<Label> ordered = {Label("c"), Label("a"), Label("b")};
  EXPECT_EQ(*ordered.begin(), "a");
  std::unordered_map<Label, int> hashed;
  hashed[Label("s1")] = 1;
  EXPECT_EQ(hashed.count(Label("s1")), 1u);
  EXPECT_EQ(hashed.count(Label("s2")), 0u);
}

TEST(LabelPool, OneTextPerName) {
  LabelPool pool;
  const Label a = pool("s1"), b = pool(std::string("s1")), c = pool("s2");
  EXPECT_TRUE(a.SharesText(b));
  EXPECT_FALSE(a.SharesText(c));
  EXPECT_TRUE(pool(Label("s2")).SharesText(c));
}

constexpr const char* kCsv =
    "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA\n"
    "s1,1A,0,0,1,2\n"
    "s1,1B,0,90,1,2\n"
    "s2,1A,0,0,1,2\n"
    "s2,1B,0,90,1,2\n";

TEST(LabelPool, TheReadersRowsShareTheirNames) {
  const MeasurementSet set = ParseMeasurementsCsv(kCsv, "m.csv");
  ASSERT_EQ(set.rows.size(), 4u);
  EXPECT_TRUE(set.rows[0].start.SharesText(set.rows[1].start));
  EXPECT_TRUE(set.rows[0].position.SharesText(set.rows[2].position));
  EXPECT_FALSE(set.rows[0].start.SharesText(set.rows[2].start));
  // No gyro column: every row's gyro is the one default text.
  EXPECT_EQ(set.rows[3].gyro, "gyro");
  EXPECT_TRUE(set.rows[0].gyro.SharesText(set.rows[3].gyro));
  EXPECT_TRUE(set.rows[0].gyro.SharesText(MeasurementRow().gyro));
}

TEST(LabelPool, TheMergesRenamedStartsStayShared) {
  std::vector<NamedSet> sets;
  sets.push_back({"a", ParseMeasurementsCsv(kCsv, "a.csv")});
  sets.push_back({"b", ParseMeasurementsCsv(kCsv, "b.csv")});
  const MeasurementSet merged = MergeMeasurementSets(std::move(sets));
  ASSERT_EQ(merged.rows.size(), 8u);
  EXPECT_EQ(merged.rows[0].start, "a/s1");
  EXPECT_EQ(merged.rows[5].start, "b/s1");
  EXPECT_TRUE(merged.rows[0].start.SharesText(merged.rows[1].start));
  EXPECT_TRUE(merged.rows[4].gyro.SharesText(merged.rows[7].gyro));
  EXPECT_EQ(merged.rows[4].gyro, "b");
}

TEST(MeasurementRow, IsCompact) {
  // Names as Labels, the optional columns packed: what a large file costs per row (this is the
  // figure docs/benchmarks.md reasons with; it was 272 with std::strings and std::optionals).
  EXPECT_LE(sizeof(MeasurementRow), 128u);
}

}  // namespace
}  // namespace dtg

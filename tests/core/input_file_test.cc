// The readers' guards against files that are not what they claim (src/dtg/input_file.h,
// json_util.h, yaml_util.h): UTF-8 by RFC 3629's table, JSON keys equal after unescaping, and a
// YAML alias bomb that is small as text but huge when walked.
#include <gtest/gtest.h>

#include <string>

#include "dtg/error.h"
#include "dtg/input_file.h"
#include "dtg/json_util.h"
#include "dtg/plan.h"

namespace dtg {
namespace {

TEST(Utf8, ValidSequencesPassAndEachMalformedOneIsFoundAtItsFirstByte) {
  // U+00DC, U+20AC, U+1D11E (2, 3 and 4 bytes), from RFC 3629's examples of encodings.
  EXPECT_EQ(FirstInvalidUtf8("a\xC3\x9C\xE2\x82\xAC\xF0\x9D\x84\x9E"), std::string::npos);
  EXPECT_EQ(FirstInvalidUtf8("ab\xC0\x80"), 2u);        // overlong NUL
  EXPECT_EQ(FirstInvalidUtf8("ab\xE0\x80\x80"), 2u);    // overlong 3-byte
  EXPECT_EQ(FirstInvalidUtf8("a\xED\xA0\x80"), 1u);     // UTF-16 surrogate U+D800
  EXPECT_EQ(FirstInvalidUtf8("\xF4\x90\x80\x80"), 0u);  // beyond U+10FFFF
  EXPECT_EQ(FirstInvalidUtf8("abc\xE2\x82"), 3u);       // truncated at the end
  EXPECT_EQ(FirstInvalidUtf8("\x80"), 0u);              // a lone continuation byte
  EXPECT_EQ(FirstInvalidUtf8("x\xFF"), 1u);
}

std::string ErrorId(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    return e.id() + " " + e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(Json, KeysEqualAfterUnescapingAreDuplicatesAndOverflowHasAPlace) {
  EXPECT_NE(ErrorId([] {
              ParseJsonText("{\"a\": 1,\n \"\\u0061\": 2}", "x.json", "t");
            }).find("t.duplicate x.json:2:2:"),
            std::string::npos);
  // The same key in two different objects is not a duplicate, nor a key-like string value.
  EXPECT_NO_THROW(ParseJsonText(R"({"p": {"a": 1}, "q": {"a": "a"}, "r": ["a", "a"]})", "x", "t"));
  EXPECT_NE(ErrorId([] {
              ParseJsonText("{\"a\":\n  -1e400}", "x.json", "t");
            }).find("t.syntax x.json:2:"),
            std::string::npos);
  EXPECT_NE(ErrorId([] {
              ParseJsonText(std::string(70, '[') + std::string(70, ']'), "x", "t");
            }).find("t.depth"),
            std::string::npos);
}

TEST(Yaml, AnAliasBombIsRefusedByTheNodeBudget) {
  // Nine levels of ten aliases each: 100 bytes a line, 1e9 nodes when walked.
  std::string text = "format: dtg-test-plan/1\na0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p;
    for (int k = 1; k < 10; ++k) text += ", " + p;
    text += "]\n";
  }
  EXPECT_NE(ErrorId([&] { ParseTestPlanYaml(text, "bomb.yaml"); }).find("plan.too-complex"),
            std::string::npos);
  // A duplicate key deep inside: its own line and column, not the mapping's.
  EXPECT_NE(ErrorId([] {
              ParseTestPlanYaml("format: dtg-test-plan/1\nstarts:\n  - id: s1\n    id: s2\n",
                                "d.yaml");
            }).find("plan.duplicate d.yaml:4:5:"),
            std::string::npos);
}

}  // namespace
}  // namespace dtg

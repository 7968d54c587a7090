// A signatory's key added to a copy of the lab file (dtg/report/lab_key.h): one line inserted,
// everything else byte for byte, and refusals where one line cannot do it.
#include "dtg/report/lab_key.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "dtg/error.h"
#include "dtg/report/lab_file.h"

namespace dtg::report {
namespace {

// A valid Ed25519 public key text: 32 bytes, base64 (the bytes themselves do not matter here).
const std::string kKey = "ed25519:AAECAwQFBgcICQoLDA0ODxAREhMUFRYXGBkaGxwdHh8=";

const std::string kHead =
    "format: dtg-lab/1\n"
    "name: Lab\n"
    "address: Street 1\n"
    "procedure: {id: P-1, title: Calibration of DTGs}\n"
    "certificates: {prefix: L-}\n";
const std::string kChain =
    "current_chain:\n"
    "  - {instrument: shunt, calibration: cert 1, due: 2027-01-31}\n";

std::string IdOf(const std::string& text, const std::string& who) {
  try {
    LabTextWithKey(text, "lab.yaml", who, kKey);
  } catch (const Error& e) {
    return e.id();
  }
  return "accepted";
}

TEST(LabKey, OneLineAddedAtTheNamesColumnEverythingElseKept) {
  const std::string before = kHead +
                             "signatories:   # who signs\n"
                             "  - name: A. N. Example   # head\n"
                             "    role: Head\n"
                             "  -   name: B\n"
                             "      role: QM\n" +
                             kChain;
  const std::string after = LabTextWithKey(before, "lab.yaml", "B", kKey);
  // Written by hand: the line after B's name, at the column of `name`.
  const std::string expected = kHead +
                               "signatories:   # who signs\n"
                               "  - name: A. N. Example   # head\n"
                               "    role: Head\n"
                               "  -   name: B\n"
                               "      public_key: " +
                               kKey +
                               "\n"
                               "      role: QM\n" +
                               kChain;
  EXPECT_EQ(after, expected);
  const LabFile lab = ParseLabFile(after, "lab.yaml");
  EXPECT_EQ(lab.signatories[0].public_key, "");
  EXPECT_EQ(lab.signatories[1].public_key, kKey);
}

TEST(LabKey, QuotedNameAndCrlfLines) {
  const std::string before =
      kHead + "signatories:\r\n  - name: \"A, B\"\r\n    role: Head\r\n" + kChain;
  const std::string after = LabTextWithKey(before, "lab.yaml", "A, B", kKey);
  EXPECT_NE(after.find("  - name: \"A, B\"\r\n    public_key: " + kKey + "\r\n    role: Head\r\n"),
            std::string::npos)
      << after;
}

TEST(LabKey, TheShippedExampleTakesAKeyForEachSignatory) {
  std::ifstream in(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string once = LabTextWithKey(text.str(), "example-lab.yaml", "B. M. Sample", kKey);
  EXPECT_EQ(once.size(),
            text.str().size() + std::string("    public_key: \n").size() + kKey.size());
  const LabFile lab = ParseLabFile(once, "example-lab.yaml");
  EXPECT_EQ(lab.signatories[1].public_key, kKey);
  EXPECT_EQ(lab.signatories[0].public_key, "");
  // A second key for the same signatory is refused; the other signatory still takes one.
  EXPECT_EQ(IdOf(once, "B. M. Sample"), "lab.has-key");
  EXPECT_EQ(IdOf(once, "A. N. Example"), "accepted");
}

TEST(LabKey, Refusals) {
  const std::string block = kHead + "signatories:\n  - name: A\n    role: Head\n" + kChain;
  EXPECT_EQ(IdOf(block, "Z"), "request.signatory");
  EXPECT_EQ(IdOf(kHead + "signatories:\n  - {name: A, role: Head}\n" + kChain, "A"), "lab.style");
  EXPECT_EQ(IdOf(kHead + "signatories:\n  - name: |\n      A\n    role: Head\n" + kChain, "A"),
            "lab.style");
  EXPECT_EQ(IdOf(kHead + "signatories:\n  - name: A\n    role: Head\n    public_key: " + kKey +
                     "\n" + kChain,
                 "A"),
            "lab.has-key");
  EXPECT_EQ(IdOf("format: dtg-lab/1\nname: Lab\n", "A"), "lab.schema");  // the file's own error
}

}  // namespace
}  // namespace dtg::report

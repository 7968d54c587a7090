// The lab file reader (dtg-lab/1, docs/formats.md#lab-file-yaml): the shipped example reads as
// written, and every rule violation is refused with its id and file:line:column.
#include "dtg/report/lab_file.h"

#include <gtest/gtest.h>

#include "dtg/error.h"

namespace dtg::report {
namespace {

const std::string kMinimal =
    "format: dtg-lab/1\n"
    "name: Lab\n"
    "address: Street 1\n"
    "procedure: {id: P-1, title: Calibration of DTGs}\n"
    "certificates: {prefix: L-}\n"
    "signatories:\n"
    "  - {name: A, role: Head}\n"
    "current_chain:\n"
    "  - {instrument: shunt, calibration: cert 1, due: 2027-01-31}\n";

// The id and the message of what `text` is refused with.
std::pair<std::string, std::string> Refusal(const std::string& text) {
  try {
    ParseLabFile(text, "lab.yaml");
  } catch (const Error& e) {
    return {e.id(), e.what()};
  }
  return {"", "accepted"};
}

TEST(LabFile, TheShippedExampleReadsAsWritten) {
  const LabFile lab = ReadLabFile(std::string(DTG_SOURCE_DIR) + "/data/labs/example-lab.yaml");
  EXPECT_EQ(lab.name, "Example Gyro Calibration Laboratory");
  EXPECT_EQ(lab.address, "12 Example Street\n101000 Example City");  // a block keeps its lines
  EXPECT_EQ(lab.procedure_id, "EX-CP-DTG-01");
  EXPECT_EQ(lab.number_prefix, "EX-2026-");
  EXPECT_EQ(lab.number_digits, 4);
  ASSERT_EQ(lab.signatories.size(), 2u);
  EXPECT_EQ(lab.signatories[1].role, "Quality manager");
  ASSERT_EQ(lab.current_chain.size(), 2u);
  EXPECT_EQ(lab.current_chain[0].due, "2027-06-30");
  ASSERT_TRUE(lab.customer.has_value());
  EXPECT_FALSE(lab.site_survey.empty());
  EXPECT_FALSE(lab.text.empty());  // what the archive keeps
  ASSERT_TRUE(lab.decision_rule.has_value());
  EXPECT_EQ(lab.decision_rule->kind, DecisionRuleKind::kGuardedAcceptance);
  EXPECT_EQ(lab.decision_rule->guard_band_U, 1.0);
}

TEST(LabFile, MinimalFileHasItsDefaults) {
  const LabFile lab = ParseLabFile(kMinimal, "lab.yaml");
  EXPECT_EQ(lab.number_digits, 4);
  EXPECT_TRUE(lab.work_location.empty());
  EXPECT_TRUE(lab.accreditation.empty());
  EXPECT_FALSE(lab.customer.has_value());
}

TEST(LabFile, RefusedWithIdAndPlace) {
  EXPECT_EQ(Refusal("format: dtg-gyro-spec/1\n").first, "lab.format");
  // An unknown key, on line 2.
  auto r = Refusal("format: dtg-lab/1\nlab_name: x\n");
  EXPECT_EQ(r.first, "lab.schema");
  EXPECT_NE(r.second.find("lab.yaml:2:1"), std::string::npos) << r.second;
  EXPECT_NE(r.second.find("unknown key 'lab_name'"), std::string::npos) << r.second;
  // No signatory: the approval has nobody to name.
  std::string t = kMinimal;
  t.replace(t.find("signatories:\n  - {name: A, role: Head}\n"),
            std::string("signatories:\n  - {name: A, role: Head}\n").size(), "signatories: []\n");
  EXPECT_EQ(Refusal(t).first, "lab.schema");
  // A due date that is no calendar date, with its line (9).
  t = kMinimal;
  t.replace(t.find("2027-01-31"), 10, "2027-02-30");
  r = Refusal(t);
  EXPECT_EQ(r.first, "lab.schema");
  EXPECT_NE(r.second.find("lab.yaml:9:"), std::string::npos) << r.second;
  // A prefix with a blank, zero digits, a signatory twice, a key twice.
  t = kMinimal;
  t.replace(t.find("prefix: L-"), 10, "prefix: 'L 1'");
  EXPECT_EQ(Refusal(t).first, "lab.schema");
  t = kMinimal;
  t.replace(t.find("prefix: L-}"), 11, "prefix: L-, digits: 0}");
  EXPECT_EQ(Refusal(t).first, "lab.schema");
  t = kMinimal;
  t.replace(t.find("  - {name: A, role: Head}\n"), 0, "  - {name: A, role: Deputy}\n");
  r = Refusal(t);
  EXPECT_EQ(r.first, "lab.schema");
  EXPECT_NE(r.second.find("listed twice"), std::string::npos) << r.second;
  EXPECT_EQ(Refusal(kMinimal + "name: Other\n").first, "lab.duplicate");
  // A one-line field written over two lines.
  t = kMinimal;
  t.replace(t.find("name: Lab\n"), 10, "name: |\n  Lab\n  two\n");
  EXPECT_EQ(Refusal(t).first, "lab.schema");
  // The procedure is required.
  t = kMinimal;
  t.erase(t.find("procedure:"),
          std::string("procedure: {id: P-1, title: Calibration of DTGs}\n").size());
  r = Refusal(t);
  EXPECT_EQ(r.first, "lab.schema");
  EXPECT_NE(r.second.find("'procedure'"), std::string::npos) << r.second;
}

// current_chain may be left out (the archive's equipment register then holds the instruments:
// certificate_lab.h refuses a certificate with neither); given, it lists at least one.
TEST(LabFile, CurrentChainIsOptionalButNeverEmpty) {
  std::string t = kMinimal;
  const std::string chain =
      "current_chain:\n  - {instrument: shunt, calibration: cert 1, due: 2027-01-31}\n";
  t.erase(t.find(chain), chain.size());
  EXPECT_TRUE(ParseLabFile(t, "lab.yaml").current_chain.empty());
  const auto r = Refusal(t + "current_chain: []\n");
  EXPECT_EQ(r.first, "lab.schema");
  EXPECT_NE(r.second.find("current_chain"), std::string::npos) << r.second;
}

// equipment_policy: {past_due: warn|refuse}, warn when absent; anything else refused in place.
TEST(LabFile, EquipmentPolicy) {
  EXPECT_EQ(ParseLabFile(kMinimal, "lab.yaml").past_due, app::PastDuePolicy::kWarn);
  EXPECT_EQ(ParseLabFile(kMinimal + "equipment_policy: {past_due: refuse}\n", "lab.yaml").past_due,
            app::PastDuePolicy::kRefuse);
  EXPECT_EQ(ParseLabFile(kMinimal + "equipment_policy: {past_due: warn}\n", "lab.yaml").past_due,
            app::PastDuePolicy::kWarn);
  auto r = Refusal(kMinimal + "equipment_policy: {past_due: maybe}\n");
  EXPECT_EQ(r.first, "lab.schema");
  EXPECT_NE(r.second.find("lab.yaml:10:"), std::string::npos) << r.second;
  EXPECT_NE(r.second.find("equipment_policy.past_due 'maybe'"), std::string::npos) << r.second;
  r = Refusal(kMinimal + "equipment_policy: {overdue: refuse}\n");
  EXPECT_NE(r.second.find("unknown key 'overdue'"), std::string::npos) << r.second;
  r = Refusal(kMinimal + "equipment_policy: {}\n");
  EXPECT_NE(r.second.find("needs 'past_due'"), std::string::npos) << r.second;
  EXPECT_EQ(Refusal(kMinimal + "equipment_policy: refuse\n").first, "lab.schema");
}

TEST(LabFile, DecisionRuleAsStated) {
  EXPECT_FALSE(ParseLabFile(kMinimal, "lab.yaml").decision_rule.has_value());
  LabFile lab = ParseLabFile(kMinimal + "decision_rule: {rule: simple-acceptance}\n", "lab.yaml");
  ASSERT_TRUE(lab.decision_rule.has_value());
  EXPECT_EQ(lab.decision_rule->kind, DecisionRuleKind::kSimpleAcceptance);
  lab = ParseLabFile(
      kMinimal +
          "decision_rule: {rule: guarded-acceptance, guard_band_U: 0.5, non_binary: false}\n",
      "lab.yaml");
  ASSERT_TRUE(lab.decision_rule.has_value());
  EXPECT_EQ(lab.decision_rule->kind, DecisionRuleKind::kGuardedAcceptance);
  EXPECT_EQ(lab.decision_rule->guard_band_U, 0.5);
  EXPECT_FALSE(lab.decision_rule->non_binary);
  // The guarded rule's defaults: w = U, non-binary.
  lab = ParseLabFile(kMinimal + "decision_rule: {rule: guarded-acceptance}\n", "lab.yaml");
  EXPECT_EQ(lab.decision_rule->guard_band_U, 1.0);
  EXPECT_TRUE(lab.decision_rule->non_binary);
  // Refused: another rule, a guard band of 0 or above 3 U, a guard band with simple acceptance.
  auto r = Refusal(kMinimal + "decision_rule: {rule: shared-risk}\n");
  EXPECT_EQ(r.first, "lab.schema");
  EXPECT_NE(r.second.find("lab.yaml:10:"), std::string::npos) << r.second;
  r = Refusal(kMinimal + "decision_rule: {rule: guarded-acceptance, guard_band_U: 0}\n");
  EXPECT_NE(r.second.find("outside (0, 3]"), std::string::npos) << r.second;
  EXPECT_EQ(
      Refusal(kMinimal + "decision_rule: {rule: guarded-acceptance, guard_band_U: 3.5}\n").first,
      "lab.schema");
  EXPECT_EQ(Refusal(kMinimal + "decision_rule: {rule: simple-acceptance, guard_band_U: 1}\n").first,
            "lab.schema");
}

// A signatory's public key is Ed25519's: "ed25519:" and 32 bytes in base64 (44 characters).
TEST(LabFile, SignatoryPublicKey) {
  const std::string key = "ed25519:" + std::string(43, 'A') + "=";
  std::string t = kMinimal;
  t.replace(t.find("role: Head}"), 11, "role: Head, public_key: '" + key + "'}");
  const LabFile lab = ParseLabFile(t, "lab.yaml");
  EXPECT_EQ(lab.signatories[0].public_key, key);
  EXPECT_TRUE(ParseLabFile(kMinimal, "lab.yaml").signatories[0].public_key.empty());
  t = kMinimal;
  t.replace(t.find("role: Head}"), 11, "role: Head, public_key: 'ed25519:AAAA'}");
  const auto r = Refusal(t);
  EXPECT_EQ(r.first, "lab.schema");
  EXPECT_NE(r.second.find("lab.yaml:7:"), std::string::npos) << r.second;
}

TEST(LabFile, CalendarDates) {
  EXPECT_TRUE(IsCalendarDate("2024-02-29"));  // divisible by 4
  EXPECT_FALSE(IsCalendarDate("2023-02-29"));
  EXPECT_TRUE(IsCalendarDate("2000-02-29"));   // divisible by 400
  EXPECT_FALSE(IsCalendarDate("1900-02-29"));  // by 100, not 400
  EXPECT_FALSE(IsCalendarDate("2026-04-31"));
  EXPECT_FALSE(IsCalendarDate("2026-13-01"));
  EXPECT_FALSE(IsCalendarDate("2026-1-01"));
  EXPECT_FALSE(IsCalendarDate("2026/01/01"));
}

}  // namespace
}  // namespace dtg::report

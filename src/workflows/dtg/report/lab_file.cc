#include "dtg/report/lab_file.h"

#include <set>

#include "dtg/app/equipment.h"
#include "dtg/error.h"
#include "dtg/input_file.h"
#include "dtg/report/signature.h"
#include "dtg/yaml_util.h"

namespace dtg::report {

namespace {

constexpr InputKind kLabInput{"lab", "lab file", 1 * kMiB};
// A certificate's header line, a table cell: a one-line text is short; an address or a survey
// may run over a few lines.
constexpr std::size_t kMaxLineChars = 300;
constexpr std::size_t kMaxBlockChars = 2000;

[[noreturn]] void Schema(const std::string& at, const std::string& what) {
  ThrowBadInput("lab.schema", at + ": " + what);
}

// Every key of mapping `map` is one of `allowed` (listed in the message otherwise).
void CheckKeys(const YAML::Node& map, const std::vector<std::string>& allowed,
               const std::string& source, const std::string& what) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    bool known = false;
    for (const std::string& a : allowed) known = known || key == a;
    if (known) continue;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    Schema(YamlAt(source, kv.first),
           "unknown key '" + Excerpt(key) + "' in " + what + " (expected " + list + ")");
  }
}

// A text: a non-empty scalar, one line unless `block`, within its length.
std::string TextOf(const YAML::Node& n, const std::string& source, const std::string& what,
                   bool block = false) {
  if (!n.IsScalar()) Schema(YamlAt(source, n), what + " must be text");
  std::string t = n.as<std::string>();
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  if (t.find_first_not_of(" \t\n") == std::string::npos)
    Schema(YamlAt(source, n), what + " is empty");
  if (!block && t.find('\n') != std::string::npos)
    Schema(YamlAt(source, n), what + " must be one line");
  if (t.size() > (block ? kMaxBlockChars : kMaxLineChars))
    Schema(YamlAt(source, n), what + " is longer than " +
                                  std::to_string(block ? kMaxBlockChars : kMaxLineChars) +
                                  " characters");
  return t;
}

std::string Required(const YAML::Node& map, const std::string& key, const std::string& source,
                     const std::string& what, bool block = false) {
  if (!map[key]) Schema(YamlAt(source, map), what + " needs '" + key + "'");
  return TextOf(map[key], source, what + "." + key, block);
}

std::string Optional(const YAML::Node& map, const std::string& key, const std::string& source,
                     const std::string& what, bool block = false) {
  return map[key] ? TextOf(map[key], source, what + "." + key, block) : std::string();
}

YAML::Node MapOf(const YAML::Node& root, const std::string& key, const std::string& source) {
  const YAML::Node n = root[key];
  if (!n) Schema(source, "the lab file needs '" + key + "'");
  if (!n.IsMap()) Schema(YamlAt(source, n), "'" + key + "' must be a mapping");
  return n;
}

// A non-empty list of mappings.
YAML::Node ListOf(const YAML::Node& root, const std::string& key, const std::string& source,
                  const std::string& item) {
  const YAML::Node n = root[key];
  if (!n) Schema(source, "the lab file needs '" + key + "' (at least one " + item + ")");
  if (!n.IsSequence() || n.size() == 0)
    Schema(YamlAt(source, n), "'" + key + "' must be a list of at least one " + item);
  for (const auto& e : n)
    if (!e.IsMap()) Schema(YamlAt(source, e), "each entry of '" + key + "' must be a mapping");
  return n;
}

void ReadNumbering(const YAML::Node& root, const std::string& source, LabFile* lab) {
  const YAML::Node c = MapOf(root, "certificates", source);
  CheckKeys(c, {"prefix", "digits"}, source, "certificates");
  lab->number_prefix = Required(c, "prefix", source, "certificates");
  for (char ch : lab->number_prefix) {
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                    (ch >= '0' && ch <= '9') || ch == '.' || ch == '_' || ch == '/' || ch == '-';
    if (!ok)
      Schema(YamlAt(source, c["prefix"]),
             "certificates.prefix may hold letters, digits and . _ / - only");
  }
  if (lab->number_prefix.size() > 32)
    Schema(YamlAt(source, c["prefix"]), "certificates.prefix is longer than 32 characters");
  if (!c["digits"]) return;
  int digits = 0;
  try {
    digits = c["digits"].as<int>();
  } catch (const YAML::Exception&) {
    Schema(YamlAt(source, c["digits"]), "certificates.digits is not a whole number");
  }
  if (digits < 1 || digits > kMaxNumberDigits)
    Schema(YamlAt(source, c["digits"]),
           "certificates.digits must be in 1.." + std::to_string(kMaxNumberDigits));
  lab->number_digits = digits;
}

void ReadSignatories(const YAML::Node& root, const std::string& source, LabFile* lab) {
  std::set<std::string> names;
  for (const auto& e : ListOf(root, "signatories", source, "signatory {name, role}")) {
    CheckKeys(e, {"name", "role", "public_key"}, source, "a signatory");
    LabSignatory s{Required(e, "name", source, "signatory"),
                   Required(e, "role", source, "signatory"),
                   Optional(e, "public_key", source, "signatory")};
    if (!s.public_key.empty())
      ParsePublicKey(s.public_key, "lab.schema", YamlAt(source, e["public_key"]) + ": public_key");
    if (!names.insert(s.name).second)
      Schema(YamlAt(source, e["name"]), "signatory '" + Excerpt(s.name) + "' is listed twice");
    lab->signatories.push_back(s);
  }
}

// Optional: a lab whose archive's equipment register holds the instruments may leave it out
// (certificate_lab.h, RequireChain, refuses a certificate with neither).
void ReadChain(const YAML::Node& root, const std::string& source, LabFile* lab) {
  if (!root["current_chain"]) return;
  for (const auto& e :
       ListOf(root, "current_chain", source, "instrument {instrument, calibration, due}")) {
    CheckKeys(e, {"instrument", "calibration", "due"}, source, "a current_chain entry");
    LabInstrument i{Required(e, "instrument", source, "current_chain"),
                    Required(e, "calibration", source, "current_chain"),
                    Required(e, "due", source, "current_chain")};
    if (!IsCalendarDate(i.due))
      Schema(YamlAt(source, e["due"]),
             "current_chain.due '" + Excerpt(i.due) + "' is not a date YYYY-MM-DD");
    lab->current_chain.push_back(i);
  }
}

// decision_rule: {rule, guard_band_U, non_binary} (decision_rule.h).
DecisionRule ReadDecisionRule(const YAML::Node& root, const std::string& source) {
  const YAML::Node d = MapOf(root, "decision_rule", source);
  CheckKeys(d, {"rule", "guard_band_U", "non_binary"}, source, "decision_rule");
  const std::string rule = Required(d, "rule", source, "decision_rule");
  DecisionRule out;
  if (rule == "simple-acceptance") {
    out.kind = DecisionRuleKind::kSimpleAcceptance;
    for (const char* key : {"guard_band_U", "non_binary"})
      if (d[key])
        Schema(YamlAt(source, d[key]),
               std::string("decision_rule.") + key + " applies to guarded-acceptance only");
    return out;
  }
  if (rule != "guarded-acceptance")
    Schema(YamlAt(source, d["rule"]), "decision_rule.rule '" + Excerpt(rule) +
                                          "' is not simple-acceptance or guarded-acceptance");
  if (d["guard_band_U"]) {
    double r = 0.0;
    try {
      r = d["guard_band_U"].as<double>();
    } catch (const YAML::Exception&) {
      Schema(YamlAt(source, d["guard_band_U"]), "decision_rule.guard_band_U is not a number");
    }
    if (!kGuardBandRange_U.Contains(r))
      Schema(YamlAt(source, d["guard_band_U"]), "decision_rule.guard_band_U=" + ValueText(r) +
                                                    " is outside " + kGuardBandRange_U.Text() +
                                                    " (a multiple of U)");
    out.guard_band_U = r;
  }
  if (d["non_binary"]) {
    try {
      out.non_binary = d["non_binary"].as<bool>();
    } catch (const YAML::Exception&) {
      Schema(YamlAt(source, d["non_binary"]), "decision_rule.non_binary is not true or false");
    }
  }
  return out;
}

}  // namespace

bool IsCalendarDate(const std::string& t) { return app::IsIsoDate(t); }

LabFile ReadLabFile(const std::string& path) {
  return ParseLabFile(ReadInputFile(path, kLabInput), path);
}

LabFile ParseLabFile(const std::string& text, const std::string& source) {
  const YAML::Node root = LoadConfigYaml(text, source, "lab");
  LabFile lab;
  lab.source = source;
  lab.text = text;
  try {
    if (!root.IsMap() || !root["format"] || !root["format"].IsScalar() ||
        root["format"].as<std::string>() != "dtg-lab/1")
      ThrowBadInput("lab.format", source + ": not a lab file (expected 'format: dtg-lab/1')");
    CheckKeys(root,
              {"format", "name", "address", "accreditation", "country", "work_location",
               "site_survey", "procedure", "certificates", "signatories", "current_chain",
               "customer", "decision_rule", "equipment_policy"},
              source, "the lab file");
    lab.name = Required(root, "name", source, "the lab file");
    lab.address = Required(root, "address", source, "the lab file", true);
    lab.accreditation = Optional(root, "accreditation", source, "the lab file");
    lab.country = Optional(root, "country", source, "the lab file");
    if (!lab.country.empty() &&
        (lab.country.size() != 2 || lab.country[0] < 'A' || lab.country[0] > 'Z' ||
         lab.country[1] < 'A' || lab.country[1] > 'Z'))
      Schema(YamlAt(source, root["country"]),
             "country '" + Excerpt(lab.country) +
                 "' is not an ISO 3166-1 alpha-2 code (two capital letters)");
    lab.work_location = Optional(root, "work_location", source, "the lab file", true);
    lab.site_survey = Optional(root, "site_survey", source, "the lab file", true);
    const YAML::Node procedure = MapOf(root, "procedure", source);
    CheckKeys(procedure, {"id", "title"}, source, "procedure");
    lab.procedure_id = Required(procedure, "id", source, "procedure");
    lab.procedure_title = Required(procedure, "title", source, "procedure");
    ReadNumbering(root, source, &lab);
    ReadSignatories(root, source, &lab);
    ReadChain(root, source, &lab);
    if (root["customer"]) {
      const YAML::Node c = MapOf(root, "customer", source);
      CheckKeys(c, {"name", "address"}, source, "customer");
      lab.customer = LabCustomer{Required(c, "name", source, "customer"),
                                 Optional(c, "address", source, "customer", true)};
    }
    if (root["decision_rule"]) lab.decision_rule = ReadDecisionRule(root, source);
    lab.past_due = app::ReadEquipmentPolicy(root, source);
  } catch (const YAML::Exception& e) {
    ThrowBadInput("lab.schema", Where(source, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
  return lab;
}

}  // namespace dtg::report

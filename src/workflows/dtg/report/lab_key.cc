#include "dtg/report/lab_key.h"

#include <cstddef>

#include "dtg/error.h"
#include "dtg/report/lab_file.h"
#include "dtg/yaml_util.h"

namespace dtg::report {

namespace {

[[noreturn]] void Style(const std::string& at, const std::string& name, const std::string& key) {
  ThrowBadInput("lab.style",
                at + ": signatory '" + name +
                    "' is written in flow style or over several lines, where one added line "
                    "cannot carry the key: add 'public_key: " +
                    key + "' to that entry by hand");
}

// The offset of the start of line `line` (0-based) in `text`, or npos past the end.
std::size_t LineStart(const std::string& text, int line) {
  std::size_t at = 0;
  for (int i = 0; i < line; ++i) {
    at = text.find('\n', at);
    if (at == std::string::npos) return at;
    ++at;
  }
  return at;
}

}  // namespace

std::string LabTextWithKey(const std::string& text, const std::string& source,
                           const std::string& signatory, const std::string& public_key) {
  const LabFile lab = ParseLabFile(text, source);  // the lab file's own errors first
  std::string names;
  const LabSignatory* listed = nullptr;
  for (const LabSignatory& s : lab.signatories) {
    names += (names.empty() ? "" : ", ") + s.name;
    if (s.name == signatory) listed = &s;
  }
  if (listed == nullptr)
    ThrowBadField("request.signatory",
                  source + " lists no signatory '" + signatory + "' (it lists " + names + ")",
                  {"signatory", signatory, names, "", {}});
  if (!listed->public_key.empty())
    ThrowBadInput("lab.has-key", source + ": signatory '" + signatory +
                                     "' has a public_key already; a key is not replaced in "
                                     "place (certificates it signed are verified with it)");

  const YAML::Node root = LoadConfigYaml(text, source, "lab");
  for (const auto& entry : root["signatories"]) {
    YAML::Node name_key, name_value;
    for (const auto& kv : entry)
      if (kv.first.as<std::string>() == "name") {
        name_key = kv.first;
        name_value = kv.second;
      }
    if (name_value.as<std::string>() != signatory) continue;
    const YAML::Mark key_at = name_key.Mark();
    // Block style only, the name's value on the key's own line and no further entry there: the
    // key's line is then the entry's first or a later one, and a line after it at the key's
    // column belongs to the same mapping.
    const bool flow = entry.Style() == YAML::EmitterStyle::Flow;
    const std::size_t start = LineStart(text, key_at.line);
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end == std::string::npos ? end : end - start);
    // The value written on the key's line, whole: a plain name starts there as it reads, a quoted
    // one with its quote; a block scalar (| or >) or a plain name folded over lines does not.
    const std::size_t value_col = static_cast<std::size_t>(name_value.Mark().column);
    const std::string written = value_col < line.size() ? line.substr(value_col) : "";
    const bool one_line = name_value.Mark().line == key_at.line &&
                          (written.rfind(signatory, 0) == 0 || written.rfind('"', 0) == 0 ||
                           written.rfind('\'', 0) == 0);
    if (flow || !one_line) Style(YamlAt(source, name_key), signatory, public_key);
    const bool crlf = !line.empty() && line.back() == '\r';
    const std::string added = std::string(static_cast<std::size_t>(key_at.column), ' ') +
                              "public_key: " + public_key + (crlf ? "\r\n" : "\n");
    std::string out = text;
    if (end == std::string::npos)
      out += (crlf ? "\r\n" : "\n") + added;
    else
      out.insert(end + 1, added);
    // Read back: the file must still be a lab file and list the key for this signatory (a name
    // line whose next line belongs elsewhere, e.g. a trailing comment block, would show here).
    try {
      const LabFile check = ParseLabFile(out, source);
      for (const LabSignatory& s : check.signatories)
        if (s.name == signatory && s.public_key == public_key) return out;
    } catch (const Error&) {
      // the added line broke the file: the entry is laid out in a way this cannot edit
    }
    Style(YamlAt(source, name_key), signatory, public_key);
  }
  Style(source, signatory, public_key);  // not reached: the signatory was listed
}

}  // namespace dtg::report

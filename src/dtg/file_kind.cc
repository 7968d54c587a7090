#include "dtg/file_kind.h"

#include <algorithm>
#include <set>

#include "dtg/error.h"

namespace dtg {

namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

std::string_view Unquote(std::string_view s) {
  s = Trim(s);
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    s = s.substr(1, s.size() - 2);
  return s;
}

FileKind Known(const std::string& tag) {
  if (tag == kSamplesTag)
    return {tag, "a raw-samples CSV file (start, position, t_s, Jx_mA, Jy_mA)"};
  if (tag == kSiteTag) return {tag, "a site file"};
  if (tag == kSqliteTag) return {tag, "an SQLite database (a session archive?)"};
  if (tag == kGyroDescriptionTag) return {tag, "a gyro description (dtg-gyro/1)"};
  if (tag.rfind("dtg-", 0) == 0 && tag.size() <= 40 &&
      std::all_of(tag.begin(), tag.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '/';
      }))
    return {tag, "a " + tag + " file"};
  const std::string quoted = Excerpt(tag);
  return {quoted, "a file of format '" + quoted + "'"};
}

// The next line of `text` from `at` (without its newline); `at` moves past it.
std::string_view NextLine(std::string_view text, std::size_t* at) {
  const std::size_t end = std::min(text.find('\n', *at), text.size());
  const std::string_view line = text.substr(*at, end - *at);
  *at = end + 1;
  return line;
}

FileKind At(FileKind kind, int line, int column) {
  kind.line = line;
  kind.column = column;
  return kind;
}

// A CSV by its header row (the first line that is neither blank nor a comment).
FileKind CsvKind(std::string_view header, int line) {
  std::set<std::string, std::less<>> columns;
  std::size_t at = 0;
  while (at <= header.size()) {
    const std::size_t comma = std::min(header.find(',', at), header.size());
    columns.insert(std::string(Unquote(header.substr(at, comma - at))));
    at = comma + 1;
  }
  auto has = [&](std::initializer_list<const char*> names) {
    return std::all_of(names.begin(), names.end(), [&](const char* n) { return columns.count(n); });
  };
  if (has({"start", "position", "t_s", "Jx_mA", "Jy_mA"})) return At(Known(kSamplesTag), line, 1);
  if (has({"position", "theta_deg", "phi_deg", "Jx_mA", "Jy_mA"}))
    return At(Known(kMeasurementsTag), line, 1);
  return {};
}

// YAML: the top-level keys (lines that start with a key); `format` wins, then the keys. `first`:
// the line number of the text's first line.
FileKind YamlKind(std::string_view text, int first) {
  bool latitude = false, scale = false, drift = false;
  std::size_t at = 0;
  for (int number = first; at < text.size(); ++number) {
    const std::string_view line = NextLine(text, &at);
    if (line.empty() || IsSpace(line[0]) || line[0] == '#' || line[0] == '-') continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string_view key = Unquote(line.substr(0, colon));
    if (key == "format") {
      std::string_view value = line.substr(colon + 1);
      const std::size_t comment = value.find(" #");
      if (comment != std::string_view::npos) value = value.substr(0, comment);
      const std::size_t leading = value.find_first_not_of(" \t");
      value = Unquote(value);
      // Columns from 1: the value begins `leading` bytes after the colon.
      if (!value.empty())
        return At(Known(std::string(value)), number, static_cast<int>(colon + 2 + leading));
    }
    latitude = latitude || key == "latitude_deg";
    scale = scale || key == "Kx";
    drift = drift || key == "wgx";
  }
  if (scale && drift) return Known(kGyroDescriptionTag);
  if (latitude) return Known(kSiteTag);
  return {};
}

}  // namespace

FileKind JsonFileKind(const nlohmann::json& j) {
  const nlohmann::json* doc = &j;
  if (doc->is_array() && !doc->empty()) doc = &doc->front();
  if (!doc->is_object()) return {};
  const auto format = doc->find("format");
  if (format != doc->end() && format->is_string()) return Known(format->get<std::string>());
  if (doc->contains("Kx") && doc->contains("wgx")) return Known(kGyroDescriptionTag);
  if (doc->contains("latitude_deg")) return Known(kSiteTag);
  return {};
}

FileKind SniffFileKind(std::string_view text) {
  static constexpr std::string_view kSqlite("SQLite format 3\0", 16);
  if (text.substr(0, kSqlite.size()) == kSqlite) return Known(kSqliteTag);
  std::size_t at = 0;
  for (int number = 1; at < text.size(); ++number) {
    const std::size_t begin = at;
    const std::string_view line = Trim(NextLine(text, &at));
    if (line.empty() || line[0] == '#') {
      if (line.find(kMeasurementsTag) != std::string_view::npos)
        return At(Known(kMeasurementsTag), number, 1);
      continue;
    }
    if (line[0] == '{' || line[0] == '[') {
      // A JSON document (YAML's flow style reads alike: both have the "format" key).
      const nlohmann::json j = nlohmann::json::parse(text.substr(begin), nullptr, false);
      if (!j.is_discarded()) return JsonFileKind(j);
    }
    // A header row has commas and no key; a YAML document has "key:" lines.
    const std::size_t colon = line.find(':'), comma = line.find(',');
    if (comma != std::string_view::npos && (colon == std::string_view::npos || comma < colon))
      return CsvKind(line, number);
    return YamlKind(text.substr(begin), number);
  }
  return {};
}

std::string KindList(const std::vector<std::string>& tags) {
  std::string list;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const std::string noun = tags[i].rfind("dtg-", 0) == 0 ? tags[i] : Known(tags[i]).noun;
    list += (i == 0 ? "" : i + 1 == tags.size() ? " or " : ", ") + noun;
  }
  return list;
}

std::string WrongKindMessage(const std::string& path, const FileKind& kind,
                             const std::vector<std::string>& accepted) {
  return Where(path, kind.line, kind.column) + ": this is " + kind.noun + "; " + InputField(path) +
         " takes " + KindList(accepted);
}

void RefuseOtherKind(const std::string& id, const std::string& path, const FileKind& kind,
                     const std::vector<std::string>& accepted) {
  if (kind.tag.empty() || std::find(accepted.begin(), accepted.end(), kind.tag) != accepted.end())
    return;
  ThrowBadInput(id, WrongKindMessage(path, kind, accepted));
}

}  // namespace dtg

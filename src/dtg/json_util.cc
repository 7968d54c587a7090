#include "dtg/json_util.h"

#include <cmath>
#include <set>
#include <vector>

#include "dtg/error.h"
#include "dtg/file_kind.h"

namespace dtg {

namespace {

constexpr int kMaxJsonDepth = 64;  // a passport is 3 deep; deeper is not a document of ours

// The DOM parser, but a parse error (syntax, or a number that overflows a double, which
// nlohmann reports as out_of_range 406 without a place) keeps its byte offset instead of
// throwing, so that the message can give the line and column.
class PlacedDomParser : public nlohmann::detail::json_sax_dom_parser<nlohmann::json> {
 public:
  explicit PlacedDomParser(nlohmann::json& root)
      : nlohmann::detail::json_sax_dom_parser<nlohmann::json>(root, false) {}
  bool parse_error(std::size_t position, const std::string& /*last_token*/,
                   const nlohmann::json::exception& ex) {
    failed = true;
    byte = position;
    what = ex.what();
    return false;
  }
  bool failed = false;
  std::size_t byte = 0;
  std::string what;
};

// The end of the JSON string starting at text[i] == '"' (one past its closing quote).
std::size_t StringEnd(const std::string& text, std::size_t i) {
  for (++i; i < text.size(); ++i) {
    if (text[i] == '\\') {
      ++i;
    } else if (text[i] == '"') {
      return i + 1;
    }
  }
  return text.size();
}

// nlohmann keeps the last of two equal keys silently; a hand-edited file with one key twice is
// a mistake. Scans the (already valid) text for keys, so the message has the second one's place.
void RefuseDuplicateKeys(const std::string& text, const std::string& source,
                         const std::string& id_prefix) {
  std::vector<std::set<std::string>> objects;  // keys seen, per open object
  std::vector<bool> is_object;                 // per open container
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '{' || c == '[') {
      is_object.push_back(c == '{');
      if (c == '{') objects.emplace_back();
      if (static_cast<int>(is_object.size()) > kMaxJsonDepth)
        ThrowBadInput(id_prefix + ".depth", WhereInText(source, text, i) +
                                                ": JSON nested deeper than " +
                                                std::to_string(kMaxJsonDepth) + " levels");
      ++i;
    } else if (c == '}' || c == ']') {
      if (!is_object.empty()) {
        if (is_object.back()) objects.pop_back();
        is_object.pop_back();
      }
      ++i;
    } else if (c == '"') {
      const std::size_t end = StringEnd(text, i);
      std::size_t after = end;
      while (after < text.size() && (text[after] == ' ' || text[after] == '\t' ||
                                     text[after] == '\n' || text[after] == '\r'))
        ++after;
      if (after < text.size() && text[after] == ':' && !objects.empty()) {
        std::string raw = text.substr(i, end - i);
        // Escaped spellings of one key ("a" and "\u0061") are one key.
        const std::string key = raw.find('\\') == std::string::npos
                                    ? raw.substr(1, raw.size() - 2)
                                    : nlohmann::json::parse(raw).get<std::string>();
        if (!objects.back().insert(key).second)
          ThrowBadInput(id_prefix + ".duplicate", WhereInText(source, text, i) + ": key " + raw +
                                                      " given twice in one object");
      }
      i = end;
    } else {
      ++i;
    }
  }
}

}  // namespace

nlohmann::json ParseJsonText(const std::string& text, const std::string& source,
                             const std::string& id_prefix) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    ThrowBadInput(id_prefix + ".empty", source + ": empty file");
  // nlohmann's lexer reads a NUL as the end of the input and would accept what precedes it;
  // files stop at a NUL when read (input_file.h), text from elsewhere (the archive) is checked
  // here.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    ThrowBadInput(id_prefix + ".binary",
                  WhereInText(source, text, nul) + ": a NUL byte: not a JSON text");
  nlohmann::json root;
  PlacedDomParser dom(root);
  nlohmann::json::sax_parse(text, &dom);
  if (dom.failed) {
    // The offset is 1-based and points just past the offending character.
    const std::size_t at = dom.byte == 0 ? 0 : dom.byte - 1;
    std::string what = dom.what;
    for (const char* start : {"parse error", "number overflow"}) {
      const auto p = what.find(start);
      if (p != std::string::npos) {
        what = what.substr(p);
        break;
      }
    }
    ThrowBadInput(id_prefix + ".syntax", WhereInText(source, text, at) + ": invalid JSON: " + what);
  }
  RefuseDuplicateKeys(text, source, id_prefix);
  return root;
}

nlohmann::json ReadJsonFile(const std::string& path, const InputKind& kind) {
  return ParseJsonText(ReadInputFile(path, kind), path, kind.id_prefix);
}

nlohmann::json ReadJsonFile(const std::string& path, const std::string& id_prefix) {
  return ReadJsonFile(path, InputKind{id_prefix.c_str(), "JSON file", 4 * kMiB});
}

nlohmann::json ReadJsonFileOfKind(const std::string& path, const InputKind& kind,
                                  const std::vector<std::string>& accepted) {
  const std::string text = ReadInputFile(path, kind);
  RefuseOtherKind(std::string(kind.id_prefix) + ".format", path, text, accepted);
  return ParseJsonText(text, path, kind.id_prefix);
}

nlohmann::json ReadJsonFileOfKind(const std::string& path, const std::string& id_prefix,
                                  const std::vector<std::string>& accepted) {
  return ReadJsonFileOfKind(path, InputKind{id_prefix.c_str(), "JSON file", 4 * kMiB}, accepted);
}

double JsonNumber(const nlohmann::json& obj, const std::string& key, const std::string& where,
                  const std::string& id) {
  if (!obj.contains(key)) ThrowBadInput(id, where + ": '" + key + "' is required");
  const nlohmann::json& v = obj.at(key);
  if (!v.is_number()) ThrowBadInput(id, where + "/" + key + ": expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) ThrowBadInput(id, where + "/" + key + ": not finite");
  return d;
}

}  // namespace dtg

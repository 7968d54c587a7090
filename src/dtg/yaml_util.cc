#include "dtg/yaml_util.h"

#include <map>
#include <vector>

#include "dtg/error.h"
#include "dtg/input_file.h"

namespace dtg {

namespace {

// Counts, without parsing, what yaml-cpp would build: flow nesting and the separators of nodes
// (content lines, flow commas and openers, mapping colons). Quoted scalars and comments are
// skipped; a quote counts only where a scalar can start, so "it's" in a plain scalar is not one.
void PreScan(const std::string& text, const std::string& source, const std::string& id_prefix) {
  int depth = 0;
  long nodes = 0;
  bool line_has_content = false;
  char prev = '\n';  // previous significant character
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      nodes += line_has_content;
      line_has_content = false;
      prev = '\n';
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    line_has_content = true;
    const bool token_start = prev == '\n' || prev == ':' || prev == '-' || prev == '[' ||
                             prev == '{' || prev == ',' || prev == '?';
    if ((c == '"' || c == '\'') && token_start) {
      // Skip to the closing quote ('' escapes a single quote, \ escapes in double quotes).
      for (++i; i < text.size(); ++i) {
        if (c == '"' && text[i] == '\\') {
          ++i;
        } else if (text[i] == c) {
          if (c == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
            ++i;
            continue;
          }
          break;
        } else if (text[i] == '\n') {
          nodes += 1;
        }
      }
      prev = 'x';
      continue;
    }
    if (c == '[' || c == '{') {
      ++nodes;
      if (++depth > kMaxYamlFlowDepth)
        ThrowBadInput(id_prefix + ".too-complex",
                      WhereInText(source, text, i) + ": flow collections ([...], {...}) nested " +
                          "deeper than " + std::to_string(kMaxYamlFlowDepth) +
                          " levels: not a hand-written file of this kind");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ',' && depth > 0) {
      ++nodes;
    } else if (c == ':' && (i + 1 == text.size() || text[i + 1] == ' ' || text[i + 1] == '\n' ||
                            text[i + 1] == '\r' || text[i + 1] == '\t')) {
      ++nodes;  // a key and its value: one more node than the separators count
    }
    if (nodes > kMaxYamlNodes)
      ThrowBadInput(id_prefix + ".too-complex",
                    WhereInText(source, text, i) + ": more than " + std::to_string(kMaxYamlNodes) +
                        " YAML nodes: not a hand-written file of this kind");
    prev = c;
  }
}

// Refuses a key given twice in one mapping (yaml-cpp keeps both and `map[key]` returns the
// first). Visits every node once per path, so an alias is expanded: the budget bounds that too.
void CheckTree(const YAML::Node& root, const std::string& source, const std::string& id_prefix) {
  std::vector<YAML::Node> todo = {root};
  long visited = 0;
  while (!todo.empty()) {
    const YAML::Node n = todo.back();
    todo.pop_back();
    if (++visited > 2 * kMaxYamlNodes)
      ThrowBadInput(id_prefix + ".too-complex", YamlAt(source, n) + ": more than " +
                                                    std::to_string(2 * kMaxYamlNodes) +
                                                    " YAML nodes after expanding aliases");
    if (n.IsMap()) {
      std::map<std::string, int> seen;  // key -> line of its first occurrence
      for (const auto& kv : n) {
        if (kv.first.IsScalar()) {
          const auto [it, inserted] = seen.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
          if (!inserted)
            ThrowBadInput(id_prefix + ".duplicate",
                          YamlAt(source, kv.first) + ": key '" + Excerpt(kv.first.Scalar()) +
                              "' given twice in one mapping (first on line " +
                              std::to_string(it->second) + ")");
        }
        todo.push_back(kv.first);
        todo.push_back(kv.second);
      }
    } else if (n.IsSequence()) {
      for (const YAML::Node& e : n) todo.push_back(e);
    }
  }
}

}  // namespace

std::string YamlAt(const std::string& source, const YAML::Node& n) {
  return Where(source, n.Mark().line + 1, n.Mark().column + 1);
}

YAML::Node LoadConfigYaml(const std::string& text, const std::string& source,
                          const std::string& id_prefix) {
  PreScan(text, source, id_prefix);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ThrowBadInput(id_prefix + ".syntax",
                  Where(source, e.mark.line + 1, e.mark.column + 1) + ": " + e.msg);
  }
  CheckTree(root, source, id_prefix);
  return root;
}

}  // namespace dtg

// Loading hand-written YAML (plans, gyro descriptions, sites, studies) so that a file such a
// reader never needs is refused before yaml-cpp builds a huge tree of it: a 2 MB flow mapping
// costs yaml-cpp seconds and gigabytes, an alias bomb more (docs/formats.md, "Limits").
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace dtg {

// Parses `text` (already read by ReadInputFile). Throws dtg::Error (bad input) with
// file:line:column and ids `<prefix>.syntax` (yaml-cpp's errors), `<prefix>.too-complex` (flow
// collections nested deeper than kMaxYamlFlowDepth, more than kMaxYamlNodes nodes, alias
// expansion beyond that budget) and `<prefix>.duplicate` (a key given twice in one mapping, at
// the second one).
YAML::Node LoadConfigYaml(const std::string& text, const std::string& source,
                          const std::string& id_prefix);

constexpr int kMaxYamlFlowDepth = 4;    // a plan's deepest is `positions: [{...}]`
constexpr long kMaxYamlNodes = 20'000;  // ~3 000 positions of a plan in flow style

// "file:line:column" of a node, for messages.
std::string YamlAt(const std::string& source, const YAML::Node& n);

}  // namespace dtg

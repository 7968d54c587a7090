// Reading JSON documents with messages that name the file, line and column (parse errors) or the
// JSON path of the offending value (schema errors).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace dtg {

// Parses `path`; on a syntax error throws dtg::Error (bad input) with file:line:column.
nlohmann::json ReadJsonFile(const std::string& path, const std::string& id_prefix);
// The same for a document's text; `source` names it in messages.
nlohmann::json ParseJsonText(const std::string& text, const std::string& source,
                             const std::string& id_prefix);

// The number at `j[key]`, which must exist (unless `fallback` given) and be finite.
double JsonNumber(const nlohmann::json& obj, const std::string& key, const std::string& where,
                  const std::string& id);

}  // namespace dtg

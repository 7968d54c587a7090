// Reading JSON documents with messages that name the file, line and column (parse errors, numbers
// that overflow a double, duplicated keys) or the JSON path of the offending value (schema
// errors).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dtg/input_file.h"

namespace dtg {

// Reads `path` through ReadInputFile (size limit, NUL, UTF-8) and parses it. Throws dtg::Error
// (bad input) with file:line:column: `<prefix>.syntax` on a syntax error or a number beyond the
// range of a double (1e400), `<prefix>.duplicate` on a key given twice in one object,
// `<prefix>.depth` on nesting deeper than 64.
nlohmann::json ReadJsonFile(const std::string& path, const InputKind& kind);
// The same with a limit of 4 MiB, for documents without their own InputKind.
nlohmann::json ReadJsonFile(const std::string& path, const std::string& id_prefix);
// The same for a document of one of the `accepted` kinds (dtg/file_kind.h: "dtg-allan/1"): a file
// of another kind, JSON or not (a YAML specification given for a passport), is refused as what it
// is (`<prefix>.format`) before it is parsed.
nlohmann::json ReadJsonFileOfKind(const std::string& path, const InputKind& kind,
                                  const std::vector<std::string>& accepted);
nlohmann::json ReadJsonFileOfKind(const std::string& path, const std::string& id_prefix,
                                  const std::vector<std::string>& accepted);
// The same for a document's text; `source` names it in messages.
nlohmann::json ParseJsonText(const std::string& text, const std::string& source,
                             const std::string& id_prefix);

// The number at `j[key]`, which must exist and be finite.
double JsonNumber(const nlohmann::json& obj, const std::string& key, const std::string& where,
                  const std::string& id);

}  // namespace dtg

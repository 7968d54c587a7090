#include "dtg/json_util.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "dtg/error.h"

namespace dtg {

nlohmann::json ReadJsonFile(const std::string& path, const std::string& id_prefix) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowBadInput(id_prefix + ".open", path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseJsonText(ss.str(), path, id_prefix);
}

nlohmann::json ParseJsonText(const std::string& text, const std::string& path,
                             const std::string& id_prefix) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    ThrowBadInput(id_prefix + ".empty", path + ": empty file");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based and points just past the offending character.
    const size_t at = e.byte == 0 ? 0 : std::min<size_t>(e.byte - 1, text.size());
    int line = 1, col = 1;
    for (size_t k = 0; k < at; ++k) {
      if (text[k] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    const auto p = what.find("parse error");
    if (p != std::string::npos) what = what.substr(p);
    ThrowBadInput(id_prefix + ".syntax", Where(path, line, col) + ": invalid JSON: " + what);
  } catch (const nlohmann::json::out_of_range& e) {  // 406: a number beyond double's range
    ThrowBadInput(id_prefix + ".syntax", path + ": invalid JSON: " + e.what());
  }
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

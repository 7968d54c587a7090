#include "dtg/report/passport_used.h"

#include <fmt/format.h>

namespace dtg::report {

std::string PassportUsed(const nlohmann::json& result) {
  if (!result.contains("fit") || !result["fit"].contains("passport")) return "ideal";
  const nlohmann::json& p = result["fit"]["passport"];
  if (!p.is_object()) return "?";
  if (p.contains("version") && p["version"].is_number())
    return fmt::format("{} v{}", p.value("stand", std::string("?")), p["version"].get<int>());
  return p.value("file", std::string("?"));
}

}  // namespace dtg::report

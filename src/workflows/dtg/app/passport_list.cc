#include "dtg/app/passport_list.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "dtg/app/output_paths.h"

namespace dtg::app {

void PassportListRequest::Validate() const { RequireField("archive", !archive.empty()); }

std::vector<PassportListing> ListPassports(const PassportListRequest& r) {
  r.Validate();
  hw::Archive archive(r.archive, hw::OpenMode::kReadOnly);
  // One snapshot for every read: a session written meanwhile is seen whole or not at all.
  hw::ReadSnapshot snapshot(archive.db());
  std::vector<PassportListing> out;
  for (hw::PassportRecord& record : archive.Passports(r.stand)) {
    PassportListing l;
    const nlohmann::json j = nlohmann::json::parse(record.json, nullptr, false);
    const nlohmann::json est =
        j.is_object() && j.contains("estimation") ? j["estimation"] : nlohmann::json::object();
    auto number = [&](const char* key) {
      return est.contains(key) && est[key].is_number() ? est[key].get<double>() : NAN;
    };
    l.rows = number("rows");
    l.chi2 = number("chi2");
    l.dof = number("dof");
    l.p_value = number("p_value");
    const nlohmann::json sources = nlohmann::json::parse(record.sources_json, nullptr, false);
    if (sources.is_array())
      for (const auto& s : sources) l.sources.push_back(s.get<std::string>());
    l.record = std::move(record);
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace dtg::app

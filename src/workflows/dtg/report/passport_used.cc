#include "dtg/report/passport_used.h"

#include <fmt/format.h>

namespace dtg::report {

std::string PassportUsed(const CalibrationResult& result) {
  const std::optional<PassportReference>& p = result.provenance.passport;
  if (!p) return "ideal";
  if (p->version) return fmt::format("{} v{}", p->stand.empty() ? "?" : p->stand, *p->version);
  return p->file.empty() ? "?" : p->file;
}

}  // namespace dtg::report

#include "dtg/app/session_passport.h"

#include <optional>

namespace dtg::app {

namespace {

// Kept by `passport estimate --accept-prior-conflict`: every result that uses it says so.
bool KeptDespitePriorConflict(const StandPassport& p) {
  const auto check = p.estimation.find("prior_check");
  return check != p.estimation.end() && check->is_object() &&
         check->value("accepted", false) == true;
}

}  // namespace

PassportChoice PassportFileChoice(const std::string& passport_file) {
  PassportChoice c;
  c.source = passport_file;
  c.passport = ReadStandFile(passport_file);
  c.used = PassportReference{passport_file, "", c.passport.stand, std::nullopt};
  c.used->prior_conflict = KeptDespitePriorConflict(c.passport);
  return c;
}

PassportChoice ChoosePassport(hw::Archive& archive, const std::string& archive_path,
                              const std::string& stand_serial, const std::string& passport_file,
                              bool ideal_stand) {
  if (!passport_file.empty()) return PassportFileChoice(passport_file);
  PassportChoice c;
  if (ideal_stand) return c;
  if (const std::optional<hw::PassportRecord> current = archive.CurrentPassport(stand_serial)) {
    c.source = archive_path + ": passport version " + std::to_string(current->version) +
               " of stand '" + current->stand_serial + "'";
    c.passport = ParsePassportJson(current->json, c.source);
    c.used = PassportReference{"", archive_path, current->stand_serial, current->version};
    c.used->prior_conflict = KeptDespitePriorConflict(c.passport);
  }
  return c;
}

}  // namespace dtg::app

#include "dtg/app/session_passport.h"

#include <optional>

namespace dtg::app {

PassportChoice PassportFileChoice(const std::string& passport_file) {
  PassportChoice c;
  c.source = passport_file;
  c.passport = ReadStandFile(passport_file);
  c.used = PassportReference{passport_file, "", c.passport.stand, std::nullopt};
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
  }
  return c;
}

}  // namespace dtg::app

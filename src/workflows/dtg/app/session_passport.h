// The stand passport a calibration of archived sessions uses (certify, solve --archive): the file
// given, else the stand's current passport version in the archive (passport estimate --store),
// else the ideal stand; `ideal_stand` forces the last. What was chosen is recorded in the result
// (its provenance, shown by history).
#pragma once

#include <optional>
#include <string>

#include "dtg/calibration.h"
#include "dtg/hw/archive/archive.h"
#include "dtg/passport.h"

namespace dtg::app {

struct PassportChoice {
  StandPassport passport;
  std::optional<PassportReference> used;  // absent: the ideal stand
  std::string source;  // for messages: the file, or "A.db: passport version N of ..."
};

// The passport of a file given: read, and recorded as {file, stand}. Throws dtg::Error (bad
// input) from reading it.
PassportChoice PassportFileChoice(const std::string& passport_file);

// Throws dtg::Error (bad input) from reading the file or the stored passport.
PassportChoice ChoosePassport(hw::Archive& archive, const std::string& archive_path,
                              const std::string& stand_serial, const std::string& passport_file,
                              bool ideal_stand);

}  // namespace dtg::app

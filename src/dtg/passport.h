// Stand passport `dtg-stand-passport/1` (docs/formats.md): the orientation-error angles
// (alpha, beta, gamma) of E = R3(gamma) R2(beta) R1(alpha) for each stand position label,
// optionally with their standard uncertainties. Missing positions are ideal (angles 0).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>

namespace dtg {

struct PassportEntry {
  std::array<double, 3> angles_rad{};                // alpha, beta, gamma
  std::array<std::optional<double>, 3> sigma_rad{};  // priors where present
  bool HasAnySigma() const { return sigma_rad[0] || sigma_rad[1] || sigma_rad[2]; }
};

struct StandPassport {
  std::string stand;
  std::map<std::string, PassportEntry> positions;

  // Angles of `label`, zero when the passport does not list it.
  std::array<double, 3> AnglesRad(const std::string& label) const;
};

// Rejects with dtg::Error (bad input): bad JSON (file:line:column), wrong format tag, missing or
// non-numeric angles, non-positive sigmas, angles beyond +-30 deg (a stand that far off is not
// "an error of a set position"; it is a wrong label).
StandPassport ReadPassportJson(const std::string& path);
// The same for the file's text; `source` names it in messages.
StandPassport ParsePassportJson(const std::string& text, const std::string& source);
std::string FormatPassportJson(const StandPassport& passport);
void WritePassportJson(const std::string& path, const StandPassport& passport);

}  // namespace dtg

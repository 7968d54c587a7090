#include "dtg/passport_priors.h"

#include "dtg/error.h"
#include "dtg/parameters.h"
#include "dtg/request_checks.h"

namespace dtg {

double CheckedPriorArcsec(double arcsec, const std::string& name) {
  CheckInRange("request.prior", name, arcsec, kAnglePriorRange_arcsec, "arcsec");
  return arcsec;
}

StandPassport WithAnglePriors(const StandPassport& passport, const std::vector<std::string>& labels,
                              std::optional<double> level_sigma_rad,
                              std::optional<double> azimuth_sigma_rad) {
  StandPassport out = passport;
  for (const std::string& label : labels) {
    PassportEntry& e = out.positions[label];  // a new entry is the ideal position (angles 0)
    if (level_sigma_rad)
      for (int k : {kAlpha, kBeta})
        if (!e.sigma_rad[k]) e.sigma_rad[k] = *level_sigma_rad;
    if (azimuth_sigma_rad && !e.sigma_rad[kGamma]) e.sigma_rad[kGamma] = *azimuth_sigma_rad;
  }
  return out;
}

}  // namespace dtg

// Plausibility of a calibration result against the plausible ranges of a gyro specification
// (dtg/app/gyro_spec.h): the values a gyro of that model can have at all, in sign and magnitude.
// A value outside its range is not a FAIL of the specification (a legitimate result, decided by
// the certificate) but a mistake of the set-up, which solve and certify refuse before anything is
// written or stored (fit.implausible, exit 3).
//
// Some mistakes fit the seed's plan as well as the right set-up does, so no consistency test can
// see them (docs/physics.md section 12a); each has a closed-form image in the parameters, which
// is what lets the check name it. On the eight-position plan (group 1 spin axis up, w_case =
// w_r (sin phi, cos phi), n = 0; group 2 spin axis horizontal, w_case = w_b n, n = (sin phi,
// cos phi); w_b the vertical Earth rate the fit used), the fit of the mistaken data is exact
// with:
//   polarity of x (Jx measured with the wrong sign): K' = K diag(-1, 1): Kx, Kyx negated;
//   polarity of y: Ky, Kxy negated;
//   the spin-up pair along x swapped (1B <-> 1D, phi 90/270 deg of group 1): K' = diag(-1, 1) K,
//     w0' = diag(-1, 1) w0 in every start, and in group 2's x row
//     2 w_x = (w0x + w0x') + (wgx + wgx') nx - (wkvx + wkvx') ny, with w_x = w_b nx, so
//     Kx, Kxy, wkvx, w0x negated and wgx' = 2 w_b - wgx;
//   the spin-up pair along y swapped (1A <-> 1C): Ky, Kyx, wkvy, w0y negated, wgy' = 2 w_b - wgy;
//   the spin-horizontal pair along x swapped (2B <-> 2D): wgx' = 2 w_b - wgx, wkvy negated;
//   the spin-horizontal pair along y swapped (2A <-> 2C): wgy' = 2 w_b - wgy, wkvx negated;
//   the latitude's hemisphere wrong (w_b used = -w_b true): Wn' = Wn + 2 w_b I: wgx, wgy shifted.
// A cause is named when undoing its image puts every value with a plausible range inside it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dtg/app/gyro_spec.h"
#include "dtg/calibration.h"
#include "dtg/error.h"

namespace dtg::app {

struct ImplausibleValue {
  std::string label;      // as the result names it: "Kx", "w0x[s1]"
  std::string parameter;  // the specification's key: "Kx", "w0x"
  double value = 0.0;
  std::optional<double> sigma;
  PlausibleRange range;
};

// The mistakes of the header comment, each undone by its closed-form image.
enum class ImplausibleCause {
  kPolarityX,
  kPolarityY,
  kSpinUpSwapX,
  kSpinUpSwapY,
  kSpinHorizontalSwapX,
  kSpinHorizontalSwapY,
  kHemisphere,
};

struct GyroPlausibility {
  std::string gyro;
  std::vector<ImplausibleValue> values;  // outside their ranges; empty: plausible
  // Every cause whose undoing makes each value with a range plausible (several: the ranges
  // cannot tell them apart); empty: none of them explains the values.
  std::vector<ImplausibleCause> causes;
};

// The gyros of `result` with a fitted value (gyro parameters, every start's w0) outside its
// plausible range; empty when the result is plausible or the specification states no range.
std::vector<GyroPlausibility> FindImplausible(const CalibrationResult& result,
                                              const GyroSpec& spec);

// Throws dtg::Error (unanswerable, fit.implausible; facts: the field `spec_field` that named the
// specification and its file, `remedies`) naming every implausible value with its sigma and range
// and the likely cause, unless FindImplausible finds none.
void CheckPlausible(const CalibrationResult& result, const GyroSpec& spec,
                    const std::string& spec_field, const std::vector<Remedy>& remedies = {});

}  // namespace dtg::app

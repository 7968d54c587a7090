// The `apply` workflow: compensated rates from raw torquer currents with a calibration result
// (dtg/compensator.h): every sample of a raw-samples file (as simulate and export write it), or
// currents given in memory, turned into the rates of case x and y with their uncertainty from the
// result's covariance, written as a rates file (dtg-rates/1, docs/formats.md).
//
// The specific force of a sample comes from its stand position: a raw-samples file names each
// visit's position label, and the label's set angles (theta, phi) come from a measurements file
// (the one the same session's export or simulation wrote) or a test plan; a passport gives the
// positions' orientation errors (without one: the ideal stand). In memory, the specific force is
// given per sample, or the positions' angles are.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"
#include "dtg/compensator.h"
#include "dtg/passport.h"

namespace dtg::app {

// Currents given in memory (Python's arrays). Every per-sample field has one entry per sample,
// or one for all of them.
struct ApplySeries {
  std::vector<double> Jx_mA, Jy_mA;
  // The specific force on the case, g, 3 values (nx, ny, nz) per sample or 3 for all; or else
  // the positions: the set angles and the orientation errors (each empty: 0), deg.
  std::vector<double> n_c_g;
  std::vector<double> theta_deg, phi_deg, alpha_deg, beta_deg, gamma_deg;
  // The start (turn-on) of the currents, per sample or one; none with w0 = mean.
  std::vector<std::string> start;
};

struct ApplyRequest {
  // The calibration: a dtg-calibration/1 file, or a result read already.
  std::string result;
  std::optional<CalibrationResult> result_value;
  std::string gyro;  // which gyro of the result ("": the result must hold one)
  // The currents: a raw-samples CSV (start,position,t_s,Jx_mA,Jy_mA), or `series` in memory.
  std::string samples;
  std::optional<ApplySeries> series;
  // A samples file's geometry: the position labels' set angles from a measurements file or from
  // a test plan (exactly one); the passport's orientation errors, else the ideal stand.
  std::string measurements, plan, passport;
  // start: each sample's start's own w0 (the result must have that start); mean: the turn-on
  // mean, for a new turn-on.
  std::string w0 = "start";
  std::string unit = "deg/h";  // of the rates: deg/h or rad/s
  std::string out;             // write the rates (dtg-rates/1) here; empty: not written
  bool keep_rates = false;     // the outcome holds every rate (a caller in memory)

  // Every field and their combinations; throws dtg::Error (bad input, request.<field>). Apply
  // calls it first, and checks there that no output is an input.
  void Validate() const;
};

// Columns of the rates, one entry per sample, in the unit asked for (sigma and corr empty
// without a covariance).
struct RateColumns {
  std::vector<std::string> start, position;
  std::vector<double> t_s;
  std::vector<double> wx, wy, sigma_wx, sigma_wy, corr_wx_wy;
  std::vector<double> nx_g, ny_g, nz_g;
};

struct ApplyOutcome {
  std::size_t samples = 0;
  std::string gyro;
  ParameterCovarianceSource covariance = ParameterCovarianceSource::kNone;
  RateColumns rates;               // with keep_rates
  std::vector<std::string> notes;  // what the caller may warn about (a passport not applied, ...)
};

// Throws dtg::Error: bad input (the request; the files: calibration.not-a-result,
// samples.*, csv.*, plan.*, passport.*; apply.geometry for a label without angles, apply.start
// for a start the result does not have with w0 = start). Nothing is written on failure.
ApplyOutcome Apply(const ApplyRequest& request);

// The columns' header of a rates file in `unit` (deg/h or rad/s), with or without sigmas.
std::vector<std::string> RateColumnNames(const std::string& unit, bool with_sigma);

}  // namespace dtg::app

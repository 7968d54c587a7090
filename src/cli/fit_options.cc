#include "fit_options.h"

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include "dtg/error.h"
#include "dtg/passport_priors.h"
#include "dtg/units.h"

namespace dtg::cli {

void FitOptions::Register(CLI::App* app, bool priors) {
  app->add_option("--consistency-alpha", consistency_alpha,
                  "significance level of the consistency gate: a fit whose residuals have a "
                  "p-value below it exits 3 (fit.inconsistent) and writes no result")
      ->default_val(consistency_alpha);
  app->add_flag("--accept-inconsistent", accept_inconsistent,
                "write and store an inconsistent result anyway, flagged fit.consistent: false");
  app->add_option("--drift-walk-deg-h-rth", drift_walk_deg_h_rth,
                  "random walk of the gyro's drift inside a start, deg/h per root hour: "
                  "correlates the rows of one start (needs the t_start_s and duration_s "
                  "columns); default 0, certify on the simulator: the gyro description's value");
  app->add_option("--threads", threads,
                  "joint fit: threads for the solver and the observability analysis (0: every "
                  "core); any number gives the same answer to solver precision")
      ->default_val(threads);
  if (!priors) return;
  app->add_option("--level-prior-arcsec", level_prior_arcsec,
                  "joint --estimate-passport: prior (1-sigma, arcsec) on alpha and beta of every "
                  "position without a passport sigma, centred on the passport (0 where none), "
                  "e.g. an inclinometer's");
  app->add_option("--azimuth-prior-arcsec", azimuth_prior_arcsec,
                  "joint --estimate-passport: prior (1-sigma, arcsec) on gamma of every position "
                  "without a passport sigma (it also fixes the gauge)");
}

void FitOptions::ApplyTo(CalibrationOptions* options) const {
  if (!(consistency_alpha > 0.0 && consistency_alpha < 1.0))
    ThrowBadInput("cli.consistency-alpha", "--consistency-alpha must lie in (0, 1), e.g. 1e-3");
  options->gate.alpha = consistency_alpha;
  options->gate.accept_inconsistent = accept_inconsistent;
  if (drift_walk_deg_h_rth != -1.0) {  // given
    if (!(drift_walk_deg_h_rth >= 0.0 && drift_walk_deg_h_rth < 100.0))
      ThrowBadInput("cli.drift-walk", "--drift-walk-deg-h-rth must lie in [0, 100) deg/h/rt(h)");
    options->drift_walk_deg_h_rth = drift_walk_deg_h_rth;
  }
  if (threads < 0 || threads > 1024)
    ThrowBadInput("cli.threads", "--threads must lie in [0, 1024] (0: every core)");
  options->joint.num_threads =
      threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

StandPassport FitOptions::Priors(const StandPassport& passport, const MeasurementSet& set) const {
  auto sigma = [](double arcsec, const char* name) -> std::optional<double> {
    if (arcsec == -1.0) return std::nullopt;
    return CheckedPriorArcsec(arcsec, name) * kArcsecToRad;
  };
  std::vector<std::string> labels;
  for (const MeasurementRow& r : set.rows) labels.push_back(r.position);
  return WithAnglePriors(passport, labels, sigma(level_prior_arcsec, "--level-prior-arcsec"),
                         sigma(azimuth_prior_arcsec, "--azimuth-prior-arcsec"));
}

}  // namespace dtg::cli

#include "fit_options.h"

#include <optional>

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
                  "columns); default 0; certify: the gyro description's value on the "
                  "simulator, else estimated from the session (the result says which)");
  app->add_option("--threads", threads,
                  "joint fit: threads of the observability analysis (0: every core; the solver "
                  "runs on one); the result is the same bytes for any number")
      ->default_val(threads);
  if (!priors) return;
  app->add_option("--level-prior-arcsec", level_prior_arcsec,
                  "joint --estimate-passport: prior (1-sigma, arcsec) on alpha and beta of every "
                  "position without a passport sigma, centred on the passport (0 where none), "
                  "e.g. an inclinometer's");
  app->add_flag("--accept-prior-conflict", accept_prior_conflict,
                "joint --estimate-passport: keep a passport whose priors the data contradict "
                "(passport.prior-conflict), flagged prior_conflict in it and in every result "
                "that uses it");
  app->add_option("--azimuth-prior-arcsec", azimuth_prior_arcsec,
                  "joint --estimate-passport: prior (1-sigma, arcsec) on gamma of every position "
                  "without a passport sigma (it also fixes the gauge)");
}

app::FitRequest FitOptions::Request() const {
  auto given = [](double v) { return v == kNotGiven ? std::nullopt : std::optional<double>(v); };
  app::FitRequest r;
  r.consistency_alpha = consistency_alpha;
  r.accept_inconsistent = accept_inconsistent;
  r.accept_prior_conflict = accept_prior_conflict;
  r.drift_walk_deg_h_rth = given(drift_walk_deg_h_rth);
  r.level_prior_arcsec = given(level_prior_arcsec);
  r.azimuth_prior_arcsec = given(azimuth_prior_arcsec);
  r.threads = threads;
  return r;
}

}  // namespace dtg::cli

// dtgcal passport estimate FILE... [--archive A.db --session S...] --lat DEG
//     [--level-prior-arcsec S] [--azimuth-prior-arcsec S] [--model free|kinematic]
//     [--unvisited-index-sigma-arcsec S] --out P.json
// dtgcal passport list A.db [--stand S]
// The stand's passport from one joint fit over every given session (dtg/app/passport_estimate.h);
// the versions an archive keeps (dtg/app/passport_list.h).
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/app/passport_estimate.h"
#include "dtg/app/passport_list.h"
#include "fit_options.h"

namespace dtg::cli {

namespace {

struct PassportEstimateCli {
  app::PassportEstimateRequest request;
  SiteOptions site;
  double unvisited_index_sigma_arcsec = FitOptions::kNotGiven;
  double gauge_prior_arcsec = FitOptions::kNotGiven;
  FitOptions fit;
};

int RunEstimate(PassportEstimateCli o) {
  app::PassportEstimateRequest& p = o.request;
  p.site_spec = o.site;
  p.fit = o.fit.Request();
  if (o.unvisited_index_sigma_arcsec != FitOptions::kNotGiven)
    p.unvisited_index_sigma_arcsec = o.unvisited_index_sigma_arcsec;
  if (o.gauge_prior_arcsec != FitOptions::kNotGiven) p.gauge_prior_arcsec = o.gauge_prior_arcsec;
  p.require_output = true;
  const app::PassportEstimate e = app::EstimatePassport(p);
  TextOut() << app::FormatPassportReport(e);
  if (!p.out.empty())
    TextOut() << "wrote " << p.out
              << " (dtg-stand-passport/1; --passport of solve, certify, plan)\n";
  if (p.store)
    TextOut() << "stored as version " << e.stored_version << " of stand '" << e.passport.stand
              << "' in " << p.archive << " (certify on this stand applies it unless --passport "
              << "says otherwise)\n";
  return 0;
}

int RunList(const app::PassportListRequest& r) {
  const std::vector<app::PassportListing> all = app::ListPassports(r);
  if (all.empty()) {
    std::cout << r.archive << ": no stand passports"
              << (r.stand.empty() ? std::string() : " of stand '" + r.stand + "'") << "\n";
    return 0;
  }
  std::cout << fmt::format("{:<14} {:>7} {:<21} {:<6} {:>5} {:>9} {:>8}  {}\n", "stand", "version",
                           "created (UTC)", "model", "rows", "chi2/dof", "p", "sources");
  for (const app::PassportListing& l : all) {
    const hw::PassportRecord& p = l.record;
    std::string names;
    for (const std::string& s : l.sources) names += (names.empty() ? "" : ", ") + s;
    std::cout << fmt::format("{:<14} {:>7} {:<21} {:<6} {:>5} {:>9.3g} {:>8.3g}  {}\n",
                             p.stand_serial, p.version, p.created_utc, p.model, l.rows,
                             l.chi2 / l.dof, l.p_value, names);
  }
  return 0;
}

}  // namespace

void RegisterPassport(CLI::App& app, Action* action);
const CommandRegistration kRegistration("passport", &RegisterPassport);

void RegisterPassport(CLI::App& app, Action* action) {
  CLI::App* group = app.add_subcommand(
      "passport", "The stand's passport: its orientation errors, estimated from sessions.");
  group->require_subcommand(1);
  auto o = std::make_shared<PassportEstimateCli>();
  CLI::App* sub = group->add_subcommand(
      "estimate",
      "One joint fit over every given session (any gyros, starts, base azimuths: each gyro keeps "
      "its own parameters, the stand's angles are shared) writing a dtg-stand-passport/1 file "
      "with values, sigmas and the full covariance of the angles, the source sessions and the "
      "fit's chi2 and p-value. Angles in deg in the file, arcsec in the report. With several "
      "inputs every start is named SOURCE/START, and an input without a gyro column is its own "
      "gyro named after it.");
  sub->add_option("measurements", o->request.files, "measurements CSVs (dtg-measurements/1)");
  sub->add_option("--archive", o->request.archive,
                  "session archive holding the --session sessions");
  sub->add_option("--session", o->request.sessions,
                  "archive session(s) to include (repeatable; latest: the archive's newest)");
  o->site.Register(sub);
  sub->add_option("--model", o->request.model,
                  "stand model: free (angles per position label) or kinematic (the stand's error "
                  "sources, which predict positions no session visited; docs/physics.md 9a)")
      ->default_val("free");
  sub->add_option("--unvisited-index-sigma-arcsec", o->unvisited_index_sigma_arcsec,
                  "kinematic: 1-sigma (arcsec) of the index error of a drive stop no session "
                  "visited, assumed 0; default: the RMS of the estimated index errors, at least "
                  "their largest sigma");
  sub->add_option("--gauge-prior-arcsec", o->gauge_prior_arcsec,
                  "1-sigma (arcsec) of the stand along the directions no Earth-rate and gravity "
                  "data give (its common rotation about the case's z axis, which is the same as "
                  "turning the gyro in its mount; tilts common to a start's positions), which "
                  "the fit holds at 0 and later certifications inherit (a common rotation of S "
                  "turns every position by S); default: from the positions' own scatter, by the "
                  "kind of stand their angles say (docs/uncertainty.md)");
  sub->add_option("--stand", o->request.stand,
                  "the stand's id in the passport; default: the sessions' stand serial, else "
                  "'stand'");
  sub->add_option("--out", o->request.out,
                  "the passport file to write (dtg-stand-passport/1 JSON)");
  sub->add_flag("--store", o->request.store,
                "also store it in --archive as the stand's next passport version (certify on "
                "that stand then applies it)");
  o->fit.Register(sub, true);
  sub->callback([o, action] { *action = [o] { return RunEstimate(*o); }; });

  auto l = std::make_shared<app::PassportListRequest>();
  CLI::App* list = group->add_subcommand(
      "list",
      "The stand passports an archive keeps: every version with its date, model, fit "
      "and source sessions.");
  list->add_option("archive", l->archive, "session archive: a SQLite file or a postgresql:// URI")
      ->required();
  list->add_option("--stand", l->stand, "only this stand's versions");
  list->callback([l, action] { *action = [l] { return RunList(*l); }; });
}

}  // namespace dtg::cli

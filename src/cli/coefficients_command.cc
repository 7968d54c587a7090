// dtgcal coefficients RESULT.json --format c-header|yaml|json|kalibr [--out FILE]: what a
// navigation computer needs to compensate the gyro (K, K^-1, Wn, wh, w0 per start with the
// turn-on mean and spread, their covariance, in deg/h and rad/s, and what they are valid for).
// The workflow is dtg_app's (dtg/app/coefficients.h); this file fills the request.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "dtg/app/coefficients.h"

namespace dtg::cli {

namespace {

int RunCoefficients(const app::CoefficientsRequest& r) {
  const app::CoefficientsOutcome out = app::Coefficients(r);
  const nlohmann::ordered_json& d = out.document;
  std::cerr << "dtgcal: coefficients of gyro " << d["validity"]["gyro"].get<std::string>() << " ("
            << d["deg_h"]["w0_deg_h"].size() << " start(s), covariance "
            << d["covariance_source"].get<std::string>() << ") as " << r.format;
  if (r.out != "-") std::cerr << ": wrote " << r.out;
  std::cerr << "\n";
  return 0;
}

}  // namespace

void RegisterCoefficients(CLI::App& app, Action* action);
const CommandRegistration kRegistration("coefficients", &RegisterCoefficients);

void RegisterCoefficients(CLI::App& app, Action* action) {
  auto r = std::make_shared<app::CoefficientsRequest>();
  r->out = "-";
  CLI::App* sub = app.add_subcommand(
      "coefficients",
      "The compensation coefficients of a calibration result for the gyro's runtime: K "
      "(deg/h/mA) and K^-1 (mA per deg/h), Wn (deg/h/g), wh (deg/h/g^2), w0 per start with the "
      "turn-on mean and spread (deg/h), their covariance, each also in rad/s, and what they are "
      "valid for (gyro, session, passport, site, certificate). The rate of case x, y is "
      "w = K J + w0 + Wn n + wh nz n (J mA, n in g).");
  sub->add_option("result", r->result,
                  "calibration result (dtg-calibration/1: solve --json, "
                  "certify --json)")
      ->required();
  sub->add_option("--format", r->format,
                  "c-header (C99/C++ header with the compensation functions), yaml, json "
                  "(dtg-coefficients/1) or kalibr (Kalibr imu.yaml gyroscope noise keys, "
                  "rad/s/sqrt(Hz) and rad/s^2/sqrt(Hz); needs --allan)");
  sub->add_option("--out", r->out, "write the coefficients here ('-': standard output)")
      ->default_str("-");
  sub->add_option("--gyro", r->gyro, "the gyro of a result with several (its id)");
  sub->add_option("--certificate", r->certificate,
                  "the certificate of this result (dtg-certificate/1: report, certify --report): "
                  "its number and dates go into the validity");
  sub->add_option("--allan", r->allan,
                  "kalibr: a dtg-allan/1 analysis of the gyro's samples (allan --json), whose "
                  "angle random walk (deg/h*s^0.5, or mA*s^0.5 through K) is the noise density");
  sub->add_option("--c-prefix", r->c_prefix,
                  "c-header: the prefix of every name the header defines (a C identifier)")
      ->default_str("dtg");
  sub->callback([r, action] { *action = [r] { return RunCoefficients(*r); }; });
}

}  // namespace dtg::cli

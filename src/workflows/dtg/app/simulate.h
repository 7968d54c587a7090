// The `simulate` workflow: synthetic measurements of a simulated gyro on the stand, with the
// truth behind them (the static generator, dtg/sim/static_simulator.h): the measurements file,
// the truth (dtg-sim-truth/1) and, on request, every current sample. The CLI fills a
// SimulateRequest from its options, Python from its keyword arguments (the field names are the
// keywords); neither calls a workflow step itself.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dtg/app/site_spec.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/sim/gyro_description.h"
#include "dtg/sim/static_simulator.h"

namespace dtg::app {

struct SimulateRequest {
  // The plan: a file (dtg-test-plan/1) or a plan read already.
  std::string plan;
  std::optional<TestPlan> plan_value;
  // The gyro: a description file (dtg-gyro/1) or a description read already.
  std::string gyro;
  std::optional<sim::GyroDescription> gyro_value;
  // The gyro's id in the measurements and the truth instead of the description's own (one
  // description, many simulated gyros): one non-empty CSV field.
  std::optional<std::string> gyro_id;
  // The stand's passport: a file or a value (with the name messages use); neither: the ideal
  // stand.
  std::string passport;
  std::optional<StandPassport> passport_value;
  std::string passport_source = "passport";
  // The site (fields lat_deg, height_m, site) or a site read already.
  SiteSpec site;
  std::optional<Site> site_value;
  std::uint64_t seed = 1;  // of the random draws: the same seed gives the same bytes
  // samples: simulate every sample; means: draw each mean from its exact distribution.
  std::string level = "samples";
  // Keep every current sample in the outcome's samples_csv. samples_out alone writes the file
  // as it is formatted (a large file never held whole) and leaves samples_csv empty.
  bool samples = false;
  // Write the measurements (dtg-measurements/1), the truth and the samples here; empty: not
  // written.
  std::string csv, truth_json, samples_out;
  // Who made the measurements, for their first comment line ("simulated by MADE_BY: plan ...").
  std::string made_by;

  // Every field and their combinations; throws dtg::Error (bad input, request.<field>) naming
  // the field. Simulate calls it first.
  void Validate() const;
};

struct SimulateOutcome {
  sim::StaticSimulation simulation;
  std::string measurements_csv;  // dtg-measurements/1 text
  nlohmann::ordered_json truth;  // dtg-sim-truth/1
  std::string samples_csv;       // with samples: every current sample
};

// Throws dtg::Error: bad input (the request, the files). The outputs are one set
// (dtg/output_set.h): renamed over their targets together once all are written, so that a
// failure, SIGINT or SIGTERM leaves none of them changed.
SimulateOutcome Simulate(const SimulateRequest& request);

}  // namespace dtg::app

// The truth behind a simulation, as JSON (`dtg-sim-truth/1`), and the raw samples as CSV: what
// `dtgcal simulate --truth-json` and `--samples-out` write, so that a study or a test can compare
// an estimate with what was simulated.
//
// Truth JSON: {"format": "dtg-sim-truth/1", "seed": N, "gyro": {contract keys and noise keys},
//   "starts": {"<id>": {"w0x": deg/h, "w0y": deg/h}},          w0 drawn at each turn-on
//   "visits": [{"start", "position", "alpha_deg", "beta_deg", "gamma_deg" (passport + lock),
//               "lock_extra_arcsec": [a, b, g], "Jx_steady_mA", "Jy_steady_mA",
//               "walk_mean_x_deg_h", "walk_mean_y_deg_h", "dwell_start_s"}],
//   "passport": dtg-stand-passport/1 document, "site": {...}}
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "dtg/samples_csv_writer.h"
#include "dtg/sim/static_simulator.h"

namespace dtg::sim {

nlohmann::ordered_json GyroDescriptionJson(const GyroDescription& gyro);
nlohmann::ordered_json StaticTruthJson(const StaticSimulation& sim, std::uint64_t seed,
                                       const nlohmann::ordered_json& site_json);
// Columns start, position, t_s (since the start's turn-on), Jx_mA, Jy_mA; one line per sample.
std::string FormatSamplesCsv(const StaticSimulation& sim);
// The same text handed to `sink` in pieces (a file written as it is formatted).
void WriteSamplesCsv(const StaticSimulation& sim, const SamplesCsvWriter::Sink& sink);

}  // namespace dtg::sim

#include "dtg/sim/truth_json.h"

#include <sstream>

#include "dtg/samples_csv.h"
#include "dtg/text_number.h"
#include "dtg/units.h"

namespace dtg::sim {

nlohmann::ordered_json GyroDescriptionJson(const GyroDescription& g) {
  const GyroParameters& p = g.parameters;
  nlohmann::ordered_json j;
  j["id"] = g.id;
  for (const ParameterInfo& info : kGyroParameterTable) j[info.name] = p.Value(info);
  for (const ParameterInfo& info : kStartDriftTable) j[info.name] = g.w0_mean_deg_h(info.index);
  j["noise_current_sigma_mA"] = g.noise.noise_current_sigma_mA;
  j["turn_on_spread_deg_h"] = g.noise.turn_on_spread_deg_h;
  j["drift_random_walk_deg_h_per_rth"] = g.noise.drift_random_walk_deg_h_per_rth;
  j["adc_bits"] = g.noise.adc_bits;
  j["adc_range_mA"] = g.noise.adc_range_mA;
  j["lock_repeatability_arcsec"] = g.noise.lock_repeatability_arcsec;
  return j;
}

nlohmann::ordered_json StaticTruthJson(const StaticSimulation& sim, std::uint64_t seed,
                                       const nlohmann::ordered_json& site_json) {
  const StaticTruth& t = sim.truth;
  nlohmann::ordered_json j;
  j["format"] = "dtg-sim-truth/1";
  j["seed"] = seed;
  j["gyro"] = GyroDescriptionJson(t.gyro);
  nlohmann::ordered_json starts = nlohmann::ordered_json::object();
  for (const StartTruth& s : t.starts)
    for (const ParameterInfo& info : kStartDriftTable)
      starts[s.id][info.name] = s.w0_deg_h(info.index);
  j["starts"] = starts;
  nlohmann::ordered_json visits = nlohmann::ordered_json::array();
  for (const VisitTruth& v : t.visits) {
    const MeasurementRow& row = sim.measurements.rows[static_cast<size_t>(v.row)];
    nlohmann::ordered_json e;
    e["start"] = row.start;
    e["position"] = row.position;
    e["alpha_deg"] = v.angles_rad[0] * kRadToDeg;
    e["beta_deg"] = v.angles_rad[1] * kRadToDeg;
    e["gamma_deg"] = v.angles_rad[2] * kRadToDeg;
    e["lock_extra_arcsec"] = {v.lock_extra_rad[0] / kArcsecToRad,
                              v.lock_extra_rad[1] / kArcsecToRad,
                              v.lock_extra_rad[2] / kArcsecToRad};
    e["Jx_steady_mA"] = v.J_steady_mA(0);
    e["Jy_steady_mA"] = v.J_steady_mA(1);
    e["walk_mean_x_deg_h"] = v.walk_mean_deg_h(0);
    e["walk_mean_y_deg_h"] = v.walk_mean_deg_h(1);
    e["dwell_start_s"] = v.dwell_start_s;
    visits.push_back(e);
  }
  j["visits"] = visits;
  j["passport"] = nlohmann::ordered_json::parse(FormatPassportJson(t.passport));
  j["site"] = site_json;
  return j;
}

std::string FormatSamplesCsv(const StaticSimulation& sim) {
  std::string text;
  WriteSamplesCsv(sim, [&text](std::string_view piece) { text.append(piece); });
  return text;
}

void WriteSamplesCsv(const StaticSimulation& sim, const SamplesCsvWriter::Sink& sink) {
  SamplesCsvWriter out(sink);
  for (const RowSamples& r : sim.samples) {
    const MeasurementRow& row = sim.measurements.rows[static_cast<size_t>(r.row)];
    for (size_t i = 0; i < r.J_mA.size(); ++i)
      out.Row(row.start, row.position, r.first_s + r.interval_s * static_cast<double>(i),
              r.J_mA[i](0), r.J_mA[i](1));
  }
  out.Finish();
}

}  // namespace dtg::sim

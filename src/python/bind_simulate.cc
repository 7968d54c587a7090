// dtgcal.simulate: `dtgcal simulate` (the static generator, dtg/sim/static_simulator.h): the
// measurements as a dict of numpy columns, the truth (dtg-sim-truth/1) and, on request, every
// current sample; the same seed gives the same numbers as the command.
#include <pybind11/pybind11.h>

#include <cstdint>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/session_site.h"
#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/sim/static_simulator.h"
#include "dtg/sim/truth_json.h"
#include "inputs.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

py::dict Simulate(const py::object& plan_arg, const py::object& gyro_arg, const py::object& lat_deg,
                  const py::object& passport_arg, std::uint64_t seed, const std::string& level,
                  bool samples, const py::object& site_arg, double height_m, const py::object& csv,
                  const py::object& truth_json, const py::object& samples_out) {
  const std::string csv_out = OptionalPath(csv, "csv");
  const std::string truth_out = OptionalPath(truth_json, "truth_json");
  const std::string samples_file = OptionalPath(samples_out, "samples_out");
  if (level != "samples" && level != "means")
    ThrowBadInput("cli.level", "level must be samples or means, not " + level);
  const Site site = SiteArg(lat_deg, height_m, site_arg);
  const TestPlan plan = PlanArg(plan_arg);
  const sim::GyroDescription gyro = GyroArg(gyro_arg);
  std::string passport_source;
  const StandPassport passport = PassportAtPositions(PassportArg(passport_arg, &passport_source),
                                                     StandStopsOf(plan), passport_source);
  sim::StaticSimulationOptions options;
  options.level = level == "means" ? sim::StaticSimulationOptions::Level::kMeans
                                   : sim::StaticSimulationOptions::Level::kSamples;
  options.keep_samples = samples || !samples_file.empty();
  if (options.keep_samples && options.level == sim::StaticSimulationOptions::Level::kMeans)
    ThrowBadInput("cli.level", "samples need level='samples' (means are drawn directly)");
  std::string measurements_csv, samples_csv;
  nlohmann::ordered_json truth;
  {
    py::gil_scoped_release release;
    sim::NormalSource rng(seed);
    const sim::StaticSimulation s = sim::SimulateStatic(plan, gyro, passport, site, rng, options);
    measurements_csv = FormatMeasurementsCsv(
        s.measurements, "simulated by dtgcal.simulate: plan " + plan.name + ", gyro " + gyro.id +
                            ", seed " + std::to_string(seed) + ", level " + level);
    truth = sim::StaticTruthJson(s, seed, app::SiteJson(site));
    if (options.keep_samples) samples_csv = sim::FormatSamplesCsv(s);
    if (!csv_out.empty()) WriteFileAtomically(csv_out, measurements_csv);
    if (!truth_out.empty()) WriteFileAtomically(truth_out, truth.dump(2) + "\n");
    if (!samples_file.empty()) WriteFileAtomically(samples_file, samples_csv);
  }
  py::dict out;
  out["measurements"] = CsvColumns(measurements_csv);
  out["truth"] = ToPython(truth);
  if (options.keep_samples) out["samples"] = CsvColumns(samples_csv);
  return out;
}

}  // namespace

void BindSimulate(py::module_& m) {
  m.def("simulate", &Simulate, py::arg("plan"), py::arg("gyro"), py::arg("lat_deg") = py::none(),
        py::arg("passport") = py::none(), py::arg("seed") = 1, py::arg("level") = "samples",
        py::arg("samples") = false, py::kw_only(), py::arg("site") = py::none(),
        py::arg("height_m") = 0.0, py::arg("csv") = py::none(), py::arg("truth_json") = py::none(),
        py::arg("samples_out") = py::none(),
        "dtgcal simulate: synthetic measurements of a simulated gyro (plan: dtg-test-plan/1 "
        "file or dict; gyro: gyro description file or dict) on a stand (passport). Returns "
        "{'measurements': dict of numpy columns, 'truth': dtg-sim-truth/1 dict, and with "
        "samples=True 'samples': columns start, position, t_s, Jx_mA, Jy_mA}; csv, truth_json "
        "and samples_out also write the files.");
}

}  // namespace dtg::python

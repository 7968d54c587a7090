#include "dtg/app/allan.h"

#include "dtg/allan/allan_plot.h"
#include "dtg/app/output_paths.h"
#include "dtg/app/session_pick.h"
#include "dtg/app/session_samples.h"
#include "dtg/output_set.h"

namespace dtg::app {

namespace {

allan::AllanInput ReadInput(const allan::AllanRequest& r, const AllanHooks& hooks,
                            std::vector<std::string>* missing) {
  if (r.series) return allan::SeriesInput(*r.series, *r.rate_hz);
  if (r.session.empty()) return allan::ReadSamplesInput(r.samples, r.positions, hooks.read);
  SessionSamples s =
      ReadSessionSamples(r.samples, ResolveSessionName(r.samples, r.session), r.positions);
  *missing = s.missing;
  return allan::AllanInput::FromSession(std::move(s.blocks), s.source, s.gyro_serial,
                                        s.result_json);
}

}  // namespace

AllanOutcome Allan(const allan::AllanRequest& r, const AllanHooks& hooks) {
  r.Validate();
  RefuseStandardOutput("plot", r.plot,
                       "a plot (its name is the prefix of two files, .svg and .png)");
  CheckOutputPaths(
      {{"samples", r.samples}, {"calibration", r.calibration}},
      {{"json", r.json}, {"kalibr", r.kalibr}, {"plot", r.PlotSvg()}, {"plot", r.PlotPng()}});
  AllanOutcome out;
  allan::AllanInput input = ReadInput(r, hooks, &out.missing);
  if (hooks.analysis_begins) {
    std::size_t samples = 0;
    for (const SampleBlock& b : input.blocks) samples += 2 * b.t_s.size();
    hooks.analysis_begins(samples);
  }
  out.run = allan::RunAllan(std::move(input), r, hooks.series_done);

  // Every output is formatted before the first is written.
  const std::string json = r.json.empty() ? "" : out.run.Json().dump(2) + "\n";
  const std::string kalibr = r.kalibr.empty() ? "" : out.run.KalibrYaml();
  allan::PlotImages images;
  if (!r.plot.empty())
    images = allan::RenderAllanPlot(out.run.series, r.plot_title.empty()
                                                        ? out.run.source
                                                        : r.plot_title + " " + out.run.source);
  OutputSet files;  // renamed together: a failure or a signal leaves none of them
  if (!r.json.empty()) files.Add(r.json, json);
  if (!r.kalibr.empty()) files.Add(r.kalibr, kalibr);
  if (!r.plot.empty()) {
    files.Add(r.PlotSvg(), images.svg);
    files.Add(r.PlotPng(), images.png);
  }
  files.Commit();
  return out;
}

}  // namespace dtg::app

#include "dtg/allan/allan_run.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "dtg/allan/allan_json.h"
#include "dtg/allan/kalibr_imu.h"
#include "dtg/allan/rate_series.h"
#include "dtg/calibration_scale.h"
#include "dtg/error.h"
#include "dtg/json_util.h"

namespace dtg::allan {

namespace {

bool LooksLikeSqlite(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof head);
  return in.gcount() == 16 && std::string(head, 16) == std::string("SQLite format 3\0", 16);
}

// The checks of samples given in memory.
void ValidateSeries(const AllanRequest& r) {
  const SampleSeries& s = *r.series;
  if (!r.samples.empty())
    ThrowBadField("request.samples",
                  RequestField("samples") + " is a file or a series in memory, not both",
                  {"samples", r.samples, "", "", {}});
  if (!r.rate_hz)
    ThrowBadField("request.rate_hz",
                  RequestField("samples") + " as a series need " + RequestField("rate_hz") +
                      " (samples per second)",
                  {"rate_hz", "", kSeriesRateRange_hz.Text(), "Hz", {{"rate_hz", ""}}});
  CheckInRange("request.rate_hz", "rate_hz", *r.rate_hz, kSeriesRateRange_hz, "Hz");
  if (!r.session.empty())
    ThrowBadField("request.session",
                  RequestField("session") + " reads a session archive: " + RequestField("samples") +
                      " must be its path, not a series",
                  {"session", r.session, "", "", {}});
  if (!r.positions.empty())
    ThrowBadField("request.positions",
                  RequestField("positions") +
                      " select positions of a samples file or a session; a series has none",
                  {"positions", "", "", "", {}});
  if (!s.Jy_mA.empty() && s.Jy_mA.size() != s.Jx_mA.size())
    ThrowBadField("request.samples",
                  RequestField("samples") + ": Jx_mA has " + std::to_string(s.Jx_mA.size()) +
                      " samples, Jy_mA " + std::to_string(s.Jy_mA.size()),
                  {"samples", "", "", "mA", {}});
  for (const std::vector<double>* axis : {&s.Jx_mA, &s.Jy_mA})
    for (std::size_t i = 0; i < axis->size(); ++i)
      if (!std::isfinite((*axis)[i]))
        ThrowBadField(
            "samples.number",
            RequestField("samples") + "[" + std::to_string(i) + "] is not a finite number",
            {"samples", ValueText((*axis)[i]), "", "mA", {}});
}

}  // namespace

void AllanRequest::Validate() const {
  CheckOneOf("request.taus", "taus", taus, {"all", "octave", "decade"});
  CheckOneOf("request.unit", "unit", unit, {"mA", "deg/h"});
  if (series) {
    ValidateSeries(*this);
  } else {
    if (samples.empty())
      ThrowBadField("request.samples", RequestField("samples") + " is required",
                    {"samples", "", "", "", {}});
    if (rate_hz)
      ThrowBadField("request.rate_hz",
                    RequestField("rate_hz") +
                        " is for a series in memory: a file's rate comes "
                        "from its t_s",
                    {"rate_hz", ValueText(*rate_hz), "", "Hz", {}});
  }
  // Kalibr's noise is of rates: the series in deg/h.
  if (!kalibr.empty() && unit != "deg/h" && calibration.empty() && !calibration_json)
    ThrowBadField("request.kalibr",
                  RequestField("kalibr") + " writes rate noise: it needs the series in deg/h (" +
                      RequestField("calibration") + ", or " + RequestField("unit", "deg/h") +
                      " on a session)",
                  {"kalibr", kalibr, "", "", {{"calibration", ""}, {"unit", "deg/h"}}});
  // deg/h needs a K: the calibration given, else (a session only) its stored result.
  if (unit == "deg/h" && session.empty() && calibration.empty() && !calibration_json)
    ThrowBadField("allan.no-calibration",
                  RequestField("unit", "deg/h") + " on samples without a session needs " +
                      RequestField("calibration") + " (a result whose K gives deg/h)",
                  {"unit", unit, "", "", {{"calibration", ""}}});
}

TauSelection TauSelectionFromName(const std::string& taus) {
  if (taus == "all") return TauSelection::kAll;
  if (taus == "decade") return TauSelection::kDecade;
  CheckOneOf("request.taus", "taus", taus, {"all", "octave", "decade"});
  return TauSelection::kOctave;
}

nlohmann::ordered_json AllanRun::Json() const {
  return AllanJson(series, {source, taus, calibration_source});
}

std::vector<PooledSeries> AllanRun::Pooled() const { return PoolSeries(series); }

std::string AllanRun::KalibrYaml() const {
  return KalibrImuYaml(KalibrKeysOfAnalysis(Pooled(), source));
}

AllanInput ReadSamplesInput(const std::string& path, const std::vector<std::string>& positions,
                            const std::function<void(double)>& read) {
  if (LooksLikeSqlite(path))
    ThrowBadField(
        "request.session",
        path + " is a session archive: name the session (" + RequestField("session") + ")",
        {"session", "", "", "", {{"session", ""}}});
  AllanInput in;
  in.source = path;
  in.blocks = ReadSamplesCsv(path, [&](double f) {
    if (read) read(f);
  });
  if (positions.empty()) return in;
  std::vector<SampleBlock> kept;
  for (SampleBlock& b : in.blocks)
    if (std::find(positions.begin(), positions.end(), b.position) != positions.end())
      kept.push_back(std::move(b));
  for (const std::string& l : positions)
    if (std::none_of(kept.begin(), kept.end(),
                     [&](const SampleBlock& b) { return b.position == l; }))
      ThrowBadInput("samples.no-position", path + ": no samples of position '" + l + "'");
  in.blocks = std::move(kept);
  return in;
}

AllanInput SeriesInput(const SampleSeries& series, double rate_hz) {
  AllanInput in;
  in.source = "samples array";
  in.x_only = series.Jy_mA.empty();
  SampleBlock b;
  b.start = "array";
  b.position = "array";
  const std::size_t n = series.Jx_mA.size();
  b.t_s.reserve(n);
  for (std::size_t i = 0; i < n; ++i) b.t_s.push_back(static_cast<double>(i) / rate_hz);
  b.Jx_mA = series.Jx_mA;
  // One current: y repeats x, so the block is well formed; its series is not analysed.
  b.Jy_mA = in.x_only ? series.Jx_mA : series.Jy_mA;
  in.blocks.push_back(std::move(b));
  return in;
}

AllanRun RunAllan(AllanInput input, const AllanRequest& rq,
                  const std::function<void(std::size_t, std::size_t)>& progress) {
  AllanOptions options;
  options.taus = TauSelectionFromName(rq.taus);
  options.Validate();
  CheckOneOf("request.unit", "unit", rq.unit, {"mA", "deg/h"});
  // K: from the calibration given, else (deg/h asked) the session's stored result.
  AllanRun run;
  run.source = input.source;
  run.taus = rq.taus;
  std::optional<Eigen::Matrix2d> K;
  if (rq.calibration_json) {
    K = ScaleMatrixFromCalibration(*rq.calibration_json, rq.calibration_name, input.gyro);
    run.calibration_source = rq.calibration_name;
  } else if (!rq.calibration.empty()) {
    K = ScaleMatrixFromCalibration(
        ReadJsonFileOfKind(rq.calibration, "calibration", {"dtg-calibration/1"}), rq.calibration,
        input.gyro);
    run.calibration_source = rq.calibration;
  } else if (rq.unit == "deg/h") {
    if (!input.stored_result)
      ThrowBadField("allan.no-calibration",
                    input.from_session
                        ? input.source + ": the session has no stored calibration result; give " +
                              RequestField("calibration") + " (a result whose K gives deg/h)"
                        : RequestField("unit", "deg/h") + " on samples without a session needs " +
                              RequestField("calibration") + " (a result whose K gives deg/h)",
                    {"unit", rq.unit, "", "", {{"calibration", ""}}});
    const std::string name = input.source + " (stored result)";
    K = ScaleMatrixFromCalibration(ParseJsonText(*input.stored_result, name, "calibration"), name,
                                   input.gyro);
    run.calibration_source = name;
  }
  std::vector<RateSeries> rates = RateSeriesOf(input.blocks, K, input.source);
  input.blocks.clear();
  if (input.x_only)
    rates.erase(std::remove_if(rates.begin(), rates.end(),
                               [](const RateSeries& r) { return r.axis != "x"; }),
                rates.end());
  for (const RateSeries& r : rates) {
    run.series.push_back(AnalyseSeries(r, options, input.source));
    if (progress) progress(run.series.size(), rates.size());
  }
  return run;
}

}  // namespace dtg::allan

// The allan workflow's request and its analysis step, shared by the CLI and the Python module
// through dtg_app's entry (dtg/app/allan.h, which also reads a session's samples from the archive):
// raw samples in (a samples file, a session's samples, or a series in memory), the unit chosen
// (mA, or deg/h through K of a calibration result or of the session's stored result), every
// (start, position, axis) series analysed (allan_series.h) and the dtg-allan/1 document
// (allan_json.h). Never prints.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dtg/allan/allan_series.h"
#include "dtg/allan/pooled_series.h"
#include "dtg/request_checks.h"
#include "dtg/samples_csv.h"

namespace dtg::allan {

// The rate of a series given in memory, samples per second: (0, inf).
inline constexpr Range kSeriesRateRange_hz{0.0, std::numeric_limits<double>::infinity(), true,
                                           true};

// Currents sampled evenly, given in memory (Python's arrays): Jx_mA and Jy_mA of equal length, or
// Jy_mA empty for one current analysed as axis x alone.
struct SampleSeries {
  std::vector<double> Jx_mA, Jy_mA;
};

// Request fields (dtg/error.h): samples, session, rate_hz, positions, taus, calibration, unit,
// json, kalibr, plot.
struct AllanRequest {
  // The samples: a raw-samples CSV (start,position,t_s,Jx_mA,Jy_mA), or with `session` the
  // session archive holding them; or `series` in memory at `rate_hz` (named `samples` too).
  std::string samples;
  std::string session;
  std::optional<SampleSeries> series;
  std::optional<double> rate_hz;       // of `series` only: a file's rate comes from its t_s
  std::vector<std::string> positions;  // analyse only these position labels (file or session)
  std::string taus = "octave";         // all, octave, decade
  // A dtg-calibration/1 result whose K turns currents into deg/h: a file, or the document
  // itself (calibration_json, named calibration_name in messages).
  std::string calibration;
  std::optional<nlohmann::json> calibration_json;
  std::string calibration_name = "calibration";
  std::string unit = "mA";  // mA, or deg/h (K from the calibration, else the stored result)
  std::string json;         // write the dtg-allan/1 document here (empty: not written)
  // Write Kalibr's imu.yaml gyroscope keys (kalibr_imu.h) from the pooled curves here (empty: not
  // written); needs the series in deg/h (a calibration, or unit deg/h on a session).
  std::string kalibr;
  std::string plot;        // write the figure to PLOT.svg and PLOT.png (empty: not drawn)
  std::string plot_title;  // the figure's title before the source (empty: the source alone)

  // Every field and their combinations; throws dtg::Error (bad input, request.<field>;
  // `samples.number` for a sample of `series` that is not finite; `allan.no-calibration` for
  // deg/h on samples without a session and without a calibration). The entry calls it first,
  // then checks that no output is an input or another output (dtg_app's CheckOutputPaths, which
  // looks at the files themselves).
  void Validate() const;
  // The figure's files (empty without `plot`).
  std::string PlotSvg() const { return plot.empty() ? "" : plot + ".svg"; }
  std::string PlotPng() const { return plot.empty() ? "" : plot + ".png"; }
};

// Where the samples came from.
struct AllanInput {
  std::vector<SampleBlock> blocks;
  std::string source;                        // file, ARCHIVE:SESSION, or a caller's name
  std::string gyro;                          // the session's gyro serial ("" otherwise)
  std::optional<std::string> stored_result;  // the session's stored result (JSON text)
  bool from_session = false;
  bool x_only = false;  // one current: only the x series are analysed

  // A session's samples as dtg_app's ReadSessionSamples gives them.
  static AllanInput FromSession(std::vector<SampleBlock> blocks, std::string source,
                                std::string gyro, std::optional<std::string> stored_result) {
    return {std::move(blocks), std::move(source), std::move(gyro), std::move(stored_result), true};
  }
};

struct AllanRun {
  std::vector<AllanSeries> series;
  std::string source, taus, calibration_source;  // calibration_source "" for mA
  nlohmann::ordered_json Json() const;           // dtg-allan/1
  // The pools of the series that are one process (pooled_series.h).
  std::vector<PooledSeries> Pooled() const;
  // Kalibr's imu.yaml of the pools (kalibr_imu.h); throws as KalibrKeysOfAnalysis.
  std::string KalibrYaml() const;
};

// The tau selection of a name; throws dtg::Error (bad input, `request.taus`) for another.
TauSelection TauSelectionFromName(const std::string& taus);

// A raw-samples CSV, only the given position labels when any (each must have samples:
// `samples.no-position`). Refuses a session archive (`request.session`: name the session).
// `read` gets the fraction of the text read.
AllanInput ReadSamplesInput(const std::string& path, const std::vector<std::string>& positions,
                            const std::function<void(double)>& read = {});

// A series in memory as one block ("array", named "samples array"), sample i at i / rate_hz.
AllanInput SeriesInput(const SampleSeries& series, double rate_hz);

// The analysis step: `progress(done, total)` after each series. Throws dtg::Error:
// `allan.no-calibration` for deg/h without a K, and as ScaleMatrixFromCalibration, RateSeriesOf
// and AnalyseSeries do.
AllanRun RunAllan(AllanInput input, const AllanRequest& request,
                  const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace dtg::allan

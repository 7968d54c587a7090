// Measurements file `dtg-measurements/1` (docs/formats.md): one CSV row per (start, position) with
// the mean torquer currents measured there.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dtg/kinematic_stand.h"
#include "dtg/label.h"
#include "dtg/packed_optional.h"

namespace dtg {

// A DTG's torquer currents are tens of mA: a reading beyond 10 A is no torquer's (the limit of
// the measurements file and the raw-samples file, docs/formats.md).
inline constexpr double kMaxTorquerCurrent_mA = 1e4;

// One row. Names are shared Labels and the optional columns PackedOptionals (a NaN is "not
// given"), so that a row is 128 bytes, not the 272 of std::strings and std::optionals: the rows of
// a large file are most of what `solve` holds (docs/benchmarks.md, "Memory of solve").
struct MeasurementRow {
  Label gyro = DefaultGyro();
  Label start;     // turn-on id: rows of one start share one w0
  Label position;  // stand position label: rows of one label share one set of angles
  double theta_deg = 0.0;
  double phi_deg = 0.0;
  double base_azimuth_deg = 0.0;
  Eigen::Vector2d J_mA = Eigen::Vector2d::Zero();  // mean torquer currents
  PackedOptional<Eigen::Vector2d> sigma_J_mA;      // standard uncertainty of those means
  // Degrees of freedom of sigma_J when it was estimated from the samples (batch means: batches
  // - 1); absent: sigma_J is known (type B). The estimators pool such sigmas and use it in the
  // consistency gate and the coverage factor (dtg/estimators/consistency/).
  PackedOptional<double> sigma_dof;
  PackedOptional<long> samples;
  PackedOptional<double> duration_s;
  // The stand's locking repeatability at this visit, arcsec 1-sigma per angle per lock: a noise
  // term the estimators add to sigma_J from their own gyro model (dtg/estimators/noise_terms.h);
  // sigma_J itself is what the samples gave.
  PackedOptional<double> lock_repeatability_arcsec;
  PackedOptional<double> t_start_s;  // device time of the visit's first sample

  int line = 0;  // line in the source file, for messages; 0 when made in memory

  // "gyro", the name of a file without a gyro column: one text shared by every such row.
  static const Label& DefaultGyro();
};

struct MeasurementSet {
  std::string source;  // file name, for messages
  std::vector<MeasurementRow> rows;
};

// Reads and validates a measurements CSV. Rejects, with file:line:column and dtg::Error
// (bad input): empty or binary files, missing required columns, duplicate columns, ragged rows,
// non-numbers, NaN/inf, angles outside [-360, 360] deg, non-positive sigmas, only one of the two
// sigma columns, one position label with two different (theta, phi).
MeasurementSet ReadMeasurementsCsv(const std::string& path);
MeasurementSet ParseMeasurementsCsv(const std::string& text, const std::string& source);

// Writes the contract columns (sigma, samples, duration, lock repeatability and start-time
// columns when every row has them),
// atomically; values with 17 significant digits so that a round trip is exact.
std::string FormatMeasurementsCsv(const MeasurementSet& set, const std::string& comment = "");
void WriteMeasurementsCsv(const std::string& path, const MeasurementSet& set,
                          const std::string& comment = "");

// The position labels of a set, in order of first appearance.
std::vector<std::string> PositionLabels(const MeasurementSet& set);
// Each label once, with its set angles (a label has one angle pair: the reader checks it).
std::vector<StandStop> StandStopsOf(const MeasurementSet& set);

// Checks the cross-row rules (labels with one (theta, phi), sigmas on all rows or none) of a set
// made in memory; the reader applies it too.
void ValidateMeasurementSet(const MeasurementSet& set);

// One label, one stand position, over the rows added so far (of one set or of several): throws
// dtg::Error csv.label-angles (bad input) naming the row and where the label got other angles,
// "line N" within one source, "FILE:N" across sources. Sources are kept by pointer: they must
// outlive the check.
class LabelAngleCheck {
 public:
  void Add(const MeasurementRow& row, const std::string& source);

 private:
  struct Seen {
    double theta_deg, phi_deg;
    int line;
    const std::string* source;
  };
  std::map<std::string, Seen> seen_;
};

}  // namespace dtg

// Several measurement sets (files or archive sessions) as one set for one joint fit: the stand's
// positions are shared by label across them; each set's starts stay its own.
#pragma once

#include <string>
#include <vector>

#include "dtg/measurements.h"

namespace dtg {

struct NamedSet {
  std::string name;  // short name of the source, e.g. the file's stem or the session's name
  MeasurementSet set;
};

// One set: with a single source it is returned as it is. With several, every start becomes
// "NAME/START" (two sessions both call theirs s1), and a source without a gyro column (every row
// "gyro") has its gyro named NAME, so that different gyros are not merged; rows keep their line
// numbers and the merged source lists every source. Duplicate names are refused (bad input).
MeasurementSet MergeMeasurementSets(const std::vector<NamedSet>& sets);
// The same, taking the rows out of `sets` instead of copying them (no second copy of a large
// file's rows).
MeasurementSet MergeMeasurementSets(std::vector<NamedSet>&& sets);

// The stem of a path ("runs/gvk-17.csv" -> "gvk-17").
std::string SourceStem(const std::string& path);

}  // namespace dtg

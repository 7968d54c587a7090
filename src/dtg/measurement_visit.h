// A measurements row and the stand visit it was measured at (dtg/stand_visit.h), both ways, so that
// the simulators, the export and the estimators take the visit's fields from one place instead of
// copying start, label, angles and base azimuth one by one. MeasurementRow keeps its own columns
// (start, position, ...): it is the file's row, read and written by many.
#pragma once

#include <string>

#include "dtg/measurements.h"
#include "dtg/stand_visit.h"

namespace dtg {

// The visit a row was measured at: its start, position label, angles and base azimuth; dwell_s is
// the row's duration_s (0 when the file gives none) and settle_s 0: a measurements file does not
// record the settle time.
StandVisit VisitOf(const MeasurementRow& row);

// A row of gyro `gyro` measured at `visit`: start, position, angles and base azimuth from the
// visit. What was measured there (currents, sigmas, samples, duration) is the caller's. With
// `names`, the row's names are shared with the other rows made through it.
MeasurementRow RowAt(const StandVisit& visit, const std::string& gyro, LabelPool* names = nullptr);

}  // namespace dtg

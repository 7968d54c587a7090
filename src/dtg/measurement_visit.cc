#include "dtg/measurement_visit.h"

namespace dtg {

StandVisit VisitOf(const MeasurementRow& row) {
  StandVisit v;
  v.start_id = row.start;
  v.label = row.position;
  v.theta_deg = row.theta_deg;
  v.phi_deg = row.phi_deg;
  v.base_azimuth_deg = row.base_azimuth_deg;
  v.dwell_s = row.duration_s.value_or(0.0);
  return v;
}

MeasurementRow RowAt(const StandVisit& visit, const std::string& gyro, LabelPool* names) {
  MeasurementRow row;
  row.gyro = names ? (*names)(gyro) : Label(gyro);
  row.start = names ? (*names)(visit.start_id) : Label(visit.start_id);
  row.position = names ? (*names)(visit.label) : Label(visit.label);
  row.theta_deg = visit.theta_deg;
  row.phi_deg = visit.phi_deg;
  row.base_azimuth_deg = visit.base_azimuth_deg;
  return row;
}

}  // namespace dtg

#include "dtg/estimators/fitted_outputs.h"

namespace dtg {

std::vector<FittedOutput> FittedOutputs(CalibrationResult* r) {
  std::vector<FittedOutput> out;
  for (size_t gi = 0; gi < r->gyros.size(); ++gi) {
    GyroCalibration& g = r->gyros[gi];
    for (const ParameterInfo& info : kGyroParameterTable) {
      Estimate* e = g.parameters.Find(info);
      if (e && e->fitted) out.push_back({static_cast<int>(gi), info.name, e});
    }
    for (auto& [start, w0] : g.drift_deg_h)
      for (const ParameterInfo& info : kStartDriftTable)
        out.push_back(
            {static_cast<int>(gi), std::string(info.name) + "[" + start + "]", &w0[info.index]});
  }
  return out;
}

std::vector<double> FittedValues(const CalibrationResult& r) {
  std::vector<double> v;  // the order of FittedOutputs, without a copy of the result
  for (const GyroCalibration& g : r.gyros) {
    for (const ParameterInfo& info : kGyroParameterTable) {
      const Estimate* e = g.parameters.Find(info);
      if (e && e->fitted) v.push_back(e->value);
    }
    for (const auto& [start, w0] : g.drift_deg_h)
      for (const ParameterInfo& info : kStartDriftTable) v.push_back(w0[info.index].value);
  }
  return v;
}

}  // namespace dtg

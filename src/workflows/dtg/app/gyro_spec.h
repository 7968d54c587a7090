// A gyro specification (`dtg-gyro-spec/1` YAML, docs/formats.md): per parameter its nominal
// value and a symmetric tolerance, in the parameter's unit, giving the limits
// [nominal - tolerance, nominal + tolerance] the certificate decides against
// (dtg/report/decision_rule.h) and whose tolerances plan optimize scales its sigmas by
// (plan_optimize.h): here, below both. Parameters are the gyro parameters of the parameter table
// and the turn-on drifts w0x, w0y (checked for every start).
//
//   format: dtg-gyro-spec/1
//   name: GVK6 acceptance          # optional, shown on the certificate
//   parameters:
//     Kx: {nominal: 75.0, tolerance: 0.5}     # deg/h/mA
//     wgx: {nominal: 0.0, tolerance: 3.0}     # deg/h/g
#pragma once

#include <map>
#include <string>

namespace dtg::app {

struct SpecLimit {
  double nominal = 0.0, tolerance = 0.0;
  double low() const { return nominal - tolerance; }
  double high() const { return nominal + tolerance; }
};

struct GyroSpec {
  std::string source;  // the file
  std::string name;
  std::map<std::string, SpecLimit> limits;  // by contract parameter name
};

// Throws dtg::Error (bad input) with file:line:column: `spec.*` as the input-file reader and
// LoadConfigYaml do, `spec.format` (missing or other format), `spec.parameter` (a name that is
// not a gyro parameter or w0x/w0y), `spec.schema` (an unknown key, a missing nominal or
// tolerance, a value that is not a finite number, a negative tolerance).
GyroSpec ReadGyroSpec(const std::string& path);
GyroSpec ParseGyroSpec(const std::string& text, const std::string& source);

}  // namespace dtg::app

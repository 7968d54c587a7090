// A gyro specification (`dtg-gyro-spec/1` YAML, docs/formats.md): per parameter its nominal
// value and a symmetric tolerance, in the parameter's unit, giving the limits
// [nominal - tolerance, nominal + tolerance] the certificate decides against
// (dtg/report/decision_rule.h) and whose tolerances plan optimize scales its sigmas by
// (plan_optimize.h), and/or a plausible range [low, high] in the same unit: the values a gyro of
// this model can have at all (sign and magnitude), outside which a result is refused as a
// mistake of the set-up rather than decided (dtg/app/plausibility.h). Parameters are the gyro
// parameters of the parameter table and the turn-on drifts w0x, w0y (checked for every start).
//
//   format: dtg-gyro-spec/1
//   name: GVK6 acceptance          # optional, shown on the certificate
//   parameters:
//     Kx: {nominal: 75.0, tolerance: 0.5, plausible: [50, 100]}   # deg/h/mA
//     wgx: {nominal: 0.0, tolerance: 3.0}                         # deg/h/g
//     wkvx: {plausible: [-10, 10]}                                # no decision, plausibility only
#pragma once

#include <map>
#include <string>

namespace dtg::app {

struct SpecLimit {
  double nominal = 0.0, tolerance = 0.0;
  double low() const { return nominal - tolerance; }
  double high() const { return nominal + tolerance; }
};

// Closed; a bound may be infinite (`-.inf`, `.inf`: a sign only).
struct PlausibleRange {
  double low = 0.0, high = 0.0;
  bool Contains(double value) const { return value >= low && value <= high; }
};

struct GyroSpec {
  std::string source;  // the file
  std::string name;
  std::map<std::string, SpecLimit> limits;          // by contract parameter name
  std::map<std::string, PlausibleRange> plausible;  // by contract parameter name
};

// Throws dtg::Error (bad input) with file:line:column: `spec.*` as the input-file reader and
// LoadConfigYaml do, `spec.format` (missing or other format), `spec.parameter` (a name that is
// not a gyro parameter or w0x/w0y), `spec.schema` (an unknown key, an entry with neither
// {nominal, tolerance} nor plausible, a nominal without a tolerance or the reverse, a value that
// is not a finite number, a negative tolerance, a plausible range that is not two numbers
// [low, high] with low <= high (NaN refused, infinite bounds allowed), limits outside the
// plausible range).
GyroSpec ReadGyroSpec(const std::string& path);
GyroSpec ParseGyroSpec(const std::string& text, const std::string& source);

// ReadGyroSpec for a use that decides against the limits or scales by the tolerances (the
// certificate, plan optimize): a specification with plausible ranges only is `spec.no-limits`.
GyroSpec ReadGyroSpecWithLimits(const std::string& path);

}  // namespace dtg::app

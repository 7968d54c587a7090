// Strict number parsing for hand-edited files: the whole field must be a finite number.
#pragma once

#include <optional>
#include <string>

namespace dtg {

// Returns the value of `text` (surrounding blanks allowed) or nullopt when it is not entirely a
// finite decimal number. "nan", "inf", "1.5x", "", "1e400" are all rejected; subnormals
// ("4.9e-324") are numbers like any other, and a value below them reads as 0.
std::optional<double> ParseFiniteDouble(const std::string& text);
std::optional<long> ParseLong(const std::string& text);

// Shortest text that reads back to exactly `value` (round trip), e.g. "74.932", "1e-05".
std::string FormatDouble(double value);
// A float that YAML 1.1 (PyYAML, Kalibr) and 1.2 both read as a float: a decimal point in the
// mantissa and a signed exponent ("1.0e-05", "75.0"), still round-tripping exactly.
std::string YamlFloat(double v);

}  // namespace dtg

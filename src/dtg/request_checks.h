// The checks of request fields that every workflow's Validate() is made of, each throwing a
// neutral dtg::Error (bad input) with the field's facts, so that the CLI, Python and a web page
// word the same check in their own names (dtg/error.h). A range is written once, as a Range
// constant beside the option it bounds, and used by Validate, the front ends' help and tests.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "dtg/error.h"

namespace dtg {

// An interval of allowed values; an open end excludes its bound. NaN is in no range.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;
  bool Contains(double value) const;
  std::string Text() const;  // "[-90, 90]", "(0, 1)", "[0, 100)"
};

// A count of at least one (iterations, passes).
inline constexpr Range kCountRange{1.0, 1e9};

// Shortest text that reads back as `value` ("200", "0.001", "1e-12").
std::string ValueText(double value);

// "{@field}=V is outside R unit" (id, e.g. "request.lat_deg") unless range.Contains(value).
void CheckInRange(const std::string& id, const std::string& field, double value, const Range& range,
                  const std::string& unit);
// "{@field}='V' is not one of A, B, C" unless `value` is one of `allowed`.
void CheckOneOf(const std::string& id, const std::string& field, const std::string& value,
                std::initializer_list<const char*> allowed);
// "{@a} and {@b} exclude each other" when both are given.
void CheckExclusive(const std::string& id, const std::string& a, bool a_given, const std::string& b,
                    bool b_given);
// "{@field} needs N1 or N2" (each a field, with the value it needs) when `field` is given
// without any of them; the needed fields are the remedies.
void CheckNeeds(const std::string& id, const std::string& field, bool given,
                const std::vector<FieldRef>& needed, bool needed_given);

}  // namespace dtg

#include "dtg/request_checks.h"

#include <fmt/format.h>

#include <cmath>

#include "dtg/error.h"

namespace dtg {

bool Range::Contains(double value) const {
  if (std::isnan(value)) return false;
  const bool above = lo_open ? value > lo : value >= lo;
  const bool below = hi_open ? value < hi : value <= hi;
  return above && below;
}

std::string Range::Text() const {
  return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', ValueText(lo), ValueText(hi),
                     hi_open ? ')' : ']');
}

std::string ValueText(double value) { return fmt::format("{}", value); }

void CheckInRange(const std::string& id, const std::string& field, double value, const Range& range,
                  const std::string& unit) {
  if (range.Contains(value)) return;
  const std::string text = ValueText(value);
  ThrowBadField(id,
                RequestField(field) + "=" + text + " is outside " + range.Text() +
                    (unit.empty() ? "" : " " + unit),
                {field, text, range.Text(), unit, {}});
}

void CheckOneOf(const std::string& id, const std::string& field, const std::string& value,
                std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) {
    if (value == a) return;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  ThrowBadField(id, RequestField(field) + "='" + value + "' is not one of " + list,
                {field, value, list, "", {}});
}

void CheckExclusive(const std::string& id, const std::string& a, bool a_given, const std::string& b,
                    bool b_given) {
  if (!(a_given && b_given)) return;
  ThrowBadField(id, RequestField(a) + " and " + RequestField(b) + " exclude each other",
                {a, "", "", "", {}});
}

void CheckNeeds(const std::string& id, const std::string& field, bool given,
                const std::vector<FieldRef>& needed, bool needed_given) {
  if (!given || needed_given) return;
  std::string list;
  for (std::size_t i = 0; i < needed.size(); ++i)
    list += (i == 0                   ? ""
             : i + 1 == needed.size() ? " or "
                                      : ", ") +
            RequestField(needed[i].field, needed[i].value);
  ThrowBadField(id, RequestField(field) + " needs " + list, {field, "", "", "", needed});
}

}  // namespace dtg

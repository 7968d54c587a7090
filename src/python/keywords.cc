#include "keywords.h"

#include <pybind11/stl.h>  // Texts: a list of str into std::vector<std::string>

#include <algorithm>

#include "convert.h"
#include "dtg/error.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

// dtgcal.Error naming the keyword, the type it needs and the type it was given.
[[noreturn]] void WrongType(const py::handle& value, const std::string& name, const char* type) {
  const std::string given = py::str(py::type::of(value).attr("__name__")).cast<std::string>();
  ThrowBadField("request.type", RequestField(name) + " must be " + type + ", not " + given,
                {name, given, type, "", {}});
}

// The value as T, or WrongType.
template <typename T>
T As(const py::handle& value, const std::string& name, const char* type) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    WrongType(value, name, type);
  }
}

}  // namespace

Keywords& Keywords::Number(const char* name, double* target) {
  return Custom(name, [=](const py::handle& v) { *target = As<double>(v, name, "a number"); });
}

Keywords& Keywords::OptionalNumber(const char* name, std::optional<double>* target) {
  return Custom(name, [=](const py::handle& v) { *target = As<double>(v, name, "a number"); });
}

Keywords& Keywords::Integer(const char* name, int* target) {
  return Custom(name, [=](const py::handle& v) {
    if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v))
      WrongType(v, name, "an integer");
    *target = As<int>(v, name, "an integer");
  });
}

Keywords& Keywords::Integer(const char* name, long* target) {
  return Custom(name, [=](const py::handle& v) {
    if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v))
      WrongType(v, name, "an integer");
    *target = As<long>(v, name, "an integer");
  });
}

Keywords& Keywords::Flag(const char* name, bool* target) {
  return Custom(name, [=](const py::handle& v) {
    if (!py::isinstance<py::bool_>(v)) WrongType(v, name, "True or False");
    *target = v.cast<bool>();
  });
}

Keywords& Keywords::Text(const char* name, std::string* target) {
  return Custom(name, [=](const py::handle& v) {
    if (!py::isinstance<py::str>(v)) WrongType(v, name, "a str");
    *target = v.cast<std::string>();
  });
}

Keywords& Keywords::OptionalText(const char* name, std::optional<std::string>* target) {
  return Custom(name, [=](const py::handle& v) {
    if (!py::isinstance<py::str>(v)) WrongType(v, name, "a str");
    *target = v.cast<std::string>();
  });
}

Keywords& Keywords::Path(const char* name, std::string* target) {
  return Custom(name, [=](const py::handle& v) { *target = OptionalPath(v, name); });
}

Keywords& Keywords::Date(const char* name, std::string* target) {
  return Custom(name, [=](const py::handle& v) {
    const py::module_ datetime = py::module_::import("datetime");
    // A datetime is a date too, but carries a time of day the date would silently drop.
    if (py::isinstance(v, datetime.attr("date")) && !py::isinstance(v, datetime.attr("datetime")))
      *target = py::str(v.attr("isoformat")()).cast<std::string>();
    else if (py::isinstance<py::str>(v))
      *target = v.cast<std::string>();
    else
      WrongType(v, name, "a datetime.date or a str YYYY-MM-DD");
  });
}

Keywords& Keywords::Texts(const char* name, std::vector<std::string>* target) {
  return Custom(name, [=](const py::handle& v) {
    if (py::isinstance<py::str>(v)) {  // one name where a list is expected
      *target = {v.cast<std::string>()};
      return;
    }
    *target = As<std::vector<std::string>>(v, name, "a list of str");
  });
}

Keywords& Keywords::Numbers(const char* name, std::vector<double>* target) {
  return Custom(name, [=](const py::handle& v) {
    if (py::isinstance<py::str>(v)) WrongType(v, name, "a list of numbers");
    *target = As<std::vector<double>>(v, name, "a list of numbers");
  });
}

Keywords& Keywords::NamedNumbers(const char* name, std::map<std::string, double>* target) {
  return Custom(name, [=](const py::handle& v) {
    *target = As<std::map<std::string, double>>(v, name, "a dict of numbers by name");
  });
}

Keywords& Keywords::Unsigned(const char* name, std::uint64_t* target) {
  return Custom(name, [=](const py::handle& v) {
    if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v))
      WrongType(v, name, "an integer >= 0");
    *target = As<std::uint64_t>(v, name, "an integer >= 0");
  });
}

Keywords& Keywords::Custom(const char* name, std::function<void(const py::handle&)> set) {
  entries_.emplace_back(name, std::move(set));
  return *this;
}

void Keywords::Apply(const py::kwargs& kwargs) const {
  for (const auto& item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    const auto it = std::find_if(entries_.begin(), entries_.end(),
                                 [&](const auto& e) { return e.first == key; });
    if (it == entries_.end())
      throw py::type_error("unexpected keyword argument '" + key + "' (expected " + Names() + ")");
    if (!item.second.is_none()) it->second(item.second);
  }
}

std::string Keywords::Names() const {
  std::string out;
  for (const auto& e : entries_) out += (out.empty() ? "" : ", ") + e.first;
  return out;
}

}  // namespace dtg::python

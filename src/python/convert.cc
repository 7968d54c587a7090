#include "convert.h"

#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

#include "dtg/error.h"
#include "dtg/text_number.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

using ordered_json = nlohmann::ordered_json;

// A matrix: rows of numbers, all of one length (a covariance, K, Wn).
bool IsMatrix(const ordered_json& j) {
  if (!j.is_array() || j.empty()) return false;
  for (const ordered_json& row : j) {
    if (!row.is_array() || row.empty() || row.size() != j.front().size()) return false;
    for (const ordered_json& x : row)
      if (!x.is_number()) return false;
  }
  return true;
}

// A series: records of the same keys, each value a number, a str, a bool or a pair of numbers of
// one length in every record (an Allan curve's points).
bool IsSeries(const ordered_json& j) {
  if (!j.is_array() || j.empty() || !j.front().is_object()) return false;
  const ordered_json& first = j.front();
  for (const ordered_json& r : j) {
    if (!r.is_object() || r.size() != first.size()) return false;
    auto a = r.begin();
    for (auto b = first.begin(); b != first.end(); ++a, ++b) {
      if (a.key() != b.key() || a->type() != b->type()) {
        // Numbers are one column whether a record wrote 2 or 2.5.
        if (a.key() != b.key() || !a->is_number() || !b->is_number()) return false;
      }
      if (a->is_array()) {
        if (a->size() != b->size() || a->empty()) return false;
        for (const ordered_json& x : *a)
          if (!x.is_number()) return false;
      } else if (!a->is_number() && !a->is_string() && !a->is_boolean()) {
        return false;
      }
    }
  }
  return true;
}

py::array Matrix(const ordered_json& j) {
  const auto rows = static_cast<py::ssize_t>(j.size());
  const auto cols = static_cast<py::ssize_t>(j.front().size());
  py::array_t<double> out({rows, cols});
  auto m = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < rows; ++i)
    for (py::ssize_t k = 0; k < cols; ++k)
      m(i, k) = j[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)].get<double>();
  return std::move(out);
}

// The records as a dict of numpy columns: int64 where every value is an integer, float64 for
// other numbers, (N, k) float64 for pairs, bool, and str arrays.
py::dict Columns(const ordered_json& records) {
  const py::module_ np = py::module_::import("numpy");
  py::dict out;
  for (const auto& [key, first] : records.front().items()) {
    py::list values;
    bool integers = true;
    for (const ordered_json& r : records) {
      const ordered_json& v = r[key];
      integers = integers && (v.is_number_integer() || v.is_number_unsigned());
      if (v.is_array()) {
        py::list row;
        for (const ordered_json& x : v) row.append(x.get<double>());
        values.append(row);
      } else if (v.is_number()) {
        values.append(v.get<double>());
      } else if (v.is_boolean()) {
        values.append(v.get<bool>());
      } else {
        values.append(v.get<std::string>());
      }
    }
    const char* dtype = first.is_string()    ? "str"
                        : first.is_boolean() ? "bool"
                        : integers           ? "int64"
                                             : "float64";
    out[py::str(key)] = np.attr("array")(values, py::arg("dtype") = dtype);
  }
  return out;
}

py::object Convert(const ordered_json& j, bool numpy);

py::object ConvertMember(const std::string& key, const ordered_json& value, bool numpy) {
  if (numpy && key == "dof" && value.is_string() && value.get<std::string>() == "inf")
    return py::float_(std::numeric_limits<double>::infinity());
  if (numpy && key == "points" && IsSeries(value)) return Columns(value);
  return Convert(value, numpy);
}

py::object Convert(const ordered_json& j, bool numpy) {
  switch (j.type()) {
    case ordered_json::value_t::object: {
      py::dict d;
      for (const auto& [key, value] : j.items()) d[py::str(key)] = ConvertMember(key, value, numpy);
      return std::move(d);
    }
    case ordered_json::value_t::array: {
      if (numpy && IsMatrix(j)) return Matrix(j);
      py::list l;
      for (const auto& value : j) l.append(Convert(value, numpy));
      return std::move(l);
    }
    case ordered_json::value_t::string:
      return py::str(j.get<std::string>());
    case ordered_json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case ordered_json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case ordered_json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case ordered_json::value_t::number_float:
      return py::float_(j.get<double>());
    default:
      return py::none();
  }
}

std::string TypeName(const py::handle& h) {
  return py::str(py::type::of(h).attr("__name__")).cast<std::string>();
}

ordered_json Plain(const py::handle& h, const char* what);

// A dict of columns (Columns' inverse): one record per row.
ordered_json Records(const py::dict& columns, const char* what) {
  std::vector<std::pair<std::string, py::list>> lists;
  std::size_t rows = 0;
  for (const auto& [key, value] : columns) {
    py::list l = py::hasattr(value, "tolist") ? py::list(value.attr("tolist")())
                                              : py::list(py::reinterpret_borrow<py::object>(value));
    if (!lists.empty() && l.size() != rows)
      ThrowBadInput("python.argument", std::string(what) +
                                           ": the columns of points differ in "
                                           "length");
    rows = l.size();
    lists.emplace_back(py::str(key).cast<std::string>(), l);
  }
  ordered_json out = ordered_json::array();
  for (std::size_t i = 0; i < rows; ++i) {
    ordered_json r = ordered_json::object();
    for (const auto& [key, l] : lists) r[key] = Plain(l[i], what);
    out.push_back(r);
  }
  return out;
}

ordered_json Plain(const py::handle& h, const char* what) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) {
    try {
      return h.cast<std::int64_t>();
    } catch (const py::cast_error&) {
      return h.cast<std::uint64_t>();
    }
  }
  if (py::isinstance<py::float_>(h)) {
    const double v = h.cast<double>();
    if (std::isfinite(v)) return v;
    return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";  // as the documents write dof
  }
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::isinstance<py::dict>(h)) {
    ordered_json out = ordered_json::object();
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(h)) {
      const std::string k = py::str(key).cast<std::string>();
      out[k] = k == "points" && py::isinstance<py::dict>(value)
                   ? Records(py::reinterpret_borrow<py::dict>(value), what)
                   : Plain(value, what);
    }
    return out;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    ordered_json out = ordered_json::array();
    for (const py::handle v : h) out.push_back(Plain(v, what));
    return out;
  }
  // numpy arrays and scalars: their Python values.
  if (py::hasattr(h, "tolist")) return Plain(h.attr("tolist")(), what);
  throw py::type_error(std::string(what) + ": not JSON serialisable: " + TypeName(h));
}

}  // namespace

py::object ToPython(const nlohmann::ordered_json& j) { return Convert(j, true); }

py::object PlainPython(const nlohmann::ordered_json& j) { return Convert(j, false); }

nlohmann::ordered_json DocumentOf(const py::handle& object, const char* what) {
  return Plain(object, what);
}

namespace {

bool IsPath(const py::handle& h) {
  return py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__");
}

std::string PathText(const py::handle& h) {
  return py::str(py::module_::import("os").attr("fspath")(h)).cast<std::string>();
}

}  // namespace

std::optional<std::string> PathOrText(const py::handle& input, const char* what,
                                      std::string* text) {
  if (IsPath(input)) return PathText(input);
  if (!py::isinstance<py::dict>(input))
    ThrowBadInput("python.argument", std::string(what) + ": expected a file path or a dict, got " +
                                         py::str(py::type::of(input)).cast<std::string>());
  // numpy arrays and scalars, math.inf and point columns become the document's own values.
  *text = DocumentOf(input, what).dump();
  return std::nullopt;
}

namespace {

void EmitYaml(const nlohmann::ordered_json& j, int indent, std::string* out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const bool object = j.is_object() && !j.empty();
  const bool array = j.is_array() && !j.empty();
  if (!object && !array) {
    *out += j.dump() + "\n";  // a scalar, {} or []
    return;
  }
  for (const auto& [key, value] : j.items()) {
    *out += pad + (object ? nlohmann::ordered_json(key).dump() + ":" : std::string("-"));
    if ((value.is_object() || value.is_array()) && !value.empty()) {
      *out += "\n";
      EmitYaml(value, indent + 2, out);
    } else {
      *out += " ";
      EmitYaml(value, 0, out);
    }
  }
}

}  // namespace

std::string BlockYaml(const std::string& json_text) {
  std::string out;
  EmitYaml(nlohmann::ordered_json::parse(json_text), 0, &out);
  return out;
}

std::string OptionalPath(const py::handle& path, const char* what) {
  if (path.is_none()) return "";
  if (!IsPath(path)) ThrowBadInput("python.argument", std::string(what) + ": expected a file path");
  return PathText(path);
}

py::dict CsvColumns(const std::string& csv_text) {
  std::istringstream in(csv_text);
  std::string line;
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> cells;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream s(l);
    while (std::getline(s, cell, ',')) out.push_back(cell);
    if (!l.empty() && l.back() == ',') out.emplace_back();
    return out;
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (names.empty()) {
      names = split(line);
      cells.resize(names.size());
      continue;
    }
    const std::vector<std::string> row = split(line);
    for (std::size_t c = 0; c < names.size(); ++c) cells[c].push_back(c < row.size() ? row[c] : "");
  }
  py::dict out;
  const py::module_ np = py::module_::import("numpy");
  for (std::size_t c = 0; c < names.size(); ++c) {
    std::vector<double> numbers;
    bool any = false;  // a column of empty cells stays text
    for (const std::string& cell : cells[c]) {
      const std::optional<double> v =
          cell.empty() ? std::optional<double>(std::nan("")) : ParseFiniteDouble(cell);
      if (!v) break;
      any = any || !cell.empty();
      numbers.push_back(*v);
    }
    if (any && numbers.size() == cells[c].size()) {
      out[py::str(names[c])] =
          py::array_t<double>(static_cast<py::ssize_t>(numbers.size()), numbers.data());
    } else {
      py::list l;
      for (const std::string& cell : cells[c]) l.append(py::str(cell));
      out[py::str(names[c])] = np.attr("array")(l, py::arg("dtype") = "str");
    }
  }
  return out;
}

std::string ColumnsCsv(const py::dict& columns, const char* what) {
  const py::module_ np = py::module_::import("numpy");
  std::vector<std::string> names;
  // Each column once as C++ values: numbers as doubles, anything else as its str().
  std::vector<std::vector<double>> numbers;
  std::vector<std::vector<std::string>> texts;
  std::vector<bool> numeric;
  py::ssize_t rows = -1;
  for (const auto& [key, value] : columns) {
    names.push_back(py::str(key).cast<std::string>());
    py::array a = np.attr("asarray")(value);
    if (a.ndim() != 1)
      ThrowBadInput("python.columns",
                    std::string(what) + ": column " + names.back() + " is not one-dimensional");
    if (rows >= 0 && a.shape(0) != rows)
      ThrowBadInput("python.columns", std::string(what) + ": column " + names.back() + " has " +
                                          std::to_string(a.shape(0)) + " values, the first " +
                                          std::to_string(rows));
    rows = a.shape(0);
    const char kind = a.dtype().kind();
    numbers.emplace_back();
    texts.emplace_back();
    numeric.push_back(kind == 'f' || kind == 'i' || kind == 'u');
    if (numeric.back()) {
      numbers.back() = a.attr("astype")("float64").attr("tolist")().cast<std::vector<double>>();
    } else {
      for (const py::handle v : a.attr("tolist")().cast<py::list>())
        texts.back().push_back(py::str(v).cast<std::string>());
    }
  }
  std::string text;
  for (std::size_t c = 0; c < names.size(); ++c) text += (c ? "," : "") + names[c];
  text += "\n";
  char buf[40];
  for (py::ssize_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (c) text += ",";
      if (numeric[c]) {
        std::snprintf(buf, sizeof buf, "%.17g", numbers[c][static_cast<std::size_t>(r)]);
        text += buf;
      } else {
        text += texts[c][static_cast<std::size_t>(r)];
      }
    }
    text += "\n";
  }
  return text;
}

}  // namespace dtg::python

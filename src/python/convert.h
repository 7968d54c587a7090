// Conversions shared by the bindings: JSON documents to and from Python objects, inputs given as
// a file path or as a Python object, and CSV text to a dict of numpy columns.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace dtg::python {

// A JSON document as Python: dict (key order kept), list, str, float, int, bool, None, with
// numpy where Python users compute (docs/python.md, Conventions): a matrix (rows of numbers of
// one length: a covariance, K) as a 2-D float64 array, a series (`points`: records of the same
// keys, an Allan curve) as a dict of numpy columns, and an infinite `dof` ("inf" in JSON) as
// math.inf.
pybind11::object ToPython(const nlohmann::ordered_json& j);
// The same as plain Python, as json.load gives it (dtgcal.as_document).
pybind11::object PlainPython(const nlohmann::ordered_json& j);
// The inverse of ToPython: a result as Python holds it (numpy arrays and scalars, math.inf, point
// columns) back to its JSON document; `what` names the argument in errors (a TypeError for a
// value no document has).
nlohmann::ordered_json DocumentOf(const pybind11::handle& object, const char* what);

// An input that is a file path (str or os.PathLike) or a Python object (dict): the path, or
// nullopt with `*text` set to the object's document (DocumentOf) as JSON text, which the JSON
// readers take as it is and the YAML readers as BlockYaml(text), so that a dict goes through the
// same validation as a file. `what` names the argument in errors.
std::optional<std::string> PathOrText(const pybind11::handle& input, const char* what,
                                      std::string* text);
// JSON text as block-style YAML (the YAML readers refuse deeply nested flow collections, which
// is all JSON has): "key: value" lines and "- item" lists, strings in JSON's double quotes.
std::string BlockYaml(const std::string& json_text);
// A path argument (str or os.PathLike), or "" for None.
std::string OptionalPath(const pybind11::handle& path, const char* what);

// CSV text (a header row naming the columns, '#' comment lines; no quoted cells, which the
// files given here never have) as a dict of numpy arrays: a column whose every value is a
// number or empty becomes float64 (empty: nan, e.g. a failed trial's error), any other a numpy
// str array.
pybind11::dict CsvColumns(const std::string& csv_text);

// The inverse for a dict of columns (numpy arrays or sequences of one length): CSV text with
// numbers written to 17 significant digits, so that a round trip is exact.
std::string ColumnsCsv(const pybind11::dict& columns, const char* what);

}  // namespace dtg::python

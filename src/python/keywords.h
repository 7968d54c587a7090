// Python keyword arguments into a workflow's request (dtg/app/*.h): one table per request names
// each keyword once with the request field it fills (PoseLib's update_*_options habit), so that a
// binding takes **kwargs instead of twenty loose parameters and a keyword is spelled as the
// request field the library's errors name. An unknown keyword is a TypeError listing the known
// ones; a value of the wrong type is dtgcal.Error (bad input, request.type) naming the keyword.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dtg::python {

class Keywords {
 public:
  Keywords& Number(const char* name, double* target);
  Keywords& OptionalNumber(const char* name, std::optional<double>* target);
  Keywords& Integer(const char* name, int* target);
  Keywords& Integer(const char* name, long* target);
  Keywords& Flag(const char* name, bool* target);
  Keywords& Text(const char* name, std::string* target);
  Keywords& OptionalText(const char* name, std::optional<std::string>* target);
  Keywords& Path(const char* name, std::string* target);  // str or os.PathLike; None: ""
  // A calendar date: a datetime.date, or its text "YYYY-MM-DD" (the request checks the date).
  Keywords& Date(const char* name, std::string* target);
  Keywords& Texts(const char* name, std::vector<std::string>* target);
  Keywords& Numbers(const char* name, std::vector<double>* target);  // a list of numbers
  // A dict of numbers by name ({"Kx": 0.01}).
  Keywords& NamedNumbers(const char* name, std::map<std::string, double>* target);
  Keywords& Unsigned(const char* name, std::uint64_t* target);  // a seed
  // A keyword whose value the binding converts itself (a file or a dict, ...).
  Keywords& Custom(const char* name, std::function<void(const pybind11::handle&)> set);

  // Applies every keyword of `kwargs`; a keyword given as None leaves its field at the default.
  void Apply(const pybind11::kwargs& kwargs) const;
  // "a, b, c": the keywords, for docstrings and the TypeError.
  std::string Names() const;

 private:
  std::vector<std::pair<std::string, std::function<void(const pybind11::handle&)>>> entries_;
};

}  // namespace dtg::python

// How the command line words the libraries' neutral errors (dtg/error.h): a request field is the
// option that fills it. The rule is the field's name with '-' for '_' ("consistency_alpha" is
// --consistency-alpha); field_flags.cc lists the exceptions, per command where one differs.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "dtg/error.h"

namespace dtg::cli {

// The option for `ref.field` in `command` ("--lat"), with the value when the reference has one
// ("--method joint"; a switch on, value "true": "--allow-unobservable"; off: "without
// --estimate-passport").
std::string FlagOf(const std::string& command, const FieldRef& ref);

// The options given on the command line, each with a value it was given ("--passport",
// "spec.yaml"), so that a reader's reference to the input that named a file (dtg::InputField) is
// spelled as that option. main() records them once parsed; FlagOf of an InputField is the first
// option given that path, else "the input".
void RecordGivenValues(std::vector<std::pair<std::string, std::string>> option_values);

// The error's message in the command line's words.
std::string CliMessage(const std::string& command, const Error& error);

}  // namespace dtg::cli

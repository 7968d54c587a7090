// How the command line words the libraries' neutral errors (dtg/error.h): a request field is the
// option that fills it. The rule is the field's name with '-' for '_' ("consistency_alpha" is
// --consistency-alpha); field_flags.cc lists the exceptions, per command where one differs.
#pragma once

#include <string>

#include "dtg/error.h"

namespace dtg::cli {

// The option for `ref.field` in `command` ("--lat"), with the value when the reference has one
// ("--method joint"; a switch on, value "true": "--allow-unobservable"; off: "without
// --estimate-passport").
std::string FlagOf(const std::string& command, const FieldRef& ref);

// The error's message in the command line's words.
std::string CliMessage(const std::string& command, const Error& error);

}  // namespace dtg::cli

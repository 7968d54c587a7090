// The test plan of a new session: a plan file, or the shipped eight-position plan.
#pragma once

#include <string>

namespace dtg::app {

// The text of `plan_file`, or when it is empty the shipped plans/eight-position.yaml
// (FindShippedData), else the copy of it embedded at build time. `source` receives the path read
// or "embedded eight-position plan". Throws dtg::Error (bad input, "plan.open") when `plan_file`
// cannot be opened.
std::string LoadPlanText(const std::string& plan_file, std::string* source);

}  // namespace dtg::app

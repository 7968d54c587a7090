#include "dtg/app/plan_source.h"

#include <fstream>
#include <sstream>

#include "dtg/app/shipped_data.h"
#include "dtg/error.h"

namespace dtg::app {

extern const char* const kEmbeddedEightPositionPlan;  // embedded_plan.cc (src/CMakeLists.txt)

std::string LoadPlanText(const std::string& plan_file, std::string* source) {
  const std::string path =
      plan_file.empty() ? FindShippedData("plans/eight-position.yaml") : plan_file;
  if (!path.empty()) {
    std::ifstream in(path);
    if (in) {
      std::stringstream text;
      text << in.rdbuf();
      *source = path;
      return text.str();
    }
  }
  if (!plan_file.empty()) ThrowBadInput("plan.open", plan_file + ": cannot open the plan file");
  *source = "embedded eight-position plan";
  return kEmbeddedEightPositionPlan;
}

}  // namespace dtg::app

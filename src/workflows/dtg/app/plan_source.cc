#include "dtg/app/plan_source.h"

#include "dtg/app/shipped_data.h"
#include "dtg/error.h"
#include "dtg/input_file.h"

namespace dtg::app {

extern const char* const kEmbeddedEightPositionPlan;  // embedded_plan.cc (src/CMakeLists.txt)

std::string LoadPlanText(const std::string& plan_file, std::string* source) {
  const std::string path =
      plan_file.empty() ? FindShippedData("plans/eight-position.yaml") : plan_file;
  if (!path.empty()) {
    std::string text = ReadInputFile(path, kPlanInput);
    *source = path;
    return text;
  }
  *source = "embedded eight-position plan";
  return kEmbeddedEightPositionPlan;
}

}  // namespace dtg::app

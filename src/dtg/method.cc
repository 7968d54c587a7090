#include "dtg/method.h"

namespace dtg {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kAnalytic:
      return "analytic";
    case Method::kIterative:
      return "iterative";
    case Method::kJoint:
      return "joint";
  }
  return "analytic";
}

std::optional<Method> MethodFromName(std::string_view name) {
  for (Method m : {Method::kAnalytic, Method::kIterative, Method::kJoint})
    if (name == MethodName(m)) return m;
  return std::nullopt;
}

}  // namespace dtg

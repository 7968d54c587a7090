// The calibration methods of the contract (docs/physics.md): the seed's analytic and iterative
// solutions of the eight-position test, and the joint least-squares fit. One enum for the
// estimators, the result (dtg/calibration.h) and every front end; the names are the contract's.
#pragma once

#include <optional>
#include <string_view>

namespace dtg {

enum class Method { kAnalytic, kIterative, kJoint };

// "analytic", "iterative", "joint".
const char* MethodName(Method method);
// The method of a contract name; nullopt for any other text.
std::optional<Method> MethodFromName(std::string_view name);

}  // namespace dtg

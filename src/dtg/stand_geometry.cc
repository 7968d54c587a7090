#include "dtg/stand_geometry.h"

#include <algorithm>
#include <cmath>

#include "dtg/error.h"
#include "dtg/text_number.h"

namespace dtg {

std::string ToString(const PositionCode& code) {
  return "xi=" + std::to_string(code.xi_index) + " z=" + std::to_string(code.z_index);
}

bool OnStandGrid(double angle_deg) {
  const double steps = angle_deg / kIndexStep_deg;
  return std::isfinite(angle_deg) && std::abs(steps - std::round(steps)) <= 1e-9;
}

namespace {
// Nearest index, refusing angles off the 45 deg grid (the Geneva drive cannot stop there).
int IndexOf(double angle_deg, const char* what) {
  const double nearest = std::round(angle_deg / kIndexStep_deg);
  if (!OnStandGrid(angle_deg))
    ThrowBadInput("plan.angle-off-grid", std::string(what) + " = " + FormatDouble(angle_deg) +
                                             " deg is not a multiple of 45 deg: the stand's "
                                             "Geneva drive only stops every 45 deg");
  return static_cast<int>(nearest);
}
}  // namespace

int XiIndexOfTheta(double theta_deg) {
  const int index = IndexOf(theta_deg, "theta_deg");
  if (index < kXiIndexMin || index > kXiIndexMax)
    ThrowBadInput("plan.theta-range", "theta_deg = " + FormatDouble(theta_deg) +
                                          " deg lies outside the frame's range of +-165 deg");
  return index;
}

int ZIndexOfPhi(double phi_deg) {
  const int index = IndexOf(phi_deg, "phi_deg");
  return ((index % kZIndexCount) + kZIndexCount) % kZIndexCount;
}

int ZSteps(int from, int to) {
  const int d = ((to - from) % kZIndexCount + kZIndexCount) % kZIndexCount;
  return std::min(d, kZIndexCount - d);
}

}  // namespace dtg

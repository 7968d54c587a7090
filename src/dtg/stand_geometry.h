// The two-axis stand's geometry as plans, the sequencer and plan search see it (docs/physics.md
// sections 2 and 6): a frame turning about the horizontal axis xi (angle theta) and a platform
// turning about its own axis z (angle phi), each indexed and locked by a Geneva drive in steps of
// 45 deg and read back by microswitches as a position code. Here, below the hardware module and
// the plan search, so that both use one definition.
//
// Index convention: angle_deg = 45 * index. The frame index lies in [-3, 3] (range +-165 deg);
// the platform index in [0, 7] (phi = 0, 45, ..., 315 deg; the platform turns without a stop).
#pragma once

#include <string>

namespace dtg {

constexpr double kIndexStep_deg = 45.0;
constexpr int kXiIndexMin = -3, kXiIndexMax = 3;
constexpr int kZIndexCount = 8;

// Microswitch reading of both axes.
struct PositionCode {
  int xi_index = 0;
  int z_index = 0;
  bool operator==(const PositionCode& o) const {
    return xi_index == o.xi_index && z_index == o.z_index;
  }
  bool operator!=(const PositionCode& o) const { return !(*this == o); }
};
std::string ToString(const PositionCode& code);  // "xi=2 z=4"

// True when the Geneva drive can stop at `angle_deg` (a finite multiple of 45 deg).
bool OnStandGrid(double angle_deg);

// Index of a plan angle; throws dtg::Error (bad input, plan.angle-off-grid, plan.theta-range)
// when the angle is not a multiple of 45 deg or lies outside the axis range.
int XiIndexOfTheta(double theta_deg);
int ZIndexOfPhi(double phi_deg);

// Platform steps between two z indices on the 8-slot circle (0..4): the shorter way round.
int ZSteps(int from, int to);

}  // namespace dtg

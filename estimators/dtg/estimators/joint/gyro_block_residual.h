// Measurement terms of the joint fit read from one parameter block per gyro. The per-row and
// per-start residuals (current_residual.h, start_gls_residual.h) take a gyro's scale [4],
// gdrift [4], wh [1] and one start's w0 [2] as four blocks, then their angle blocks; this adapter
// reads the four from the gyro's single block [scale | gdrift | wh if fitted | w0 of every start]
// and can stack several terms of one gyro (without a robust loss: the loss acts on a residual
// block's whole norm) into one residual block over the union of their angle blocks.
//
// Why: with one block per gyro every measurement touches exactly one gyro block, so Ceres' Schur
// solver eliminates each gyro whole (its parameters and drifts, a small dense solve) and only the
// shared passport angles are left in the reduced system; stacking a gyro's rows makes one
// residual block per gyro instead of one per row, which is most of Ceres' per-block overhead in a
// fit over thousands of gyros (docs/benchmarks.md). The sum of squares is the same.
#pragma once

#include <ceres/cost_function.h>

#include <memory>
#include <vector>

namespace dtg {

struct GyroBlockLayout {
  int size = 0;        // doubles in the gyro's block
  int wh_offset = -1;  // -1: wh held (read from `held_wh`, not differentiated)
  int w0_begin = 0;    // start s's w0 at w0_begin + 2 s
  const double* held_wh = nullptr;
};

struct GyroTerm {
  std::unique_ptr<ceres::CostFunction> inner;  // blocks: scale, gdrift, wh, w0, angles...
  int start = 0;
  // Each inner angle block's index among the residual's angle blocks; empty: in order, 0, 1, ...
  std::vector<int> angle_slots;
};

class GyroBlockResidual : public ceres::CostFunction {
 public:
  // Parameter blocks: the gyro's block, then `angle_blocks` angle blocks [3].
  GyroBlockResidual(std::vector<GyroTerm> terms, const GyroBlockLayout& layout, int angle_blocks);
  bool Evaluate(double const* const* p, double* residual, double** jac) const override;

 private:
  std::vector<GyroTerm> terms_;
  GyroBlockLayout layout_;
};

}  // namespace dtg

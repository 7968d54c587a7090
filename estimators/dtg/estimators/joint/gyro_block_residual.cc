#include "dtg/estimators/joint/gyro_block_residual.h"

#include <algorithm>
#include <array>

#include "dtg/dtg_model.h"

namespace dtg {

namespace {
// The inner blocks that live in the gyro's block, and their sizes.
constexpr int kInGyro = 4;
constexpr std::array<int, kInGyro> kInnerSize = {kScaleSize, kGDriftSize, 1, kStartDriftSize};
constexpr int kInnerGyroColumns = kScaleSize + kGDriftSize + 1 + kStartDriftSize;
}  // namespace

GyroBlockResidual::GyroBlockResidual(std::vector<GyroTerm> terms, const GyroBlockLayout& layout,
                                     int angle_blocks)
    : terms_(std::move(terms)), layout_(layout) {
  int m = 0;
  for (const GyroTerm& t : terms_) m += t.inner->num_residuals();
  set_num_residuals(m);
  mutable_parameter_block_sizes()->push_back(layout.size);
  for (int k = 0; k < angle_blocks; ++k) mutable_parameter_block_sizes()->push_back(kAngleSize);
}

bool GyroBlockResidual::Evaluate(double const* const* p, double* residual, double** jac) const {
  const int m_all = num_residuals();
  const int n = layout_.size;
  const int n_angles = static_cast<int>(parameter_block_sizes().size()) - 1;
  if (jac) {
    if (jac[0]) std::fill(jac[0], jac[0] + static_cast<size_t>(m_all) * n, 0.0);
    for (int a = 0; a < n_angles; ++a)
      if (jac[1 + a]) std::fill(jac[1 + a], jac[1 + a] + m_all * kAngleSize, 0.0);
  }
  // Per term: pointers into the gyro block, and Jacobian buffers (the term's rows only) that are
  // then copied into the stacked blocks.
  thread_local std::vector<const double*> ip;
  thread_local std::vector<double*> ij;
  thread_local std::vector<double> gyro_buffer, angle_buffer;
  const double* g = p[0];
  int row0 = 0;
  for (const GyroTerm& t : terms_) {
    const int m = t.inner->num_residuals();
    const int n_inner_angles = static_cast<int>(t.inner->parameter_block_sizes().size()) - kInGyro;
    auto slot = [&](int k) { return t.angle_slots.empty() ? k : t.angle_slots[k]; };
    ip.assign(kInGyro + n_inner_angles, nullptr);
    ip[0] = g;
    ip[1] = g + kScaleSize;
    ip[2] = layout_.wh_offset >= 0 ? g + layout_.wh_offset : layout_.held_wh;
    ip[3] = g + layout_.w0_begin + kStartDriftSize * t.start;
    for (int k = 0; k < n_inner_angles; ++k) ip[kInGyro + k] = p[1 + slot(k)];
    if (!jac) {
      if (!t.inner->Evaluate(ip.data(), residual + row0, nullptr)) return false;
      row0 += m;
      continue;
    }
    ij.assign(kInGyro + n_inner_angles, nullptr);
    gyro_buffer.resize(static_cast<size_t>(m) * kInnerGyroColumns);
    angle_buffer.resize(static_cast<size_t>(m) * kAngleSize * n_inner_angles);
    if (jac[0]) {
      double* at = gyro_buffer.data();
      for (int k = 0; k < kInGyro; ++k) {
        ij[k] = at;
        at += static_cast<size_t>(m) * kInnerSize[k];
      }
      if (layout_.wh_offset < 0) ij[2] = nullptr;  // held: not a parameter
    }
    for (int k = 0; k < n_inner_angles; ++k)
      if (jac[1 + slot(k)])
        ij[kInGyro + k] = angle_buffer.data() + static_cast<size_t>(m) * kAngleSize * k;
    if (!t.inner->Evaluate(ip.data(), residual + row0, ij.data())) return false;
    const std::array<int, kInGyro> offset = {0, kScaleSize, layout_.wh_offset,
                                             layout_.w0_begin + kStartDriftSize * t.start};
    for (int k = 0; k < kInGyro; ++k) {
      if (!ij[k]) continue;
      for (int i = 0; i < m; ++i)
        std::copy(ij[k] + i * kInnerSize[k], ij[k] + (i + 1) * kInnerSize[k],
                  jac[0] + static_cast<size_t>(row0 + i) * n + offset[k]);
    }
    for (int k = 0; k < n_inner_angles; ++k) {
      if (!ij[kInGyro + k]) continue;
      std::copy(ij[kInGyro + k], ij[kInGyro + k] + m * kAngleSize,
                jac[1 + slot(k)] + row0 * kAngleSize);
    }
    row0 += m;
  }
  return true;
}

}  // namespace dtg

#include "dtg/estimators/joint/problem_jacobian.h"

#include <ceres/cost_function.h>

#include <unordered_map>

namespace dtg {

bool EvaluateSparseJacobian(const ceres::Problem& problem,
                            const std::vector<ceres::ResidualBlockId>& residual_blocks,
                            const std::vector<double*>& variable_blocks, double* cost,
                            ceres::CRSMatrix* jacobian) {
  std::unordered_map<const double*, int> column_of;
  int columns = 0;
  for (double* b : variable_blocks) {
    if (problem.HasManifold(b)) return false;
    column_of[b] = columns;
    columns += problem.ParameterBlockSize(b);
  }
  for (ceres::ResidualBlockId id : residual_blocks)
    if (problem.GetLossFunctionForResidualBlock(id) != nullptr) return false;

  // Reserve the dense count (an upper bound): no reallocation of the large arrays, and the pages
  // of the unused part are never touched.
  size_t dense = 0, rows = 0;
  std::vector<double*> blocks;
  for (ceres::ResidualBlockId id : residual_blocks) {
    const ceres::CostFunction* f = problem.GetCostFunctionForResidualBlock(id);
    problem.GetParameterBlocksForResidualBlock(id, &blocks);
    size_t width = 0;
    for (size_t k = 0; k < blocks.size(); ++k)
      if (column_of.count(blocks[k])) width += f->parameter_block_sizes()[k];
    dense += width * f->num_residuals();
    rows += f->num_residuals();
  }
  ceres::CRSMatrix& J = *jacobian;
  J.num_cols = columns;
  J.num_rows = 0;
  J.rows.assign(1, 0);
  J.cols.clear();
  J.values.clear();
  J.rows.reserve(rows + 1);
  J.cols.reserve(dense);
  J.values.reserve(dense);
  double sum_sq = 0.0;
  std::vector<int> offset;
  std::vector<double> residual, storage;
  std::vector<double*> jac;
  for (ceres::ResidualBlockId id : residual_blocks) {
    const ceres::CostFunction* f = problem.GetCostFunctionForResidualBlock(id);
    problem.GetParameterBlocksForResidualBlock(id, &blocks);
    const int m = f->num_residuals();
    const std::vector<int>& sizes = f->parameter_block_sizes();
    offset.assign(blocks.size(), -1);
    size_t need = 0;
    for (size_t k = 0; k < blocks.size(); ++k) {
      const auto it = column_of.find(blocks[k]);
      if (it != column_of.end() && !problem.IsParameterBlockConstant(blocks[k])) {
        offset[k] = it->second;
        need += static_cast<size_t>(m) * sizes[k];
      }
    }
    residual.resize(m);
    storage.resize(need);
    jac.assign(blocks.size(), nullptr);
    double* at = storage.data();
    for (size_t k = 0; k < blocks.size(); ++k) {
      if (offset[k] < 0) continue;
      jac[k] = at;
      at += static_cast<size_t>(m) * sizes[k];
    }
    std::vector<const double*> values(blocks.begin(), blocks.end());
    if (!f->Evaluate(values.data(), residual.data(), jac.data())) return false;
    for (int i = 0; i < m; ++i) {
      sum_sq += residual[i] * residual[i];
      for (size_t k = 0; k < blocks.size(); ++k) {
        if (!jac[k]) continue;
        for (int c = 0; c < sizes[k]; ++c) {
          const double v = jac[k][i * sizes[k] + c];
          if (v == 0.0) continue;
          J.cols.push_back(offset[k] + c);
          J.values.push_back(v);
        }
      }
      J.rows.push_back(static_cast<int>(J.cols.size()));
    }
    J.num_rows += m;
  }
  *cost = 0.5 * sum_sq;
  return true;
}

}  // namespace dtg

// Central differences of a cost function, the oracle of the joint fit's unit tests
// (docs/developing.md rule 6): every residual's derivative with respect to every parameter of
// every block, step 1e-6 per unit of the parameter's size, error O(h^2).
#pragma once

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dtg::test {

// Residuals of `f` at `x` (blocks as vectors).
inline std::vector<double> Residuals(const ceres::CostFunction& f,
                                     const std::vector<std::vector<double>>& x) {
  std::vector<const double*> ptr;
  for (const auto& b : x) ptr.push_back(b.data());
  std::vector<double> r(f.num_residuals());
  EXPECT_TRUE(f.Evaluate(ptr.data(), r.data(), nullptr));
  return r;
}

// d r / d x[b], row-major (residuals x block size), by central differences.
inline std::vector<double> CentralDifference(const ceres::CostFunction& f,
                                             std::vector<std::vector<double>> x, size_t b) {
  const int m = f.num_residuals();
  const int n = static_cast<int>(x[b].size());
  std::vector<double> d(static_cast<size_t>(m) * n);
  for (int k = 0; k < n; ++k) {
    const double x0 = x[b][k];
    const double h = 1e-6 * std::max(1.0, std::abs(x0));
    x[b][k] = x0 + h;
    const std::vector<double> rp = Residuals(f, x);
    x[b][k] = x0 - h;
    const std::vector<double> rm = Residuals(f, x);
    x[b][k] = x0;
    for (int i = 0; i < m; ++i) d[i * n + k] = (rp[i] - rm[i]) / (2 * h);
  }
  return d;
}

// The cost function's own Jacobians at `x` against central differences, each entry to
// tol * max(1, |difference|).
inline void ExpectJacobiansMatchCentralDifferences(const ceres::CostFunction& f,
                                                   const std::vector<std::vector<double>>& x,
                                                   double tol) {
  const int m = f.num_residuals();
  const auto& sizes = f.parameter_block_sizes();
  ASSERT_EQ(sizes.size(), x.size());
  std::vector<const double*> ptr;
  for (size_t b = 0; b < x.size(); ++b) {
    ASSERT_EQ(static_cast<int>(x[b].size()), sizes[b]) << "block " << b;
    ptr.push_back(x[b].data());
  }
  std::vector<std::vector<double>> jac(sizes.size());
  std::vector<double*> jptr;
  for (size_t b = 0; b < sizes.size(); ++b) {
    jac[b].assign(static_cast<size_t>(m) * sizes[b], 0.0);
    jptr.push_back(jac[b].data());
  }
  std::vector<double> r(m);
  ASSERT_TRUE(f.Evaluate(ptr.data(), r.data(), jptr.data()));
  for (size_t b = 0; b < sizes.size(); ++b) {
    const std::vector<double> fd = CentralDifference(f, x, b);
    for (size_t e = 0; e < fd.size(); ++e)
      EXPECT_NEAR(jac[b][e], fd[e], tol * std::max(1.0, std::abs(fd[e])))
          << "block " << b << " residual " << e / sizes[b] << " parameter " << e % sizes[b];
  }
}

}  // namespace dtg::test

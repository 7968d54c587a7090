// Random block-arrow Jacobians for the tests of AnalyzeArrowJacobian, built dense (the reference
// the analysis is checked against) and converted to the CRS form the joint fit hands it.
#pragma once

#include <ceres/crs_matrix.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "dtg/estimators/observability/observability.h"

namespace dtg {

inline ceres::CRSMatrix ToCrs(const Eigen::MatrixXd& D) {
  ceres::CRSMatrix J;
  J.num_rows = static_cast<int>(D.rows());
  J.num_cols = static_cast<int>(D.cols());
  J.rows.push_back(0);
  for (int r = 0; r < D.rows(); ++r) {
    for (int c = 0; c < D.cols(); ++c)
      if (D(r, c) != 0.0) {
        J.cols.push_back(c);
        J.values.push_back(D(r, c));
      }
    J.rows.push_back(static_cast<int>(J.cols.size()));
  }
  return J;
}

// Wildly different column scales, as in the joint fit (angles in rad vs scales in deg/h/mA).
inline void ScaleColumnsWildly(Eigen::MatrixXd* dense) {
  for (int c = 0; c < dense->cols(); ++c) dense->col(c) *= std::pow(10.0, (c % 7) - 3);
}

// `groups` local blocks of `n_local` columns, `n_shared` shared columns, rows touching one local
// group and the shared ones, plus shared-only rows.
inline ceres::CRSMatrix RandomArrow(int groups, int n_local, int n_shared, int rows_per_group,
                                    int shared_rows, std::mt19937_64& rng, ArrowPartition* part,
                                    Eigen::MatrixXd* dense) {
  std::normal_distribution<double> n(0, 1);
  const int cols = groups * n_local + n_shared;
  const int rows = groups * rows_per_group + shared_rows;
  dense->setZero(rows, cols);
  part->local_columns.clear();
  for (int g = 0; g < groups; ++g) {
    part->local_columns.push_back({g * n_local, (g + 1) * n_local});
    for (int r = 0; r < rows_per_group; ++r) {
      for (int c = 0; c < n_local; ++c) (*dense)(g * rows_per_group + r, g * n_local + c) = n(rng);
      for (int c = 0; c < n_shared; ++c)
        (*dense)(g * rows_per_group + r, groups * n_local + c) = n(rng);
    }
  }
  for (int r = 0; r < shared_rows; ++r)
    for (int c = 0; c < n_shared; ++c)
      (*dense)(groups * rows_per_group + r, groups * n_local + c) = n(rng);
  part->shared_begin = groups * n_local;
  part->shared_end = cols;
  ScaleColumnsWildly(dense);
  return ToCrs(*dense);
}

// The joint fit's nested shape: per group a core of `n_core` columns and `subs` sub-blocks of 2
// columns (a start's w0); each sub-block has `rows_per_sub` rows touching it, the group's core
// and the shared columns; `core_rows` rows per group touch only the core and the shared columns.
inline Eigen::MatrixXd RandomNestedArrow(int groups, int n_core, int subs, int rows_per_sub,
                                         int core_rows, int n_shared, std::mt19937_64& rng,
                                         ArrowPartition* part) {
  std::normal_distribution<double> n(0, 1);
  const int n_local = n_core + 2 * subs;
  const int rows_per_group = subs * rows_per_sub + core_rows;
  const int shared_begin = groups * n_local;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(groups * rows_per_group, shared_begin + n_shared);
  *part = ArrowPartition{};
  for (int g = 0; g < groups; ++g) {
    const int c0 = g * n_local;
    part->local_columns.push_back({c0, c0 + n_local});
    part->sub_blocks.emplace_back();
    for (int s = 0; s < subs; ++s)
      part->sub_blocks.back().push_back({c0 + n_core + 2 * s, c0 + n_core + 2 * s + 2});
    for (int r = 0; r < rows_per_group; ++r) {
      const int row = g * rows_per_group + r;
      for (int c = 0; c < n_core; ++c) D(row, c0 + c) = n(rng);
      for (int c = 0; c < n_shared; ++c) D(row, shared_begin + c) = n(rng);
      const int s = r / rows_per_sub;
      if (s < subs)
        for (int c = 0; c < 2; ++c) D(row, c0 + n_core + 2 * s + c) = n(rng);
    }
  }
  part->shared_begin = shared_begin;
  part->shared_end = shared_begin + n_shared;
  ScaleColumnsWildly(&D);
  return D;
}

// Each null direction the analysis reports, unscaled, must be annihilated by D (it reports the
// weights of the column-scaled problem). Returns how many null directions there were.
inline int CheckNullDirectionsAnnihilate(const JacobianAnalysis& a, const Eigen::MatrixXd& D) {
  int nulls = 0;
  for (const JacobianDirection& d : a.directions) {
    if (!d.null) continue;
    ++nulls;
    Eigen::VectorXd v = Eigen::VectorXd::Zero(D.cols());
    for (size_t i = 0; i < d.columns.size(); ++i)
      v(d.columns[i]) = d.weights[i] / D.col(d.columns[i]).norm();
    EXPECT_LT((D * v).norm() / v.norm(), 1e-6 * D.norm());
  }
  return nulls;
}

}  // namespace dtg

// The nested block-arrow analysis (per-start sub-blocks inside each gyro's group, as the joint
// fit hands it) against a dense SVD of the same Jacobian: rank, null directions and the sigmas
// of every column that the data determine.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <random>

#include "dtg/error.h"
#include "dtg/estimators/observability/observability.h"
#include "estimators/observability/observability_fixtures.h"

namespace dtg {
namespace {

// Dense pseudo-inverse of D^T D: the reference covariance (its diagonal is unique on every
// estimable column, whichever generalised inverse the analysis builds).
Eigen::MatrixXd DensePseudoCovariance(const Eigen::MatrixXd& D, int* rank) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(D, Eigen::ComputeThinV);
  svd.setThreshold(1e-10);
  *rank = static_cast<int>(svd.rank());
  const Eigen::MatrixXd V = svd.matrixV().leftCols(*rank);
  const Eigen::VectorXd s = svd.singularValues().head(*rank);
  return V * s.cwiseAbs2().cwiseInverse().asDiagonal() * V.transpose();
}

TEST(NestedArrowAnalysis, FullRankSigmasEqualDenseInverse) {
  std::mt19937_64 rng(11);
  ArrowPartition part;
  const Eigen::MatrixXd D = RandomNestedArrow(5, 4, 6, 3, 2, 5, rng, &part);
  const JacobianAnalysis a = AnalyzeArrowJacobian(ToCrs(D), part, ArrowAnalysisOptions{});
  EXPECT_EQ(a.rank, D.cols());
  EXPECT_TRUE(a.directions.empty());
  const Eigen::MatrixXd cov = (D.transpose() * D).inverse();
  for (int c = 0; c < D.cols(); ++c) {
    ASSERT_TRUE(a.sigma[c].has_value()) << c;
    EXPECT_NEAR(*a.sigma[c], std::sqrt(cov(c, c)), 1e-9 * std::sqrt(cov(c, c))) << c;
  }
}

TEST(NestedArrowAnalysis, NullDirectionsOfEveryLevelMatchDenseSvd) {
  std::mt19937_64 rng(12);
  ArrowPartition part;
  Eigen::MatrixXd D = RandomNestedArrow(4, 3, 5, 3, 0, 4, rng, &part);
  const auto& s01 = part.sub_blocks[0][1];
  // Level 1: in group 0, start 1's two w0 columns are equal.
  D.col(s01.first + 1) = D.col(s01.first);
  // Level 2: in group 2, a core column is the sum of the first w0 column of every start (a common
  // drift the starts absorb).
  const auto& g2 = part.local_columns[2];
  D.col(g2.first + 1).setZero();
  for (const auto& sb : part.sub_blocks[2]) D.col(g2.first + 1) += D.col(sb.first);
  // Level 3: shared column 2 = shared column 0 - 3 * core column 0 of group 1.
  D.col(part.shared_begin + 2) =
      D.col(part.shared_begin) - 3.0 * D.col(part.local_columns[1].first);
  ArrowAnalysisOptions opt;
  opt.significant_weight = 0.0;  // every component of each direction, to check D v = 0 exactly
  const JacobianAnalysis a = AnalyzeArrowJacobian(ToCrs(D), part, opt);
  int dense_rank = 0;
  const Eigen::MatrixXd cov = DensePseudoCovariance(D, &dense_rank);
  EXPECT_EQ(dense_rank, D.cols() - 3);
  EXPECT_EQ(a.rank, dense_rank);
  EXPECT_EQ(CheckNullDirectionsAnnihilate(a, D), 3);
  // The columns in a null direction have no sigma; every other one has the dense value.
  EXPECT_FALSE(a.sigma[s01.first].has_value());
  EXPECT_FALSE(a.sigma[g2.first + 1].has_value());
  EXPECT_FALSE(a.sigma[part.shared_begin + 2].has_value());
  EXPECT_FALSE(a.sigma[part.local_columns[1].first].has_value());
  int with_sigma = 0;
  for (int c = 0; c < D.cols(); ++c) {
    if (!a.sigma[c]) continue;
    ++with_sigma;
    EXPECT_NEAR(*a.sigma[c], std::sqrt(cov(c, c)), 1e-7 * std::sqrt(cov(c, c))) << c;
  }
  EXPECT_GT(with_sigma, D.cols() / 2);
}

TEST(NestedArrowAnalysis, RowTouchingTwoSubBlocksIsALayoutBug) {
  std::mt19937_64 rng(13);
  ArrowPartition part;
  Eigen::MatrixXd D = RandomNestedArrow(1, 2, 2, 3, 0, 1, rng, &part);
  D(0, part.sub_blocks[0][1].first) = 1.0;  // row 0 belongs to start 0
  EXPECT_THROW(AnalyzeArrowJacobian(ToCrs(D), part, ArrowAnalysisOptions{}), std::logic_error);
}

TEST(NestedArrowAnalysis, OptionsOutsideTheirRangesAreRefusedByField) {
  std::mt19937_64 rng(5);
  ArrowPartition part;
  const ceres::CRSMatrix J = ToCrs(RandomNestedArrow(1, 1, 2, 3, 0, 0, rng, &part));
  auto field_of = [&](const ArrowAnalysisOptions& o) {
    try {
      AnalyzeArrowJacobian(J, part, o);
    } catch (const Error& e) {
      return e.facts().field;
    }
    return std::string("accepted");
  };
  ArrowAnalysisOptions o;
  EXPECT_EQ(field_of(o), "accepted");
  o.null_threshold = 0.0;  // open at 0: every direction would be observable
  EXPECT_EQ(field_of(o), "null_threshold");
  o = {};
  o.near_threshold = 0.5 * o.null_threshold;  // below the null threshold
  EXPECT_EQ(field_of(o), "near_threshold");
  o = {};
  o.significant_weight = 1.5;
  EXPECT_EQ(field_of(o), "significant_weight");
  o = {};
  o.num_threads = 0;
  EXPECT_EQ(field_of(o), "num_threads");
}

// Every output bit is independent of the thread count: the work is split in fixed pieces (8 row
// chunks for the reference singular value, groups in batches of 256) whose results are combined
// in index order. 260 groups make two batches; two planted null directions (a start's equal w0
// columns in group 0, a core column repeated in group 258) exercise the direction basis.
TEST(NestedArrowAnalysis, SameBitsForAnyThreadCount) {
  std::mt19937_64 rng(14);
  ArrowPartition part;
  Eigen::MatrixXd D = RandomNestedArrow(260, 2, 1, 3, 2, 3, rng, &part);
  D.col(part.sub_blocks[0][0].first + 1) = D.col(part.sub_blocks[0][0].first);
  D.col(part.local_columns[258].first + 1) = D.col(part.local_columns[258].first);
  const ceres::CRSMatrix J = ToCrs(D);
  ArrowAnalysisOptions opt;
  const JacobianAnalysis one = AnalyzeArrowJacobian(J, part, opt);
  EXPECT_EQ(one.rank, D.cols() - 2);
  for (int threads : {2, 3, 2}) {
    opt.num_threads = threads;
    const JacobianAnalysis a = AnalyzeArrowJacobian(J, part, opt);
    EXPECT_EQ(a.rank, one.rank);
    EXPECT_EQ(a.largest_singular_value, one.largest_singular_value) << threads;
    EXPECT_TRUE(a.sigma == one.sigma) << threads << " threads";
    EXPECT_TRUE(a.shared_covariance == one.shared_covariance) << threads << " threads";
    ASSERT_EQ(a.directions.size(), one.directions.size());
    for (size_t i = 0; i < a.directions.size(); ++i) {
      EXPECT_EQ(a.directions[i].columns, one.directions[i].columns) << i;
      EXPECT_EQ(a.directions[i].weights, one.directions[i].weights) << i;
      EXPECT_EQ(a.directions[i].relative_singular_value, one.directions[i].relative_singular_value)
          << i;
    }
  }
}

}  // namespace
}  // namespace dtg

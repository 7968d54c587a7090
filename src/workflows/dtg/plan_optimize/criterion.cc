#include "dtg/plan_optimize/criterion.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <vector>

#include "dtg/request_checks.h"

namespace dtg::plan_opt {

Criterion ParseCriterion(const std::string& text) {
  CheckOneOf("request.criterion", "criterion", text, {"A", "D", "minimax"});
  return text == "A" ? Criterion::kA : text == "D" ? Criterion::kD : Criterion::kMinimax;
}

const char* CriterionName(Criterion c) {
  return c == Criterion::kA ? "A" : c == Criterion::kD ? "D" : "minimax";
}

double CriterionValue(Criterion c, const Eigen::MatrixXd& cov, const Eigen::VectorXd& factor) {
  std::vector<int> scored;
  for (int i = 0; i < factor.size(); ++i)
    if (factor(i) > 0) scored.push_back(i);
  const int n = static_cast<int>(scored.size());
  if (n == 0) return 0.0;
  Eigen::MatrixXd S(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      S(i, j) = factor(scored[i]) * cov(scored[i], scored[j]) * factor(scored[j]);
  switch (c) {
    case Criterion::kA:
      return S.trace() / n;
    case Criterion::kD: {
      const Eigen::LLT<Eigen::MatrixXd> llt(S);
      if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
      double log_det = 0;
      for (int i = 0; i < n; ++i) log_det += 2.0 * std::log(llt.matrixL()(i, i));
      return std::exp(log_det / n);
    }
    case Criterion::kMinimax:
    default:
      return S.diagonal().maxCoeff();
  }
}

double WorstScaledSigma(const Eigen::MatrixXd& cov, const Eigen::VectorXd& factor) {
  double worst = 0;
  for (int i = 0; i < factor.size(); ++i)
    if (factor(i) > 0) worst = std::max(worst, factor(i) * std::sqrt(cov(i, i)));
  return worst;
}

}  // namespace dtg::plan_opt

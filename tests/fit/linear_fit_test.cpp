// FitLinear against synthetic data from known coefficients, and its diagnostics.
#include <gtest/gtest.h>

#include <random>

#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

struct Synthetic {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
};

Synthetic Make(int n, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Synthetic s{Eigen::MatrixXd(n, 3), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    s.X(i, 0) = 40 + 5 * normal(rng);
    s.X(i, 1) = 200 + 10 * normal(rng);
    s.X(i, 2) = -600 + 30 * normal(rng);
    s.y[i] = 12.0 + 0.3 * s.X(i, 0) - 0.05 * s.X(i, 1) + 0.01 * s.X(i, 2) + noise * normal(rng);
  }
  return s;
}

const std::vector<std::string> kNames = {"z11", "y11", "vy11"};

TEST(FitLinear, RecoversKnownCoefficientsWithinTheirStandardErrors) {
  const double truth[] = {12.0, 0.3, -0.05, 0.01};
  // Over 30 noisy data sets the standardised errors must look standard normal.
  double sum2 = 0;
  int count = 0;
  for (int k = 0; k < 30; ++k) {
    const Synthetic s = Make(300, 1.0, 10 + static_cast<std::uint64_t>(k));
    auto fit = FitLinear(s.X, s.y, kNames);
    ASSERT_TRUE(fit.ok()) << fit.error().message;
    for (int j = 0; j < 4; ++j) {
      const double zscore = (fit->coef[static_cast<size_t>(j)] - truth[j]) / fit->se[static_cast<size_t>(j)];
      EXPECT_LT(std::abs(zscore), 4.5);
      sum2 += zscore * zscore;
      ++count;
    }
  }
  EXPECT_NEAR(sum2 / count, 1.0, 0.3);
}

TEST(FitLinear, ExactDataGivesExactCoefficients) {
  const Synthetic s = Make(50, 0.0, 1);
  auto fit = FitLinear(s.X, s.y, kNames);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->coef[0], 12.0, 1e-8);
  EXPECT_NEAR(fit->coef[1], 0.3, 1e-10);
  EXPECT_NEAR(fit->coef[3], 0.01, 1e-10);
  EXPECT_LT(fit->rms, 1e-9);
}

TEST(FitLinear, RankDeficientDesignIsAnErrorNamingTheDependentColumn) {
  Synthetic s = Make(50, 1.0, 2);
  Eigen::MatrixXd X(50, 4);
  X << s.X, 2.0 * s.X.col(0) - s.X.col(1);
  auto fit = FitLinear(X, s.y, {"z11", "y11", "vy11", "combo"});
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("rank-deficient"), std::string::npos) << fit.error().message;
  EXPECT_NE(fit.error().message.find("combo"), std::string::npos);
}

TEST(FitLinear, NearlyCollinearDesignIsIllConditionedNamingTheColumns) {
  Synthetic s = Make(200, 1.0, 3);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal(0.0, 1e-6);
  Eigen::MatrixXd X(200, 4);
  X << s.X, s.X.col(1) + Eigen::VectorXd::NullaryExpr(200, [&] { return normal(rng); });
  auto fit = FitLinear(X, s.y, {"z11", "y11", "vy11", "y11_again"});
  ASSERT_FALSE(fit.ok());
  const std::string& m = fit.error().message;
  EXPECT_TRUE(m.find("ill-conditioned") != std::string::npos || m.find("rank-deficient") != std::string::npos) << m;
  EXPECT_NE(m.find("y11_again"), std::string::npos) << m;
}

TEST(FitLinear, ConstantColumnNaNAndTooFewRowsAreErrors) {
  Synthetic s = Make(50, 1.0, 5);
  Eigen::MatrixXd X = s.X;
  X.col(2).setConstant(-600);
  auto constant = FitLinear(X, s.y, kNames);
  ASSERT_FALSE(constant.ok());
  EXPECT_NE(constant.error().message.find("'vy11' is constant"), std::string::npos);
  X = s.X;
  X(7, 1) = std::nan("");
  auto nan = FitLinear(X, s.y, kNames);
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().message.find("row 8, column 'y11'"), std::string::npos) << nan.error().message;
  auto few = FitLinear(s.X.topRows(4), s.y.head(4), kNames);
  ASSERT_FALSE(few.ok());
  EXPECT_NE(few.error().message.find("4 rows"), std::string::npos);
}

TEST(FitLinear, HuberFitResistsOutliersThatPullLeastSquares) {
  Synthetic s = Make(300, 0.5, 6);
  for (int i = 0; i < 300; i += 15) s.y[i] += 40.0;  // 7 % gross outliers
  auto ls = FitLinear(s.X, s.y, kNames);
  LinearFitOptions ro;
  ro.robust = true;
  ro.huber_delta = 1.0;
  auto hub = FitLinear(s.X, s.y, kNames, ro);
  ASSERT_TRUE(ls.ok() && hub.ok());
  EXPECT_GT(std::abs(ls->coef[1] - 0.3), 3 * std::abs(hub->coef[1] - 0.3));
  EXPECT_NEAR(hub->coef[1], 0.3, 0.03);
}

TEST(SplitIds, IsReproduciblePartitionsTheIdsAndHoldsOutTheFraction) {
  std::vector<int> ids;
  for (int i = 1; i <= 400; ++i) ids.push_back(i * 3);
  const Split a = SplitIds(ids, 0.23, 7);
  std::vector<int> reversed(ids.rbegin(), ids.rend());
  const Split b = SplitIds(reversed, 0.23, 7);
  EXPECT_EQ(a.test, b.test);  // input order does not matter
  EXPECT_EQ(a.test.size(), 92u);
  EXPECT_EQ(a.train.size() + a.test.size(), ids.size());
  std::vector<int> all = a.train;
  all.insert(all.end(), a.test.begin(), a.test.end());
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, ids);
  EXPECT_NE(SplitIds(ids, 0.23, 8).test, a.test);
  const std::vector<int> folds = FoldAssignment(103, 5, 1);
  std::vector<int> per(5, 0);
  for (int f : folds) ++per[static_cast<size_t>(f)];
  for (int n : per) EXPECT_TRUE(n == 20 || n == 21);
}

}  // namespace
}  // namespace spinstrike

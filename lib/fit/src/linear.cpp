// Linear least squares with diagnostics, Huber refits via Ceres, seeded splits and folds.
#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

template <typename T>
void Shuffle(std::vector<T>& v, std::uint64_t seed) {
  std::uint64_t s = seed;
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[SplitMix64(s) % i]);
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// r = y - z . beta for one row of the scaled design; analytic Jacobian.
class LinearResidual : public ceres::CostFunction {
 public:
  LinearResidual(Eigen::VectorXd z, double y) : z_(std::move(z)), y_(y) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(z_.size()));
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    double pred = 0.0;
    for (int j = 0; j < z_.size(); ++j) pred += z_[j] * params[0][j];
    residuals[0] = y_ - pred;
    if (jacobians != nullptr && jacobians[0] != nullptr)
      for (int j = 0; j < z_.size(); ++j) jacobians[0][j] = -z_[j];
    return true;
  }

 private:
  Eigen::VectorXd z_;
  double y_;
};

std::string Num(double v, const char* fmt = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

Violations LinearFitOptions::Validate() const {
  Violations v;
  if (!(huber_delta > 0.0)) v.push_back("huber_delta must be > 0");
  if (!(max_condition > 1.0)) v.push_back("max_condition must be > 1");
  return v;
}

std::string LinearFitSummary::BriefReport() const {
  return std::string(robust ? "Huber" : "least-squares") + " fit of " + std::to_string(coef.size()) +
         " coefficients on " + std::to_string(n) + " rows: rms " + Num(rms) + ", mae " + Num(mae) + ", condition " +
         Num(condition);
}

Result<LinearFitSummary> FitLinear(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                   const std::vector<std::string>& names, const LinearFitOptions& options) {
  if (Violations v = options.Validate(); !v.empty()) return ViolationError("linear fit options", v);
  const int n = static_cast<int>(X.rows());
  const int k = static_cast<int>(X.cols());
  const int p = k + 1;
  if (static_cast<int>(names.size()) != k || y.size() != n) return Error{"linear fit: design and names disagree"};
  if (n < p + 1)
    return Error{"linear fit: " + std::to_string(n) + " rows for " + std::to_string(p) +
                 " coefficients (columns " + Join(names) + "), need at least " + std::to_string(p + 1)};
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(y[i])) return Error{"linear fit: row " + std::to_string(i + 1) + ": target is not finite"};
    for (int j = 0; j < k; ++j)
      if (!std::isfinite(X(i, j)))
        return Error{"linear fit: row " + std::to_string(i + 1) + ", column '" + names[static_cast<size_t>(j)] +
                     "': not finite"};
  }
  // Scaled design Z = [1, (X - mean) / sd].
  Eigen::VectorXd mean = X.colwise().mean().transpose();
  Eigen::VectorXd sd(k);
  Eigen::MatrixXd Z(n, p);
  Z.col(0).setOnes();
  for (int j = 0; j < k; ++j) {
    sd[j] = std::sqrt((X.col(j).array() - mean[j]).square().sum() / std::max(1, n - 1));
    if (!(sd[j] > 1e-12 * (1.0 + std::abs(mean[j]))))
      return Error{"linear fit: column '" + names[static_cast<size_t>(j)] +
                   "' is constant (collinear with the intercept)"};
    Z.col(j + 1) = (X.col(j).array() - mean[j]) / sd[j];
  }
  auto column_name = [&names](Eigen::Index j) { return j == 0 ? std::string("(intercept)") : names[static_cast<size_t>(j - 1)]; };
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Z);
  qr.setThreshold(1e-10);
  if (qr.rank() < p) {
    std::vector<std::string> dependent;
    for (Eigen::Index r = qr.rank(); r < p; ++r) dependent.push_back(column_name(qr.colsPermutation().indices()[r]));
    return Error{"linear fit: rank-deficient design (rank " + std::to_string(qr.rank()) + " of " + std::to_string(p) +
                 "): column(s) " + Join(dependent) + " are linear combinations of the others (columns " +
                 Join(names) + ")"};
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Z / std::sqrt(static_cast<double>(n)), Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  const double condition = s[0] / s[p - 1];
  if (!(condition <= options.max_condition)) {
    std::vector<std::string> involved;
    const Eigen::VectorXd v = svd.matrixV().col(p - 1);
    for (int j = 0; j < p; ++j)
      if (std::abs(v[j]) > 0.3) involved.push_back(column_name(j));
    return Error{"linear fit: ill-conditioned design (condition number " + Num(condition) + " > " +
                 Num(options.max_condition) + "): columns " + Join(involved) + " are nearly collinear"};
  }
  Eigen::VectorXd beta = qr.solve(y);
  Eigen::VectorXd weights = Eigen::VectorXd::Ones(n);
  if (options.robust) {
    ceres::Problem problem;
    for (int i = 0; i < n; ++i)
      problem.AddResidualBlock(new LinearResidual(Z.row(i).transpose(), y[i]),
                               new ceres::HuberLoss(options.huber_delta), beta.data());
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = 100;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable()) return Error{"linear fit: Huber refit failed: " + summary.message};
    const Eigen::VectorXd r = y - Z * beta;
    for (int i = 0; i < n; ++i)
      weights[i] = std::abs(r[i]) <= options.huber_delta ? 1.0 : options.huber_delta / std::abs(r[i]);
  }
  const Eigen::VectorXd resid = y - Z * beta;
  const double sigma2 = (weights.array() * resid.array().square()).sum() / (n - p);
  const Eigen::MatrixXd ztwz = Z.transpose() * weights.asDiagonal() * Z;
  const Eigen::MatrixXd cov_beta = sigma2 * ztwz.ldlt().solve(Eigen::MatrixXd::Identity(p, p));
  // Back to raw units: coef = T beta.
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(p, p);
  T(0, 0) = 1.0;
  for (int j = 0; j < k; ++j) {
    T(0, j + 1) = -mean[j] / sd[j];
    T(j + 1, j + 1) = 1.0 / sd[j];
  }
  const Eigen::VectorXd coef = T * beta;
  const Eigen::MatrixXd cov = T * cov_beta * T.transpose();
  LinearFitSummary out;
  out.n = n;
  out.condition = condition;
  out.robust = options.robust;
  for (int j = 0; j < p; ++j) {
    out.coef.push_back(coef[j]);
    out.se.push_back(std::sqrt(std::max(0.0, cov(j, j))));
  }
  out.rms = std::sqrt(resid.squaredNorm() / n);
  out.mae = resid.cwiseAbs().mean();
  return out;
}

Split SplitIds(std::vector<int> ids, double test_fraction, std::uint64_t seed) {
  std::sort(ids.begin(), ids.end());
  Shuffle(ids, seed);
  const size_t n_test = static_cast<size_t>(std::lround(static_cast<double>(ids.size()) * test_fraction));
  Split s;
  s.test.assign(ids.begin(), ids.begin() + static_cast<long>(std::min(n_test, ids.size())));
  s.train.assign(ids.begin() + static_cast<long>(std::min(n_test, ids.size())), ids.end());
  std::sort(s.train.begin(), s.train.end());
  std::sort(s.test.begin(), s.test.end());
  return s;
}

std::vector<int> FoldAssignment(int n, int folds, std::uint64_t seed) {
  std::vector<int> order(static_cast<size_t>(std::max(0, n)));
  for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  Shuffle(order, seed ^ 0xF01DF01DULL);
  std::vector<int> fold(order.size());
  for (size_t r = 0; r < order.size(); ++r) fold[static_cast<size_t>(order[r])] = static_cast<int>(r % static_cast<size_t>(std::max(1, folds)));
  return fold;
}


}  // namespace spinstrike

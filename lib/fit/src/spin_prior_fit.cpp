// The spin prior learned from the throws: kw against the velocity at the feature point.
#include <Eigen/QR>
#include <cmath>

#include "spinstrike/fit.hpp"

namespace spinstrike {

SpinPriorScores FitSpinPrior(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3d>& kw,
                             int min_throws, LearnedSpinPrior* prior) {
  SpinPriorScores sc;
  *prior = LearnedSpinPrior{};
  const Eigen::Index n = static_cast<Eigen::Index>(std::min(v.size(), kw.size()));
  sc.throws = static_cast<int>(n);
  if (n < std::max(min_throws, 8)) return sc;
  Eigen::MatrixXd X(n, 4);
  Eigen::MatrixXd Y(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    X.row(i) << 1.0, v[static_cast<size_t>(i)].transpose();
    Y.row(i) = kw[static_cast<size_t>(i)].transpose();
  }
  if (!X.allFinite() || !Y.allFinite()) return sc;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < 4) return sc;
  const Eigen::MatrixXd B = qr.solve(Y);  // 4 x 3
  const Eigen::MatrixXd R = Y - X * B;
  for (int a = 0; a < 3; ++a) {
    const double ss_res = R.col(a).squaredNorm();
    const double ss_tot = (Y.col(a).array() - Y.col(a).mean()).matrix().squaredNorm();
    sc.sd_per_s(a) = std::sqrt(ss_res / static_cast<double>(n - 4));
    sc.r2(a) = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 0.0;
  }
  if (!B.allFinite() || !sc.sd_per_s.allFinite()) return sc;
  prior->active = true;
  prior->coef = B.transpose();
  prior->sd_per_s = sc.sd_per_s;
  prior->throws = sc.throws;
  return sc;
}

}  // namespace spinstrike

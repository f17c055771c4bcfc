// The rig's own table bounce: bounces measured in the training throws' points (flight fits
// on either side of each one) and a linear correction of the Nakashima bounce's outgoing
// velocity per table half, each component a ridge regression whose penalty the
// leave-one-out error chooses.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

constexpr int kMaxSidePoints = 40;        // points of each side's fit nearest the bounce
constexpr double kMinimumHeightCm = 6.0;  // a bounce's lowest point: ball bottom within this of the table
constexpr double kMinimumDipCm = 2.0;     // its neighbours rise this much together
constexpr double kMaxContactGapCm = 3.0;  // the two fits meet this closely at the contact
constexpr double kSearchMs = 100.0;       // the pre-bounce fit reaches the table within this

// The time and state at which the flight from `s` (at t_ms) first has its bottom on the table.
bool ReachTable(const PhysicsParams& ph, BallState s, double t_ms, double* t_contact_ms, BallState* at) {
  const double r = ph.ball.radius_m;
  const double h = MsToS(0.5);
  for (double left = kSearchMs; left > 0.0; left -= 0.5) {
    const BallState next = Rk4Step(ph.ball, s, h);
    if (next.p_m.z() - r < 0.0) {
      double lo = 0.0, hi = h;
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (Rk4Step(ph.ball, s, mid).p_m.z() - r >= 0.0) lo = mid;
        else hi = mid;
      }
      *at = Rk4Step(ph.ball, s, hi);
      *t_contact_ms = t_ms + SToMs(hi);
      return at->v_mps.z() < 0.0;
    }
    s = next;
    t_ms += 0.5;
  }
  return false;
}

// The state dt_ms earlier (dt_ms >= 0): RK4 with negative steps (the scheme holds for h < 0).
BallState Back(const PhysicsParams& ph, BallState s, double dt_ms) {
  const int steps = std::max(1, static_cast<int>(std::ceil(dt_ms / 2.0)));
  const double h = -MsToS(dt_ms) / steps;
  for (int i = 0; i < steps; ++i) s = Rk4Step(ph.ball, s, h);
  return s;
}

using Row7 = Eigen::Matrix<double, 7, 1>;
using Row3 = Eigen::Matrix<double, 3, 1>;

Row7 Inputs(const PhysicsParams& ph, const BallState& before) {
  Row7 u;
  u << 1.0, before.v_mps, ph.ball.radius_m * before.w_radps;
  return u;
}

// What the correction has to add: the measured outgoing velocity less Nakashima's.
Row3 Target(const PhysicsParams& ph, const MeasuredBounce& b) {
  return b.after.v_mps - TableBounce(ph.table, ph.ball.radius_m, b.before).state.v_mps;
}

// One output's fit: the coefficients on u and its leave-one-out residuals.
struct OutputFit {
  Row7 coef = Row7::Zero();
  Eigen::VectorXd loo;
};

// No correction, a constant one, or ridge on the centred inputs (intercept unpenalised),
// whichever has the least leave-one-out squared error. The ridge's leverages are those of
// the centred fit plus 1/n for the mean.
OutputFit FitOutput(const Eigen::MatrixXd& U, const Eigen::VectorXd& y) {
  const Eigen::Index n = U.rows();
  OutputFit best;
  best.loo = y;  // no correction
  double best_sse = y.squaredNorm();
  const double ym = y.mean();
  {
    const Eigen::VectorXd loo = (y.array() - ym) * (static_cast<double>(n) / static_cast<double>(n - 1));
    if (loo.squaredNorm() < best_sse) {
      best_sse = loo.squaredNorm();
      best.loo = loo;
      best.coef.setZero();
      best.coef(0) = ym;
    }
  }
  const Eigen::MatrixXd X = U.rightCols(6);
  const Eigen::RowVectorXd xm = X.colwise().mean();
  const Eigen::MatrixXd Xc = X.rowwise() - xm;
  const Eigen::VectorXd yc = y.array() - ym;
  const Eigen::MatrixXd G = Xc.transpose() * Xc;
  const double scale = std::max(G.trace() / 6.0, 1e-12);
  for (double f : {1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0}) {
    const Eigen::MatrixXd A = G + f * scale * Eigen::MatrixXd::Identity(6, 6);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if (ldlt.info() != Eigen::Success) continue;
    const Eigen::VectorXd beta = ldlt.solve(Xc.transpose() * yc);
    const Eigen::MatrixXd AinvXt = ldlt.solve(Xc.transpose());
    Eigen::VectorXd loo(n);
    bool ok = beta.allFinite();
    for (Eigen::Index i = 0; i < n && ok; ++i) {
      const double leverage = Xc.row(i).dot(AinvXt.col(i)) + 1.0 / static_cast<double>(n);
      if (!(leverage < 0.999)) ok = false;
      else loo(i) = (yc(i) - Xc.row(i).dot(beta)) / (1.0 - leverage);
    }
    if (!ok || !(loo.squaredNorm() < best_sse)) continue;
    best_sse = loo.squaredNorm();
    best.loo = loo;
    best.coef(0) = ym - xm.dot(beta);
    best.coef.tail<6>() = beta;
  }
  return best;
}

double RmsVelocityCmS(const Eigen::MatrixXd& residual) {
  if (residual.rows() == 0) return std::nan("");
  return MToCm(std::sqrt(residual.squaredNorm() / static_cast<double>(residual.rows())));
}

}  // namespace

std::vector<MeasuredBounce> MeasureBounces(const PhysicsParams& ph, const EstimatorOptions& estimator, int throw_id,
                                           const std::vector<WorldPoint>& pts, int min_points) {
  std::vector<MeasuredBounce> out;
  const int n = static_cast<int>(pts.size());
  const double r_cm = MToCm(ph.ball.radius_m);
  std::vector<int> minima;
  for (int i = 1; i + 1 < n; ++i) {
    const double z = pts[static_cast<size_t>(i)].z_cm, zb = pts[static_cast<size_t>(i - 1)].z_cm,
                 za = pts[static_cast<size_t>(i + 1)].z_cm;
    if (std::isfinite(z) && z < zb && z <= za && z < r_cm + kMinimumHeightCm && (zb - z) + (za - z) > kMinimumDipCm)
      minima.push_back(i);
  }
  const int min_side = std::max(3, min_points);
  for (size_t k = 0; k < minima.size(); ++k) {
    const int b = minima[k];
    const int begin = k == 0 ? 0 : minima[k - 1] + 1;
    const int post_begin = b + 1;
    const int post_end = k + 1 < minima.size() ? minima[k + 1] : n;
    if (b - begin < min_side || post_end - post_begin < min_side) continue;
    const int pre_first = std::max(begin, b - kMaxSidePoints);
    const int post_last = std::min(post_end, post_begin + kMaxSidePoints);
    const FlightEstimate pre = EstimateFlight(ph, pts.data() + pre_first, b - pre_first, estimator);
    const FlightEstimate post = EstimateFlight(ph, pts.data() + post_begin, post_last - post_begin, estimator);
    if (!pre.ok || !post.ok) continue;
    MeasuredBounce m;
    if (!ReachTable(ph, pre.state, pre.t_ms, &m.t_ms, &m.before)) continue;
    if (!(m.t_ms < pts[static_cast<size_t>(post_begin)].t_ms)) continue;
    m.after = Back(ph, post.state, post.t_ms - m.t_ms);
    m.contact_gap_cm = MToCm(m.after.p_m.z() - ph.ball.radius_m);
    if (!(std::abs(m.contact_gap_cm) <= kMaxContactGapCm) || !(m.after.v_mps.z() > 0.0)) continue;
    m.throw_id = throw_id;
    m.half = HalfAt(ph.geometry, m.before.p_m);
    m.points_before = b - pre_first;
    m.points_after = post_last - post_begin;
    out.push_back(m);
  }
  return out;
}

std::array<BounceScores, kTableHalfCount> FitBounceCorrections(
    const PhysicsParams& ph, const std::vector<MeasuredBounce>& train, const std::vector<MeasuredBounce>& test,
    int min_bounces, std::array<BounceCorrection, kTableHalfCount>* corrections) {
  std::array<BounceScores, kTableHalfCount> scores;
  const PhysicsParams* physics = &ph;
  for (int h = 0; h < kTableHalfCount; ++h) {
    BounceCorrection& corr = (*corrections)[static_cast<size_t>(h)];
    corr = BounceCorrection{};
    BounceScores& sc = scores[static_cast<size_t>(h)];
    auto rows = [&](const std::vector<MeasuredBounce>& set, Eigen::MatrixXd* U, Eigen::MatrixXd* D,
                    std::vector<double>* gaps) {
      std::vector<const MeasuredBounce*> in;
      for (const MeasuredBounce& b : set)
        if (static_cast<int>(b.half) == h) in.push_back(&b);
      U->resize(static_cast<Eigen::Index>(in.size()), 7);
      D->resize(static_cast<Eigen::Index>(in.size()), 3);
      for (size_t i = 0; i < in.size(); ++i) {
        U->row(static_cast<Eigen::Index>(i)) = Inputs(*physics, in[i]->before).transpose();
        D->row(static_cast<Eigen::Index>(i)) = Target(*physics, *in[i]).transpose();
        if (gaps != nullptr) gaps->push_back(in[i]->contact_gap_cm);
      }
    };
    Eigen::MatrixXd U, D, Ut, Dt;
    std::vector<double> gaps;
    rows(train, &U, &D, &gaps);
    rows(test, &Ut, &Dt, nullptr);

    sc.train_n = static_cast<int>(U.rows());
    sc.test_n = static_cast<int>(Ut.rows());
    sc.train_nakashima_cm_s = RmsVelocityCmS(D);
    sc.test_nakashima_cm_s = RmsVelocityCmS(Dt);
    sc.train_learned_cm_s = sc.train_nakashima_cm_s;
    sc.test_learned_cm_s = sc.test_nakashima_cm_s;
    if (!gaps.empty()) {
      std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
      sc.contact_gap_cm = gaps[gaps.size() / 2];
    } else {
      sc.contact_gap_cm = std::nan("");
    }
    if (sc.train_n < std::max(min_bounces, 8)) continue;
    Eigen::MatrixXd loo(U.rows(), 3);
    for (int j = 0; j < 3; ++j) {
      const OutputFit f = FitOutput(U, D.col(j));
      corr.coef.row(j) = f.coef.transpose();
      loo.col(j) = f.loo;
    }
    corr.active = !corr.coef.isZero(0.0);
    corr.bounces = sc.train_n;
    sc.train_learned_cm_s = RmsVelocityCmS(loo);
    if (Ut.rows() > 0) sc.test_learned_cm_s = RmsVelocityCmS(Dt - Ut * corr.coef.transpose());
  }
  return scores;
}

}  // namespace spinstrike

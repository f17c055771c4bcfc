// EstimateFlight: Levenberg-Marquardt on the drag + Magnus flight model, fixed-size Eigen.
// Parameters at the first point: position p0 [m], velocity v0 [m/s], kw = k_M w [1/s].
// Residuals: (model - measured) / position_sd_cm per axis and point; the prior adds
// (kw - kw_prior) / kw_prior_sd. dp(t)/dp0 = I exactly (the dynamics do not depend on
// position); the velocity and spin columns are forward differences.
#include <Eigen/Cholesky>
#include <array>
#include <cmath>

#include "spinstrike/predict.hpp"

namespace spinstrike {
namespace {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

BallState ToState(const PhysicsParams& ph, const Vec9& theta) {
  BallState s;
  s.p_m = theta.segment<3>(0);
  s.v_mps = theta.segment<3>(3);
  const double k_m = ph.ball.k_magnus_per_rad;
  s.w_radps = k_m > 0.0 ? Eigen::Vector3d(theta.segment<3>(6) / k_m) : Eigen::Vector3d::Zero();
  return s;
}

// The estimator models a spin-free drag term plus kw x v; with k_M = 0 the spin is dropped.
PhysicsParams ModelPhysics(const PhysicsParams& ph) {
  PhysicsParams m = ph;
  if (!(m.ball.k_magnus_per_rad > 0.0)) m.ball.k_magnus_per_rad = 1.0;  // carries kw directly
  return m;
}

struct Workspace {
  std::array<double, kMaxEstimatorPoints> t_ms;
  std::array<Eigen::Vector3d, kMaxEstimatorPoints> meas_cm;
  std::array<Eigen::Vector3d, kMaxEstimatorPoints> base, pert;
};

// Cost of theta; fills ws.base with the model positions.
bool Evaluate(const PhysicsParams& ph, const Vec9& theta, int n, double t0_ms, const EstimatorOptions& o,
              const Eigen::Matrix3d& prior_precision, Workspace& ws,
              std::array<Eigen::Vector3d, kMaxEstimatorPoints>& out, double* cost) {
  if (!PositionsAt(ph, ToState(ph, theta), t0_ms, ws.t_ms.data(), n, out.data(), BounceMode::kNone, o.step_ms))
    return false;
  double c = 0.0;
  for (int i = 0; i < n; ++i) c += (out[static_cast<size_t>(i)] - ws.meas_cm[static_cast<size_t>(i)]).squaredNorm();
  c /= o.position_sd_cm * o.position_sd_cm;
  if (o.fit_spin) {
    const Eigen::Vector3d d = theta.segment<3>(6) - o.kw_prior_per_s;
    c += d.dot(prior_precision * d);
  }
  *cost = c;
  return std::isfinite(c);
}

}  // namespace

Violations EstimatorOptions::Validate() const {
  Violations v;
  if (!(position_sd_cm > 0.0)) v.push_back("position_sd_cm must be > 0");
  if (!(kw_prior_sd_per_s > 0.0)) v.push_back("kw_prior_sd_per_s must be > 0");
  if (!(kw_prior_along_sd_per_s >= 0.0)) v.push_back("kw_prior_along_sd_per_s must be >= 0");
  if (!(kw_prior_vertical_sd_per_s >= 0.0)) v.push_back("kw_prior_vertical_sd_per_s must be >= 0");
  if (!kw_prior_per_s.allFinite()) v.push_back("kw_prior_per_s must be finite");
  if (max_iterations < 1 || max_iterations > 100) v.push_back("max_iterations must be in 1..100");
  if (!(step_ms > 0.0 && step_ms <= 20.0)) v.push_back("step_ms must be in (0, 20]");
  return v;
}

FlightEstimate EstimateFlight(const PhysicsParams& physics, const WorldPoint* points, int n,
                              const EstimatorOptions& o) noexcept {
  FlightEstimate est;
  if (n < 3 || n > kMaxEstimatorPoints || !o.Validate().empty()) return est;  // valid options allocate nothing
  const PhysicsParams ph = ModelPhysics(physics);
  Workspace ws;
  const double t0 = points[0].t_ms;
  for (int i = 0; i < n; ++i) {
    ws.t_ms[static_cast<size_t>(i)] = points[i].t_ms;
    ws.meas_cm[static_cast<size_t>(i)] = {points[i].x_cm, points[i].y_cm, points[i].z_cm};
    if (i > 0 && !(points[i].t_ms > points[i - 1].t_ms)) return est;
    if (!ws.meas_cm[static_cast<size_t>(i)].allFinite()) return est;
  }

  // Initial guess: per-axis quadratic in tau = t - t0 [s].
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  // column per axis
  double tau_mean = 0.0;
  for (int i = 0; i < n; ++i) {
    const double tau = MsToS(points[i].t_ms - t0);
    tau_mean += tau / n;
    const Eigen::Vector3d basis(1.0, tau, tau * tau);
    A += basis * basis.transpose();
    B += basis * CmToM(1.0) * ws.meas_cm[static_cast<size_t>(i)].transpose();
  }
  Vec9 theta = Vec9::Zero();
  {
    const Eigen::Matrix3d coef = A.ldlt().solve(B);  // rows: 1, tau, tau^2
    theta.segment<3>(0) = coef.row(0).transpose();
    theta.segment<3>(3) = coef.row(1).transpose();
    theta.segment<3>(6) = o.kw_prior_per_s;
    if (o.fit_spin && n >= 5) {
      const Eigen::Vector3d acc = 2.0 * coef.row(2).transpose();
      const Eigen::Vector3d v_mid = theta.segment<3>(3) + acc * tau_mean;
      Eigen::Vector3d a_m = acc + physics.ball.k_drag_per_m * v_mid.norm() * v_mid;
      a_m.z() += physics.ball.gravity_mps2;
      if (v_mid.squaredNorm() > 1e-6) theta.segment<3>(6) = v_mid.cross(a_m) / v_mid.squaredNorm();
    }
    if (!theta.allFinite()) return est;
  }
  // Prior precision of kw: isotropic, or tighter along the horizontal heading and/or vertical.
  const double wp = 1.0 / o.kw_prior_sd_per_s;
  Eigen::Matrix3d prior = Eigen::Matrix3d::Identity() * (wp * wp);
  const Eigen::Vector3d h_xy(theta(3), theta(4), 0.0);
  if (o.kw_prior_along_sd_per_s > 0.0 && h_xy.norm() > 1e-3) {
    const Eigen::Vector3d h = h_xy.normalized();
    const double wa = 1.0 / o.kw_prior_along_sd_per_s;
    prior += (wa * wa - wp * wp) * h * h.transpose();
  }
  if (o.kw_prior_vertical_sd_per_s > 0.0) {
    const double wv = 1.0 / o.kw_prior_vertical_sd_per_s;
    prior(2, 2) += wv * wv - wp * wp;  // e_z is orthogonal to the horizontal heading
  }

  double cost = 0.0;
  if (!Evaluate(ph, theta, n, t0, o, prior, ws, ws.base, &cost)) return est;
  double lambda = 1e-4;
  constexpr double kDv = 1e-4;   // m/s
  constexpr double kDkw = 1e-4;  // 1/s
  const double w_res = 1.0 / o.position_sd_cm;
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    // Normal equations J^T J and J^T r, accumulated point by point.
    Mat9 jtj = Mat9::Zero();
    Vec9 jtr = Vec9::Zero();
    Eigen::Matrix<double, 3, 9> jac_block[kMaxEstimatorPoints];
    for (int i = 0; i < n; ++i) {
      jac_block[i].setZero();
      jac_block[i].block<3, 3>(0, 0) = Eigen::Matrix3d::Identity() * (MToCm(1.0) * w_res);
    }
    const int cols = o.fit_spin ? 9 : 6;
    for (int c = 3; c < cols; ++c) {
      Vec9 tp = theta;
      const double d = c < 6 ? kDv : kDkw;
      tp[c] += d;
      double unused = 0.0;
      if (!Evaluate(ph, tp, n, t0, o, prior, ws, ws.pert, &unused)) return est;
      for (int i = 0; i < n; ++i)
        jac_block[i].col(c) = (ws.pert[static_cast<size_t>(i)] - ws.base[static_cast<size_t>(i)]) * (w_res / d);
    }
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d r = (ws.base[static_cast<size_t>(i)] - ws.meas_cm[static_cast<size_t>(i)]) * w_res;
      jtj.noalias() += jac_block[i].transpose() * jac_block[i];
      jtr.noalias() += jac_block[i].transpose() * r;
    }
    if (o.fit_spin) {
      jtj.block<3, 3>(6, 6) += prior;
      jtr.segment<3>(6) += prior * (theta.segment<3>(6) - o.kw_prior_per_s);
    } else {
      for (int k = 6; k < 9; ++k) jtj(k, k) = 1.0;  // kw held: zero step
    }
    bool accepted = false;
    for (int tries = 0; tries < 8 && !accepted; ++tries) {
      Mat9 damped = jtj;
      for (int k = 0; k < 9; ++k) damped(k, k) *= 1.0 + lambda;
      const Vec9 step = -damped.ldlt().solve(jtr);
      if (!step.allFinite()) return est;
      Vec9 trial = theta + step;
      if (!o.fit_spin) trial.segment<3>(6) = theta.segment<3>(6);
      double trial_cost = 0.0;
      if (Evaluate(ph, trial, n, t0, o, prior, ws, ws.pert, &trial_cost) && trial_cost <= cost) {
        const double gain = cost - trial_cost;
        theta = trial;
        ws.base = ws.pert;
        cost = trial_cost;
        lambda = std::max(lambda * 0.3, 1e-9);
        accepted = true;
        if (gain < 1e-9 * (1.0 + cost)) it = o.max_iterations;  // converged
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) break;
  }

  double ss = 0.0;
  for (int i = 0; i < n; ++i) ss += (ws.base[static_cast<size_t>(i)] - ws.meas_cm[static_cast<size_t>(i)]).squaredNorm();
  est.rms_cm = std::sqrt(ss / n);
  est.kw_per_s = theta.segment<3>(6);
  BallState s0 = ToState(ph, theta);
  est.state = Advance(ph, s0, points[n - 1].t_ms - t0, BounceMode::kNone, o.step_ms);
  // Report the spin in the caller's physics (w = kw / k_M; zero when k_M is 0).
  est.state.w_radps = physics.ball.k_magnus_per_rad > 0.0
                          ? Eigen::Vector3d(est.kw_per_s / physics.ball.k_magnus_per_rad)
                          : Eigen::Vector3d::Zero();
  est.t_ms = points[n - 1].t_ms;
  est.points = n;
  est.iterations = std::min(it, o.max_iterations);
  est.ok = est.state.p_m.allFinite() && est.state.v_mps.allFinite() && est.kw_per_s.allFinite();
  return est;
}

}  // namespace spinstrike

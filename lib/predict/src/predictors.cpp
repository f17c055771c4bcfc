// Physics predictor at the feature point and the progressive refinement.
#include <cmath>

#include "spinstrike/predict.hpp"

namespace spinstrike {

Violations RefineOptions::Validate() const {
  Violations v;
  if (!(deadline_ms >= 0.0 && deadline_ms <= 2000.0)) v.push_back("deadline_ms must be in [0, 2000]");
  if (min_post_bounce_points < 2 || min_post_bounce_points > 50) v.push_back("min_post_bounce_points must be in 2..50");
  if (!(bounce_guard_ms >= 0.0 && bounce_guard_ms <= 100.0)) v.push_back("bounce_guard_ms must be in [0, 100]");
  return v;
}

PhysicsPrediction PredictPhysics(const Regressors& regs, const WorldPoint* points, int n) noexcept {
  PhysicsPrediction out;
  const int k = regs.feature_point;
  if (k < 3 || n < k) return out;
  out.flight = EstimateFlight(regs.physics, points, k, regs.estimator);
  if (!out.flight.ok) return out;
  out.crossing =
      PropagateToPlane(regs.physics, out.flight.state, out.flight.t_ms, regs.y_hp_cm, 1.0, 2000.0, kPredictionBounce);
  if (!out.crossing.ok) return out;
  out.prediction.ok = true;
  out.prediction.x_hp_cm = out.crossing.x_cm;
  out.prediction.z_hp_cm = out.crossing.z_cm;
  out.prediction.t_h_ms = out.crossing.t_ms - points[k - 1].t_ms;
  return out;
}

RefiningPredictor::RefiningPredictor(const Regressors& regs, SpinClass spin) noexcept : regs_(&regs), spin_(spin) {}

void RefiningPredictor::Reset() noexcept {
  n_ = 0;
  committed_ = false;
  have_feature_prediction_ = false;
  pre_ = FlightEstimate{};
  t_bounce_ms_ = 0;
  latest_ = Update{};
}

void RefiningPredictor::SetFeaturePointPrediction(const Prediction& p) noexcept {
  feature_prediction_ = p;
  have_feature_prediction_ = p.ok;
  if (n_ == regs_->feature_point && p.ok && !committed_) {
    latest_.ok = true;
    latest_.prediction = p;
    latest_.t_contact_ms = t_feature_ms_ + p.t_h_ms;
  }
}

RefiningPredictor::Update RefiningPredictor::AddPoint(const WorldPoint& point) noexcept {
  if (committed_) return latest_;
  if (n_ >= kMaxEstimatorPoints || (n_ > 0 && !(point.t_ms > points_[static_cast<size_t>(n_ - 1)].t_ms))) return latest_;
  points_[static_cast<size_t>(n_++)] = point;
  if (n_ < regs_->feature_point) return latest_;
  if (n_ == regs_->feature_point) t_feature_ms_ = point.t_ms;
  Update u = Predict();
  if (u.ok) {
    latest_ = u;
  } else if (latest_.ok) {
    latest_.t_latest_ms = point.t_ms;  // keep the last good prediction
  }
  if (latest_.ok && latest_.t_contact_ms - point.t_ms <= regs_->refine.deadline_ms) {
    committed_ = true;
    latest_.committed = true;
  }
  return latest_;
}

RefiningPredictor::Update RefiningPredictor::Predict() noexcept {
  Update u;
  const Regressors& r = *regs_;
  const double t_now = points_[static_cast<size_t>(n_ - 1)].t_ms;
  u.t_latest_ms = t_now;
  // Pre-bounce points: before the predicted bounce less the guard (all while none is known).
  const double guard = r.refine.bounce_guard_ms;
  int n_pre = 0;
  while (n_pre < n_ && (!(t_bounce_ms_ > 0) || points_[static_cast<size_t>(n_pre)].t_ms < t_bounce_ms_ - guard)) ++n_pre;
  if (n_pre >= 3 && (n_pre != pre_.points || !pre_.ok)) {
    const FlightEstimate e = EstimateFlight(r.physics, points_.data(), n_pre, r.estimator);
    if (e.ok) pre_ = e;
  }
  if (!pre_.ok) return u;
  const PlaneCrossing pre_cross =
      PropagateToPlane(r.physics, pre_.state, pre_.t_ms, r.y_hp_cm, 1.0, 2000.0, kPredictionBounce);
  if (!pre_cross.ok) return u;
  if (pre_cross.bounces > 0) t_bounce_ms_ = pre_cross.t_bounce_ms;
  PlaneCrossing best = pre_cross;

  // Post-bounce points: after the bounce plus the guard.
  if (pre_cross.bounces > 0) {
    int first_post = n_pre;
    while (first_post < n_ && points_[static_cast<size_t>(first_post)].t_ms <= t_bounce_ms_ + guard) ++first_post;
    const int n_post = n_ - first_post;
    if (n_post >= r.refine.min_post_bounce_points) {
      EstimatorOptions o = r.estimator;
      o.kw_prior_per_s = r.physics.ball.k_magnus_per_rad * pre_cross.after_bounce.w_radps;
      const FlightEstimate post = EstimateFlight(r.physics, points_.data() + first_post, n_post, o);
      if (post.ok) {
        const PlaneCrossing c = PropagateToPlane(r.physics, post.state, post.t_ms, r.y_hp_cm);  // bounced already
        if (c.ok) {
          best = c;
          u.post_bounce = true;
        }
      }
    }
  }
  u.ok = true;
  u.prediction.ok = true;
  u.prediction.x_hp_cm = best.x_cm;
  u.prediction.z_hp_cm = best.z_cm;
  u.prediction.t_h_ms = best.t_ms - t_feature_ms_;
  u.t_contact_ms = best.t_ms;
  return u;
}

}  // namespace spinstrike

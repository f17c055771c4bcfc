// Physics predictor at the feature point and the progressive refinement.
#include <algorithm>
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

EstimatorOptions LearnedSpinPrior::Apply(const EstimatorOptions& base, const Eigen::Vector3d& v_mps) const noexcept {
  if (!active || !v_mps.allFinite()) return base;
  EstimatorOptions o = base;
  Eigen::Vector4d u;
  u << 1.0, v_mps;
  o.kw_prior_per_s = coef * u;
  // Axes as EstimateFlight's prior has them: isotropic (x, the top/backspin axis of a ball
  // flying along -Y), along the horizontal heading (y), vertical (z).
  o.kw_prior_sd_per_s = std::max(sd_per_s.x(), 0.01);
  o.kw_prior_along_sd_per_s = std::max(sd_per_s.y(), 0.01);
  o.kw_prior_vertical_sd_per_s = std::max(sd_per_s.z(), 0.01);
  return o;
}

namespace {

// The options of the second fit with the learned spin prior, after a first fit `first`:
// true and the prior's for a flight whose first bounce (propagated from the first fit) is on
// the robot's half; false and the estimator's own otherwise (served balls, no spin prior).
bool PriorOptions(const Regressors& regs, const PhysicsParams& physics, const FlightEstimate& first,
                  EstimatorOptions* options) noexcept {
  *options = regs.estimator;
  if (!first.ok || !regs.spin_prior.active) return false;
  const PlaneCrossing c =
      PropagateToPlane(physics, first.state, first.t_ms, regs.y_hp_cm, 1.0, 2000.0, kPredictionBounce);
  if (c.bounces > 0 && HalfAt(physics.geometry, c.after_bounce.p_m) == TableHalf::kLauncher) return false;
  *options = regs.spin_prior.Apply(regs.estimator, first.state.v_mps);
  return true;
}

// The fit of points[0..k): with the learned spin prior, a second fit centred where the first
// one's velocity puts the spin.
FlightEstimate FitWithPrior(const Regressors& regs, const PhysicsParams& physics, const WorldPoint* points,
                            int k) noexcept {
  const FlightEstimate first = EstimateFlight(physics, points, k, regs.estimator);
  EstimatorOptions o;
  if (!PriorOptions(regs, physics, first, &o)) return first;
  const FlightEstimate second = EstimateFlight(physics, points, k, o);
  return second.ok ? second : first;
}

}  // namespace

PhysicsPrediction PredictPhysics(const Regressors& regs, const WorldPoint* points, int n) noexcept {
  PhysicsPrediction out;
  const int k = regs.feature_point;
  if (k < 3 || n < k) return out;
  out.flight = FitWithPrior(regs, regs.physics, points, k);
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

RefiningPredictor::RefiningPredictor(const Regressors& regs, SpinClass spin) noexcept
    : regs_(&regs), physics_(regs.physics), spin_(spin), pre_options_(regs.estimator) {
  physics_.bounce = regs.learned_bounce;
}

void RefiningPredictor::Reset() noexcept {
  n_ = 0;
  committed_ = false;
  have_feature_prediction_ = false;
  pre_ = FlightEstimate{};
  pre_options_ = regs_->estimator;
  t_bounce_ms_.fill(0.0);
  segments_.fill(SegmentFit{});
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
  if (n_ == regs_->feature_point) {
    t_feature_ms_ = point.t_ms;
    pre_options_ = regs_->estimator;
    if (regs_->spin_prior.active)
      PriorOptions(*regs_, regs_->physics, EstimateFlight(physics_, points_.data(), n_, regs_->estimator), &pre_options_);
  }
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
  const double guard = r.refine.bounce_guard_ms;
  auto t_at = [this](int i) { return points_[static_cast<size_t>(i)].t_ms; };
  // Flight segments between bounces. Segment s holds the points after bounce s-1 (plus the
  // guard) and before bounce s (less the guard), bounce s as segment s's own fit predicted it
  // at the previous update (all remaining points while none is known). Segment 0 is the
  // pre-bounce fit propagated through the first bounce on the table's plane; each later one
  // is fitted once it has min_post_bounce_points, with the spin the bounce model carries
  // over as its prior, and replaces the prediction: a served ball (first bounce on the
  // launcher's half) or a slow one keeps refining through every bounce before the plane.
  PlaneCrossing best;
  int begin = 0;
  Eigen::Vector3d kw_prior = r.estimator.kw_prior_per_s;
  for (int seg = 0; seg < kMaxSegments; ++seg) {
    const double t_bounce = t_bounce_ms_[static_cast<size_t>(seg)];
    int end = begin;
    while (end < n_ && (!(t_bounce > 0) || t_at(end) < t_bounce - guard)) ++end;
    FlightEstimate e;
    PlaneCrossing c;
    if (seg == 0) {
      if (end >= 3 && (end != pre_.points || !pre_.ok)) {
        const FlightEstimate fit = EstimateFlight(physics_, points_.data(), end, pre_options_);
        if (fit.ok) pre_ = fit;
      }
      if (!pre_.ok) return u;
      e = pre_;
      c = PropagateToPlane(physics_, e.state, e.t_ms, r.y_hp_cm, 1.0, 2000.0, kPredictionBounce);
    } else {
      if (end - begin < r.refine.min_post_bounce_points) break;
      SegmentFit& sf = segments_[static_cast<size_t>(seg)];
      if (sf.begin != begin || sf.end != end || sf.kw_prior != kw_prior) {
        EstimatorOptions o = r.estimator;
        o.kw_prior_per_s = kw_prior;
        sf.begin = begin;
        sf.end = end;
        sf.kw_prior = kw_prior;
        sf.fit = EstimateFlight(physics_, points_.data() + begin, end - begin, o);
        sf.crossing = sf.fit.ok ? PropagateToPlane(physics_, sf.fit.state, sf.fit.t_ms, r.y_hp_cm) : PlaneCrossing{};
      }
      if (!sf.fit.ok) break;
      e = sf.fit;
      c = sf.crossing;
    }
    if (!c.ok) {
      // The model flight misses the plane after a bounce (its bounce turns a backspin ball
      // back, or a later model bounce falls off the table's outline): the bounce itself is
      // still known, now or from an earlier update, and the measured points after it still
      // refine, with the spin the model carries through it as their prior.
      const bool bounced = c.bounces > 0;
      if (bounced) t_bounce_ms_[static_cast<size_t>(seg)] = c.t_bounce_ms;
      const double tb = t_bounce_ms_[static_cast<size_t>(seg)];
      if (!(tb > 0)) {
        if (seg == 0) return u;
        break;
      }
      const BallState after = bounced ? c.after_bounce
                                      : Advance(physics_, e.state, std::max(0.0, tb + guard - e.t_ms),
                                                seg == 0 ? kPredictionBounce : BounceMode::kTable);
      begin = end;
      while (begin < n_ && t_at(begin) <= tb + guard) ++begin;
      kw_prior = physics_.ball.k_magnus_per_rad * after.w_radps;
      continue;
    }
    best = c;
    u.post_bounce = seg > 0;
    if (c.bounces == 0) break;
    t_bounce_ms_[static_cast<size_t>(seg)] = c.t_bounce_ms;
    begin = end;
    while (begin < n_ && t_at(begin) <= c.t_bounce_ms + guard) ++begin;
    kw_prior = physics_.ball.k_magnus_per_rad * c.after_bounce.w_radps;
  }
  if (!best.ok) return u;
  u.ok = true;
  u.prediction.ok = true;
  u.prediction.x_hp_cm = best.x_cm;
  u.prediction.z_hp_cm = best.z_cm;
  u.prediction.t_h_ms = best.t_ms - t_feature_ms_;
  u.t_contact_ms = best.t_ms;
  return u;
}

}  // namespace spinstrike

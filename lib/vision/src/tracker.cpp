#include <cmath>

#include "spinstrike/vision.hpp"

namespace spinstrike {

BallTracker::BallTracker(const DetectorOptions& config) : detector_(config) {}

void BallTracker::Reset() noexcept {
  count_ = 0;
  missed_ = 0;
}

std::optional<ImagePrediction> BallTracker::Predict(double t_ms) const noexcept {
  if (count_ == 0) return std::nullopt;
  const Sample& last = history_[2];
  ImagePrediction p;
  p.radius_px = last.radius_px;
  if (count_ == 1) {
    // Velocity unknown: a wide window around the last position.
    p.u_px = last.u_px;
    p.v_px = last.v_px;
    p.margin_px = detector_.config().roi_max_margin_px;
    return p;
  }
  const Sample& prev = history_[1];
  const double dt_last = last.t_ms - prev.t_ms;
  if (!(dt_last > 0.0)) {
    p.u_px = last.u_px;
    p.v_px = last.v_px;
    p.margin_px = detector_.config().roi_max_margin_px;
    return p;
  }
  const double vu = (last.u_px - prev.u_px) / dt_last, vv = (last.v_px - prev.v_px) / dt_last;
  const double t = t_ms;
  if (count_ >= 3 && history_[0].t_ms < prev.t_ms) {
    // Quadratic (constant acceleration) through the last three samples, Lagrange form.
    const double t0 = history_[0].t_ms, t1 = prev.t_ms, t2 = last.t_ms;
    const double l0 = (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2));
    const double l1 = (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2));
    const double l2 = (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
    p.u_px = l0 * history_[0].u_px + l1 * prev.u_px + l2 * last.u_px;
    p.v_px = l0 * history_[0].v_px + l1 * prev.v_px + l2 * last.v_px;
  } else {
    p.u_px = last.u_px + vu * (t - last.t_ms);
    p.v_px = last.v_px + vv * (t - last.t_ms);
  }
  // A bounce or a wrong acceleration can move the ball by about its own motion per frame.
  p.margin_px = 2.0 + 0.5 * std::hypot(vu, vv) * std::abs(t - last.t_ms);
  return p;
}

Detection BallTracker::Track(const cv::Mat& bgr, double t_ms) noexcept {
  const std::optional<ImagePrediction> prediction = Predict(t_ms);
  Detection d = detector_.Detect(bgr, prediction);
  if (!d.found) {
    if (d.status == DetectStatus::kEmptyImage || d.status == DetectStatus::kWrongImageType ||
        d.status == DetectStatus::kInvalidConfig || d.status == DetectStatus::kInternalError)
      return d;  // not evidence about the ball
    if (++missed_ > detector_.config().max_missed_frames) Reset();
    return d;
  }
  if (prediction && d.full_frame) {
    // Found away from the window: a different ball or a new throw, so a new track.
    const double half = detector_.config().roi_radius_factor * prediction->radius_px +
                        detector_.config().roi_margin_px + prediction->margin_px;
    if (std::hypot(d.u_px - prediction->u_px, d.v_px - prediction->v_px) > half) count_ = 0;
  }
  if (count_ > 0 && !(t_ms > history_[2].t_ms)) count_ = 0;  // time went backwards
  history_[0] = history_[1];
  history_[1] = history_[2];
  history_[2] = Sample{t_ms, d.u_px, d.v_px, d.radius_px};
  count_ = std::min(count_ + 1, 3);
  missed_ = 0;
  return d;
}

}  // namespace spinstrike

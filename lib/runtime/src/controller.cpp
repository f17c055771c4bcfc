// The runtime controller: tracking (extract-dataset's segmentation rules on fixed-size
// buffers), planning at the feature point, refinement until the commit deadline.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "spinstrike/runtime.hpp"

namespace spinstrike {
namespace {

using Eigen::Vector3d;

Vector3d P(const TrackPoint& p) { return {p.x_cm, p.y_cm, p.z_cm}; }

bool Finite(double v) { return std::isfinite(v); }

void Check(std::vector<std::string>* out, bool ok, const std::string& what) {
  if (!ok) out->push_back(what);
}

}  // namespace

const char* ToString(FrameStatus status) noexcept {
  switch (status) {
    case FrameStatus::kAccepted: return "accepted";
    case FrameStatus::kPending: return "pending";
    case FrameStatus::kNoMeasurement: return "no_measurement";
    case FrameStatus::kNotFinite: return "not_finite";
    case FrameStatus::kTimeBackwards: return "time_backwards";
    case FrameStatus::kImpossibleJump: return "impossible_jump";
  }
  return "unknown";
}

const char* ToString(ThrowState state) noexcept {
  switch (state) {
    case ThrowState::kIdle: return "idle";
    case ThrowState::kTracking: return "tracking";
    case ThrowState::kPlanned: return "planned";
    case ThrowState::kCommitted: return "committed";
  }
  return "unknown";
}

std::string TrackerOptions::Validate() const {
  if (!(max_gap_ms > 0) || !Finite(max_gap_ms)) return "max_gap_ms: expected > 0";
  if (!(gate_cm > 0) || !Finite(gate_cm)) return "gate_cm: expected > 0";
  if (!(gate_cm_per_s >= 0) || !Finite(gate_cm_per_s)) return "gate_cm_per_s: expected >= 0";
  if (!(max_speed_cm_s > 0) || !Finite(max_speed_cm_s)) return "max_speed_cm_s: expected > 0";
  if (!(new_launch_dy_cm > 0) || !Finite(new_launch_dy_cm)) return "new_launch_dy_cm: expected > 0";
  if (min_points < 3) return "min_points: expected >= 3";
  if (!(ball_radius_cm > 0) || !Finite(ball_radius_cm)) return "ball_radius_cm: expected > 0";
  return "";
}

std::vector<std::string> RuntimeParams::Validate() const {
  std::vector<std::string> out;
  const Regressors& r = regressors;
  Check(&out, Finite(r.y_hp_cm), "regressors.yml: y_hp_cm: not finite");
  Check(&out, r.feature_point >= 3 && r.feature_point <= kMaxEstimatorPoints,
        "regressors.yml: feature_point: expected 3.." + std::to_string(kMaxEstimatorPoints));
  Check(&out, r.has_class[0] || r.has_class[1] || r.has_class[2], "regressors.yml: models: no spin class has models");
  for (int c = 0; c < kSpinClassCount; ++c) {
    if (!r.has_class[static_cast<size_t>(c)]) continue;
    const ClassModels& m = r.models[static_cast<size_t>(c)];
    const std::string key = std::string("regressors.yml: models.") + ToString(static_cast<SpinClass>(c));
    Check(&out, m.paper_z_hp.Valid() && !m.paper_z_hp.empty(), key + ".paper.z_hp: missing or invalid");
    Check(&out, m.paper_t_h.Valid() && !m.paper_t_h.empty(), key + ".paper.t_h: missing or invalid");
    for (const LinearModel* lm : {&m.paper_z_hp, &m.paper_t_h, &m.hybrid_z_hp, &m.hybrid_t_h, &m.hybrid_x_hp})
      for (double v : lm->coef) Check(&out, Finite(v), key + ": a coefficient is not finite");
  }
  Check(&out, r.has_class[static_cast<size_t>(r.ModelClass(SpinClass::kNone))],
        "regressors.yml: none_uses: names a class without models");
  if (r.primary == PredictorKind::kHybrid) Check(&out, r.HasHybrid(), "regressors.yml: primary: hybrid but no hybrid models");
  if (std::string e = r.estimator.Validate(); !e.empty()) out.push_back("regressors.yml: estimator." + e);
  if (std::string e = r.refine.Validate(); !e.empty()) out.push_back("regressors.yml: refine." + e);
  const BallModel& b = r.physics.ball;
  Check(&out, Finite(b.k_drag_per_m) && b.k_drag_per_m >= 0 && b.k_drag_per_m < 10, "regressors.yml: physics.k_drag: expected 0..10 1/m");
  Check(&out, Finite(b.gravity_mps2) && b.gravity_mps2 > 0, "regressors.yml: physics.gravity: expected > 0");
  for (const std::string& e : ValidateFuzzyParams(fuzzy)) out.push_back("fuzzy.yml: " + e);
  for (const std::string& e : ValidateRobotParams(robot)) out.push_back("robot.yml: " + e);
  if (std::string e = features.Validate(); !e.empty()) out.push_back("features: " + e);
  if (std::string e = spin.Validate(); !e.empty()) out.push_back("spin: " + e);
  if (std::string e = tracker.Validate(); !e.empty()) out.push_back("tracker: " + e);
  // The files must belong together.
  if (!(std::abs(robot.hitting_plane_y_cm - r.y_hp_cm) <= 1e-6)) {
    std::ostringstream ss;
    ss << "robot.yml: hitting_plane_y_cm: " << robot.hitting_plane_y_cm << " differs from regressors.yml y_hp_cm "
       << r.y_hp_cm << " (not one hitting plane)";
    out.push_back(ss.str());
  }
  Check(&out, features.point == r.feature_point,
        "features: point: " + std::to_string(features.point) + " differs from regressors.yml feature_point " +
            std::to_string(r.feature_point));
  Check(&out, spin.min_points <= r.feature_point,
        "spin: min_points: more than the feature point's " + std::to_string(r.feature_point) + " points");
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    const FuzzyVariable& t = fuzzy.For(c).tilt_deg;
    if (t.min < robot.tilt_min_deg - 1e-9 || t.max > robot.tilt_max_deg + 1e-9) {
      std::ostringstream ss;
      ss << "fuzzy.yml: " << ToString(c) << ".tilt_deg: universe [" << t.min << ", " << t.max
         << "] exceeds robot.yml tilt_deg limits [" << robot.tilt_min_deg << ", " << robot.tilt_max_deg << "]";
      out.push_back(ss.str());
    }
  }
  return out;
}

Result<std::unique_ptr<Controller>> Controller::Create(const RuntimeParams& params) {
  std::vector<std::string> problems = params.Validate();
  auto tilt = TiltController::Create(params.fuzzy);
  if (!tilt && problems.empty()) problems.push_back("fuzzy.yml: " + tilt.error().message);
  if (!problems.empty()) {
    std::string msg = "runtime parameters: " + std::to_string(problems.size()) + " problem(s): ";
    for (size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : "") + problems[i];
    return Error{msg};
  }
  return std::unique_ptr<Controller>(new Controller(params, *tilt));
}

Controller::Controller(const RuntimeParams& params, const TiltController& tilt) noexcept
    : params_(params), tilt_(tilt), refiner_(params_.regressors, SpinClass::kTop),
      g_cm_s2_(MToCm(params.features.model.gravity_m_s2)) {}

const TrackPoint& Controller::Recent(int back) const noexcept {
  return recent_[static_cast<size_t>((n_ - 1 - back) & 3)];
}

// Gating as extract-dataset's Segmenter::Consistent: mean velocity over the last <= 4
// points corrected with gravity, reflected through the table.
bool Controller::Consistent(const TrackPoint& p) const noexcept {
  const TrackerOptions& o = params_.tracker;
  const TrackPoint& last = Recent(0);
  const double dt = MsToS(p.t_ms - last.t_ms);
  const Vector3d a(0, 0, -g_cm_s2_);
  Vector3d pred = P(last);
  if (n_ >= 2) {
    const TrackPoint& first = Recent(std::min(n_, 4) - 1);
    const double span = MsToS(last.t_ms - first.t_ms);
    const Vector3d v = (P(last) - P(first)) / span + a * (0.5 * span);
    pred += v * dt + 0.5 * a * dt * dt;
    if (pred.z() < o.ball_radius_cm) pred.z() = o.ball_radius_cm + 0.9 * (o.ball_radius_cm - pred.z());
  }
  const double gate = n_ >= 2 ? o.gate_cm + o.gate_cm_per_s * MsToS(p.t_ms - last.t_ms)
                              : o.max_speed_cm_s * dt + o.gate_cm;
  return (P(p) - pred).norm() <= gate;
}

bool Controller::Triple(const TrackPoint& a, const TrackPoint& b, const TrackPoint& c) const noexcept {
  const TrackerOptions& o = params_.tracker;
  const double dab = MsToS(b.t_ms - a.t_ms), dbc = MsToS(c.t_ms - b.t_ms);
  if (!(dab > 0) || !(dbc > 0)) return false;
  const Vector3d v = (P(b) - P(a)) / dab;
  if (v.norm() > o.max_speed_cm_s) return false;
  const Vector3d g(0, 0, -g_cm_s2_);
  const Vector3d pred = P(b) + (v + g * (0.5 * dab)) * dbc + 0.5 * g * dbc * dbc;
  return (P(c) - pred).norm() <= o.gate_cm + o.gate_cm_per_s * dbc;
}

void Controller::PopPool() noexcept {
  for (int i = 1; i < pool_n_; ++i) pool_[static_cast<size_t>(i - 1)] = pool_[static_cast<size_t>(i)];
  --pool_n_;
}

void Controller::StartTrack(const TrackPoint* pts, int count) noexcept {
  n_ = 0;
  refiner_.Reset();
  command_ = StrikeCommand{};
  state_ = ThrowState::kTracking;
  for (int i = 0; i < count; ++i) Append(pts[i]);
}

// As Segmenter::TryStart: three consistent pool points ending with the newest start a
// track; while a track is active only a new launch replaces it, else the active ball is
// re-acquired with those points.
void Controller::TryStart() noexcept {
  const int m = pool_n_;
  if (m < 3) return;
  const TrackPoint c = pool_[static_cast<size_t>(m - 1)];
  for (int j = m - 1; j-- > 1;) {
    for (int i = j; i-- > 0;) {
      const TrackPoint a = pool_[static_cast<size_t>(i)], b = pool_[static_cast<size_t>(j)];
      if (!Triple(a, b, c)) continue;
      if (n_ > 0 && !(a.y_cm > Recent(0).y_cm + params_.tracker.new_launch_dy_cm)) {
        const TrackPoint& last = Recent(0);
        const double dt = MsToS(a.t_ms - last.t_ms);
        if (!(dt > 0) || (P(a) - P(last)).norm() > params_.tracker.max_speed_cm_s * dt + params_.tracker.gate_cm)
          continue;
        pool_n_ = 0;
        Append(a);
        Append(b);
        Append(c);
        return;
      }
      Close();
      pool_n_ = 0;
      const TrackPoint start[3] = {a, b, c};
      StartTrack(start, 3);
      return;
    }
  }
}

void Controller::Append(const TrackPoint& p) noexcept {
  if (n_ < kMaxTrack) track_[static_cast<size_t>(n_)] = p;
  recent_[static_cast<size_t>(n_ & 3)] = p;
  ++n_;
  const int k = params_.regressors.feature_point;
  const bool refining = params_.refine && state_ != ThrowState::kCommitted;
  RefiningPredictor::Update u;
  if (refining && n_ <= kMaxTrack) u = refiner_.AddPoint({p.t_ms, p.x_cm, p.y_cm, p.z_cm});
  if (n_ == k && state_ == ThrowState::kTracking) {
    command_ = Plan(track_.data(), n_);
    if (refining && command_.primary.ok) refiner_.SetFeaturePointPrediction(command_.primary);
    if (refining) {
      u = refiner_.latest();
      command_.refined = u.ok ? u.prediction : Prediction{};
    }
    state_ = ThrowState::kPlanned;
    events_ |= kEventPlanned;
    // A feature-point prediction inside the deadline commits at once (RefiningPredictor).
    if (!params_.refine || refiner_.committed() ||
        (command_.ok && command_.t_contact_ms - p.t_ms <= params_.regressors.refine.deadline_ms)) {
      command_.committed = true;
      state_ = ThrowState::kCommitted;
      events_ |= kEventCommitted;
    }
    return;
  }
  if (state_ == ThrowState::kPlanned && refining && u.ok) {
    command_.refined = u.prediction;
    command_.points = n_;
    command_.t_contact_ms = u.t_contact_ms;
    command_.t_latest_ms = u.t_latest_ms;
    // Re-plan the joints for the refined contact (same tilt law, new z_hp).
    const Prediction& r = u.prediction;
    const TiltResult tilt = tilt_.Evaluate(command_.spin, r.z_hp_cm, command_.spin_az_vy_per_s);
    command_.tilt_status = tilt.status;
    if (tilt.status == TiltStatus::kOk) command_.tilt_deg = tilt.tilt_deg;
    command_.plan = PlanStrike(params_.robot, r.x_hp_cm, r.z_hp_cm, u.t_contact_ms, command_.tilt_deg);
    command_.ok = tilt.status == TiltStatus::kOk && command_.plan.status == KinematicsStatus::kOk;
    events_ |= kEventRefined;
    if (u.committed) {
      command_.committed = true;
      state_ = ThrowState::kCommitted;
      events_ |= kEventCommitted;
    }
  }
}

void Controller::Close() noexcept {
  if (n_ == 0) return;
  if (n_ >= params_.tracker.min_points) {
    last_throw_id_ = ++throws_;
    last_command_ = command_;
    events_ |= kEventThrowEnded;
  }
  if (state_ == ThrowState::kTracking) events_ |= kEventTrackLost;
  n_ = 0;
  state_ = ThrowState::kIdle;
}

void Controller::Finish() noexcept {
  events_ = 0;
  Close();
  pool_n_ = 0;
}

FrameStatus Controller::Update(const Frame& f) noexcept {
  events_ = 0;
  if (!Finite(f.t_ms)) return FrameStatus::kNotFinite;
  if (have_last_t_ && !(f.t_ms > last_t_ms_)) {
    // One corrupt far-future time would otherwise make every later frame "backwards" and
    // stop the controller for good (found by tests/reliability): after a run of them the
    // clock counts as reset, the current throw is closed and tracking starts again.
    if (++backwards_run_ < kClockResyncFrames) return FrameStatus::kTimeBackwards;
    Close();
    pool_n_ = 0;
    have_last_t_ = false;
  }
  backwards_run_ = 0;
  if (f.valid && !(Finite(f.x_cm) && Finite(f.y_cm) && Finite(f.z_cm))) return FrameStatus::kNotFinite;
  have_last_t_ = true;
  last_t_ms_ = f.t_ms;
  const double max_gap = params_.tracker.max_gap_ms;
  while (pool_n_ > 0 && f.t_ms - pool_[0].t_ms > max_gap) PopPool();
  if (n_ > 0 && f.t_ms - Recent(0).t_ms > max_gap) Close();
  if (!f.valid) return FrameStatus::kNoMeasurement;
  const TrackPoint p{f.t_ms, f.x_cm, f.y_cm, f.z_cm};
  if (n_ > 0 && Consistent(p)) {
    Append(p);
    return FrameStatus::kAccepted;
  }
  const bool jump = n_ > 0;
  if (pool_n_ == kPoolSize) PopPool();
  pool_[static_cast<size_t>(pool_n_++)] = p;
  const int before = n_;
  TryStart();
  if (n_ != before || (n_ > 0 && pool_n_ == 0)) return FrameStatus::kAccepted;
  return jump ? FrameStatus::kImpossibleJump : FrameStatus::kPending;
}

StrikeCommand Controller::Plan(const TrackPoint* pts, int count) const noexcept {
  StrikeCommand c;
  const Regressors& regs = params_.regressors;
  const int k = regs.feature_point;
  c.points = count;
  if (count < k) return c;
  c.t11_ms = pts[k - 1].t_ms;
  c.t_latest_ms = c.t11_ms;
  // Features and spin class: the extract-dataset calls, on the first k points.
  PointFeatures f;
  if (ComputeFeatures(pts, k, params_.features, &f) != FitStatus::kOk) return c;
  const SpinResult spin = ClassifySpin(pts, k, params_.spin);
  c.spin = spin.spin;
  c.spin_score = spin.score;
  c.spin_az_vy_per_s = f.az_vy11;
  // Predictors: the evaluate-dataset calls.
  const PlaneFeatures pf{f.x2, f.y2, f.z2, f.x11, f.y11, f.z11, f.vx11, f.vy11, f.vz11, f.az11, f.az_vy11};
  PhysicsPrediction ph;
  const bool need_physics = params_.all_predictors || regs.HasHybrid() || regs.primary != PredictorKind::kPaper;
  if (need_physics) {
    std::array<MeasuredPoint, kMaxEstimatorPoints> mp;
    for (int i = 0; i < k; ++i) mp[static_cast<size_t>(i)] = {pts[i].t_ms, pts[i].x_cm, pts[i].y_cm, pts[i].z_cm};
    ph = PredictPhysics(regs, mp.data(), k);
    c.physics = ph.prediction;
  }
  const FeatureVector x = MakeFeatures(pf, regs.y_hp_cm, ph.prediction.ok ? &ph : nullptr);
  c.paper = PredictPaper(regs, c.spin, x);
  if (regs.HasHybrid()) c.hybrid = PredictHybrid(regs, c.spin, x);
  c.primary = regs.primary == PredictorKind::kPaper ? c.paper : regs.primary == PredictorKind::kPhysics ? c.physics : c.hybrid;
  c.refined = c.primary;
  if (!c.primary.ok) return c;
  c.t_contact_ms = c.t11_ms + c.primary.t_h_ms;
  const TiltResult tilt = tilt_.Evaluate(c.spin, c.primary.z_hp_cm, f.az_vy11);
  c.tilt_status = tilt.status;
  if (tilt.status != TiltStatus::kOk) return c;
  c.tilt_deg = tilt.tilt_deg;
  c.plan = PlanStrike(params_.robot, c.primary.x_hp_cm, c.primary.z_hp_cm, c.t_contact_ms, c.tilt_deg);
  c.ok = c.plan.status == KinematicsStatus::kOk;
  return c;
}

}  // namespace spinstrike

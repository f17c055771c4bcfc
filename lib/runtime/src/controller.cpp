// The runtime controller: tracking (extract-dataset's Segmenter), planning at the feature
// point, refinement until the commit deadline.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "spinstrike/runtime.hpp"

namespace spinstrike {
namespace {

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
    case FrameStatus::kStereoRejected: return "stereo_rejected";
    case FrameStatus::kNoCalibration: return "no_calibration";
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
  if (stereo) {
    auto t = StereoTriangulator::Create(*stereo, triangulation);
    if (!t) out.push_back("stereo.yml: " + t.error().message);
    else if (!(stereo->image_width > 0 && stereo->image_height > 0))
      out.push_back("stereo.yml: image_width/image_height: expected > 0");
  } else if (std::string e = triangulation.Validate(); !e.empty()) {
    out.push_back("triangulation: " + e);
  }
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
      g_cm_s2_(MToCm(params.features.model.gravity_m_s2)),
      feature_fit_serves_spin_(params.features.method == AccelerationFit::kDragModel &&
                               params.features.window == params.features.point &&
                               params.features.model.k_drag_per_m == params.spin.model.k_drag_per_m &&
                               params.features.model.gravity_m_s2 == params.spin.model.gravity_m_s2),
      segmenter_(params_.tracker, g_cm_s2_) {
  // Validated by Create: the geometry makes a triangulator.
  if (params_.stereo)
    if (auto t = StereoTriangulator::Create(*params_.stereo, params_.triangulation)) triangulator_ = *t;
}

void Controller::StartTrack() noexcept {
  n_ = 0;
  spin_final_ = false;
  refiner_.Reset();
  command_ = StrikeCommand{};
  state_ = ThrowState::kTracking;
}

// Apply the segmenter's verdict: the throw ended, a new one starts, points join it.
void Controller::Apply(const Segmenter::Step& step) noexcept {
  if (step.closed) Close();
  if (step.started) StartTrack();
  for (int k = 0; k < step.count; ++k) Append(step.points[k]);
}

void Controller::Append(const WorldPoint& p) noexcept {
  if (n_ < kMaxTrack) track_[static_cast<size_t>(n_)] = p;
  ++n_;
  const int k = params_.regressors.feature_point;
  const bool refining = params_.refine && state_ != ThrowState::kCommitted;
  RefiningPredictor::Update u;
  if (refining && n_ <= kMaxTrack) u = refiner_.AddPoint(p);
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
  // The spin class of the whole pre-bounce flight, as extract-dataset and the closed loop
  // classify (a weak spin may need more than the 11 points of the plan: ~10 % of the paper
  // scenario's backspin serves read "none" at point 11): one fit, on the frame that shows
  // the bounce, or on the commit frame if that comes first; the tilt planned below uses it.
  if (state_ == ThrowState::kPlanned && !spin_final_ && n_ <= kMaxTrack) {
    const int n_pre = PreBounceCount(track_.data(), n_, params_.tracker.bounce_max_z_cm);
    if (n_pre < n_ || (refining && u.ok && u.committed)) {
      spin_final_ = true;
      const SpinResult spin = n_pre != k ? ClassifySpin(track_.data(), n_pre, params_.spin) : SpinResult{};
      if (spin.status == FitStatus::kOk) {
        command_.spin = spin.spin;
        command_.spin_score = spin.score;
        command_.spin_points = n_pre;
      }
    }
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
  Apply(segmenter_.Finish());
}

FrameStatus Controller::Update(const Frame& f) noexcept {
  events_ = 0;
  if (!Finite(f.t_ms)) return FrameStatus::kNotFinite;
  if (have_last_t_ && !(f.t_ms > last_t_ms_)) {
    // One corrupt far-future time would otherwise make every later frame "backwards" and
    // stop the controller for good (found by tests/reliability): after a run of them the
    // clock counts as reset, the current throw is closed and tracking starts again.
    if (++backwards_run_ < kClockResyncFrames) return FrameStatus::kTimeBackwards;
    Apply(segmenter_.Finish());  // closes the throw (events say so), drops the candidates
    have_last_t_ = false;
  }
  backwards_run_ = 0;
  if (f.valid && !(Finite(f.x_cm) && Finite(f.y_cm) && Finite(f.z_cm))) return FrameStatus::kNotFinite;
  have_last_t_ = true;
  last_t_ms_ = f.t_ms;
  const Segmenter::Step step = segmenter_.Add({f.t_ms, f.x_cm, f.y_cm, f.z_cm}, f.valid);
  Apply(step);
  if (!f.valid) return FrameStatus::kNoMeasurement;
  if (step.count > 0) return FrameStatus::kAccepted;  // joined, started or re-acquired a throw
  return step.rejected ? FrameStatus::kImpossibleJump : FrameStatus::kPending;
}

FrameStatus Controller::UpdateStereo(const StereoFrame& s) noexcept {
  if (!triangulator_) {
    events_ = 0;
    return FrameStatus::kNoCalibration;
  }
  last_stereo_ = triangulator_->Triangulate(s.left_u_px, s.left_v_px, s.right_u_px, s.right_v_px);
  Frame f;
  f.t_ms = s.t_ms;
  if (last_stereo_.ok()) {
    f.valid = true;
    f.x_cm = last_stereo_.world_cm.x();
    f.y_cm = last_stereo_.world_cm.y();
    f.z_cm = last_stereo_.world_cm.z();
  }
  const FrameStatus status = Update(f);
  const bool rejected = last_stereo_.status == StereoStatus::kEpipolar || last_stereo_.status == StereoStatus::kBehindCamera;
  return rejected && status == FrameStatus::kNoMeasurement ? FrameStatus::kStereoRejected : status;
}

StrikeCommand Controller::Plan(const WorldPoint* pts, int count) const noexcept {
  StrikeCommand c;
  const Regressors& regs = params_.regressors;
  const int k = regs.feature_point;
  c.points = count;
  if (count < k) return c;
  c.t11_ms = pts[k - 1].t_ms;
  c.t_latest_ms = c.t11_ms;
  // Features and spin class: the extract-dataset calls, on the first k points.
  PointFeatures f;
  DragFit fit;
  if (ComputeFeatures(pts, k, params_.features, &f, &fit) != FitStatus::kOk) return c;
  // ClassifySpin(pts, k) fits the same points with the same model at the same reference
  // time as the features did when the window is points 1..k: fit once (half the planning).
  const SpinResult spin = feature_fit_serves_spin_ ? ClassifySpin(fit, params_.spin) : ClassifySpin(pts, k, params_.spin);
  c.spin = spin.spin;
  c.spin_score = spin.score;
  c.spin_points = k;
  c.spin_az_vy_per_s = f.az_vy11;
  // Predictors: the evaluate-dataset calls.
  const PlaneFeatures pf{f.x2, f.y2, f.z2, f.x11, f.y11, f.z11, f.vx11, f.vy11, f.vz11, f.az11, f.az_vy11};
  PhysicsPrediction ph;
  const bool need_physics = params_.all_predictors || regs.HasHybrid() || regs.primary != PredictorKind::kPaper;
  if (need_physics) {
    ph = PredictPhysics(regs, pts, k);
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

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

// The class the controller plans with while the classifier says none: the physics fit's
// spin about the flight's cross axis (k_M w_x > 0: topspin for a ball flying toward -Y), or
// regressors.yml's none_uses when that fit failed.
SpinClass PhysicsSpinClass(const PhysicsPrediction& ph, const Regressors& regs) noexcept {
  if (!ph.flight.ok || !std::isfinite(ph.flight.kw_per_s.x())) return regs.none_uses;
  return ph.flight.kw_per_s.x() < 0 ? SpinClass::kBack : SpinClass::kTop;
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
    case FrameStatus::kCameraStored: return "camera_stored";
    case FrameStatus::kUnknownCamera: return "unknown_camera";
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

Violations RuntimeParams::Validate() const {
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
  Append(&out, "regressors.yml: estimator.", r.estimator.Validate());
  Append(&out, "regressors.yml: refine.", r.refine.Validate());
  const BallModel& b = r.physics.ball;
  Check(&out, Finite(b.k_drag_per_m) && b.k_drag_per_m >= 0 && b.k_drag_per_m < 10, "regressors.yml: physics.k_drag: expected 0..10 1/m");
  Check(&out, Finite(b.gravity_mps2) && b.gravity_mps2 > 0, "regressors.yml: physics.gravity: expected > 0");
  for (const std::string& e : ValidateTiltAndArm()) out.push_back(e);
  Append(&out, "features: ", features.Validate());
  Append(&out, "spin: ", spin.Validate());
  Append(&out, "tracker: ", tracker.Validate());
  if (stereo) {
    auto t = StereoTriangulator::Create(*stereo, triangulation);
    if (!t) out.push_back("stereo.yml: " + t.error().message);
    else if (!(stereo->image_width > 0 && stereo->image_height > 0))
      out.push_back("stereo.yml: image_width/image_height: expected > 0");
  } else {
    Append(&out, "triangulation: ", triangulation.Validate());
  }
  if (rig) {
    if (auto t = RigTriangulator::Create(*rig, rig_triangulation); !t) out.push_back("rig.yml: " + t.error().message);
  } else {
    Append(&out, "rig triangulation: ", rig_triangulation.Validate());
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
  return out;
}

Violations RuntimeParams::ValidateTiltAndArm() const {
  std::vector<std::string> out;
  for (const std::string& e : fuzzy.Validate()) out.push_back("fuzzy.yml: " + e);
  for (const std::string& e : robot.Validate()) out.push_back("robot.yml: " + e);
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

const char* ToString(StrikePredictor predictor) noexcept {
  switch (predictor) {
    case StrikePredictor::kRefined: return "refined";
    case StrikePredictor::kHybrid: return "hybrid";
    case StrikePredictor::kPhysics: return "physics";
    case StrikePredictor::kPaper: return "paper";
  }
  return "unknown";
}

bool StrikePredictorFromString(const std::string& text, StrikePredictor* predictor) noexcept {
  for (StrikePredictor p :
       {StrikePredictor::kRefined, StrikePredictor::kHybrid, StrikePredictor::kPhysics, StrikePredictor::kPaper})
    if (text == ToString(p)) {
      *predictor = p;
      return true;
    }
  return false;
}

std::string UsePredictor(StrikePredictor predictor, RuntimeParams* params) {
  Regressors& r = params->regressors;
  params->refine = predictor == StrikePredictor::kRefined;
  switch (predictor) {
    case StrikePredictor::kRefined: break;  // regressors.yml's primary at point 11, then refined
    case StrikePredictor::kHybrid:
      if (!r.HasHybrid()) return "regressors.yml: models: no hybrid models for the hybrid predictor";
      r.primary = PredictorKind::kHybrid;
      break;
    case StrikePredictor::kPhysics: r.primary = PredictorKind::kPhysics; break;
    case StrikePredictor::kPaper: r.primary = PredictorKind::kPaper; break;
  }
  return {};
}

void PlanTiltAndSwing(const TiltController& tilt, const RobotParams& robot, const Prediction& prediction,
                      double t_contact_ms, double spin_per_s, double t_now_ms, double tilt_offset_deg,
                      StrikeCommand* c) noexcept {
  c->t_contact_ms = t_contact_ms;
  c->t_planned_ms = t_now_ms;
  c->tilt_z_cm = prediction.z_hp_cm;
  c->tilt_spin_per_s = std::abs(spin_per_s);
  const TiltResult t = tilt.Evaluate(c->plan_spin, c->tilt_z_cm, c->tilt_spin_per_s);
  c->tilt_status = t.status;
  if (t.status != TiltStatus::kOk) {
    c->ok = false;
    return;
  }
  c->tilt_offset_deg = std::isfinite(tilt_offset_deg) ? tilt_offset_deg : 0.0;
  c->tilt_deg = std::clamp(t.tilt_deg + c->tilt_offset_deg, robot.tilt_min_deg, robot.tilt_max_deg);
  // PlanStrike's time origin is the planning frame (its latency check counts from it).
  c->plan = PlanStrike(robot, prediction.x_hp_cm, prediction.z_hp_cm, t_contact_ms - t_now_ms, c->tilt_deg);
  c->plan.t_h_ms += t_now_ms;
  c->plan.swing_start_ms += t_now_ms;
  c->ok = c->plan.status == KinematicsStatus::kOk;
}

void Controller::SetPracticeTiltOffsets(double top_deg, double back_deg) noexcept {
  practice_top_deg_ = std::isfinite(top_deg) ? top_deg : 0.0;
  practice_back_deg_ = std::isfinite(back_deg) ? back_deg : 0.0;
}

bool NextFrameTooLate(const RobotParams& robot, double swing_lead_ms, double t_contact_ms, double t_now_ms,
                      double frame_dt_ms) noexcept {
  return t_contact_ms - swing_lead_ms < t_now_ms + frame_dt_ms + robot.swing_latency_ms;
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
      swing_lead_ms_(SwingProfile::Make(params.robot.swing_total_deg, params.robot.swing_max_speed_deg_s,
                                        params.robot.swing_max_accel_deg_s2)
                         .TimeAtAngle(params.robot.swing_start_behind_deg)),
      segmenter_(params_.tracker, g_cm_s2_) {
  // Validated by Create: the geometry makes a triangulator.
  if (params_.stereo)
    if (auto t = StereoTriangulator::Create(*params_.stereo, params_.triangulation)) triangulator_ = *t;
  if (params_.rig)
    if (auto t = RigTriangulator::Create(*params_.rig, params_.rig_triangulation)) rig_ = *t;
}


void Controller::Reset() noexcept {
  segmenter_.Reset();
  refiner_.Reset();
  n_ = 0;
  have_last_t_ = false;
  last_t_ms_ = 0;
  backwards_run_ = 0;
  state_ = ThrowState::kIdle;
  events_ = 0;
  spin_final_ = false;
  command_ = StrikeCommand{};
  last_command_ = StrikeCommand{};
  throws_ = 0;
  last_throw_id_ = 0;
  last_stereo_ = StereoPoint{};
  if (rig_) rig_->Reset();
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

void Controller::Commit() noexcept {
  command_.committed = true;
  state_ = ThrowState::kCommitted;
  events_ |= kEventCommitted;
}

void Controller::Predict(SpinClass spin, bool from_physics, const FeatureVector& x, StrikeCommand* c) const noexcept {
  const Regressors& regs = params_.regressors;
  c->plan_spin = spin;
  c->spin_from_physics = from_physics;
  c->paper = PredictPaper(regs, spin, x);
  c->hybrid = regs.HasHybrid() ? PredictHybrid(regs, spin, x) : Prediction{};
  c->primary = regs.primary == PredictorKind::kPaper     ? c->paper
               : regs.primary == PredictorKind::kPhysics ? c->physics
                                                         : c->hybrid;
}

void Controller::Reclassify(int n_pre) noexcept {
  const int k = params_.regressors.feature_point;
  if (n_pre == k && command_.spin_points == k) return;  // the plan's own verdict
  const SpinResult spin = ClassifySpin(track_.data(), n_pre, params_.spin);
  if (spin.status != FitStatus::kOk) return;
  command_.spin_points = n_pre;
  command_.spin_score = spin.score;
  // Only a decided verdict changes the plan: `none` after a decision keeps it.
  if (spin.spin == SpinClass::kNone) {
    if (command_.spin_from_physics) command_.spin = SpinClass::kNone;
    return;
  }
  command_.spin = spin.spin;
  if (spin.spin == command_.plan_spin && !command_.spin_from_physics) return;
  // Re-plan with the class: its point-11 models, its tilt controller.
  const StrikeCommand previous = command_;
  Predict(spin.spin, false, plan_features_, &command_);
  ++command_.replans;
  events_ |= kEventReclassified;
  const bool use_refined = params_.refine && command_.refined.ok && command_.points > k;
  const Prediction& aim = use_refined ? command_.refined : command_.primary;
  if (aim.ok)
    PlanTiltAndSwing(tilt_, params_.robot, aim, command_.t11_ms + aim.t_h_ms, command_.spin_az_vy_per_s,
                     track_[static_cast<size_t>(std::min(n_, kMaxTrack) - 1)].t_ms,
                     PracticeOffset(command_.plan_spin), &command_);
  else
    command_.ok = false;
  KeepSentPlan(previous);
}

// A re-plan whose swing would have to start before its command can reach the arm comes too
// late for the arm, which acts on the plan it has: that one stays and is final.
bool Controller::KeepSentPlan(const StrikeCommand& previous) noexcept {
  if (command_.ok || command_.plan.status != KinematicsStatus::kTooLate || !previous.ok) return false;
  command_ = previous;
  Commit();
  return true;
}

void Controller::Append(const WorldPoint& p) noexcept {
  if (n_ < kMaxTrack) track_[static_cast<size_t>(n_)] = p;
  ++n_;
  const int k = params_.regressors.feature_point;
  const double deadline_ms = params_.regressors.refine.deadline_ms;
  const bool refining = params_.refine && state_ != ThrowState::kCommitted;
  RefiningPredictor::Update u;
  if (refining && n_ <= kMaxTrack) u = refiner_.AddPoint(p);
  // The command must be final now when the next frame's would reach the arm too late.
  const double frame_dt_ms = n_ >= 2 && n_ <= kMaxTrack ? p.t_ms - track_[static_cast<size_t>(n_) - 2].t_ms : 0.0;
  auto late_next = [&] {
    return command_.ok && NextFrameTooLate(params_.robot, swing_lead_ms_, command_.t_contact_ms, p.t_ms, frame_dt_ms);
  };
  if (n_ == k && state_ == ThrowState::kTracking) {
    command_ = Plan(track_.data(), n_, &plan_features_);
    if (refining && command_.primary.ok) refiner_.SetFeaturePointPrediction(command_.primary);
    if (refining) {
      u = refiner_.latest();
      command_.refined = u.ok ? u.prediction : Prediction{};
    }
    state_ = ThrowState::kPlanned;
    events_ |= kEventPlanned;
    // A feature-point prediction inside the deadline commits at once (RefiningPredictor); a
    // point-11 plan without refinement commits at once when its class is decided.
    const bool decided = command_.spin != SpinClass::kNone;
    if ((!params_.refine && decided) || refiner_.committed() ||
        (command_.ok && command_.t_contact_ms - p.t_ms <= deadline_ms) || late_next())
      Commit();
    return;
  }
  if (state_ != ThrowState::kPlanned) return;
  // The spin class: while undecided, every pre-bounce point re-classifies; once the bounce
  // shows (or at the commit) one fit over the whole pre-bounce flight, as extract-dataset
  // and the closed loop classify, and the tilt planned below uses it.
  const bool committing =
      refining ? (u.ok && u.committed) : (command_.ok && command_.t_contact_ms - p.t_ms <= deadline_ms);
  if (!spin_final_ && n_ <= kMaxTrack) {
    const int n_pre = PreBounceCount(track_.data(), n_, params_.tracker.bounce_max_z_cm);
    if (n_pre < n_ || committing) {
      spin_final_ = true;
      Reclassify(n_pre);
    } else if (command_.spin == SpinClass::kNone) {
      Reclassify(n_);
    }
  }
  if (state_ == ThrowState::kCommitted) return;  // a re-plan came too late (KeepSentPlan)
  if (refining && u.ok) {
    const StrikeCommand previous = command_;
    command_.refined = u.prediction;
    command_.points = n_;
    command_.t_latest_ms = u.t_latest_ms;
    // Re-plan the joints for the refined contact (same tilt law, new z_hp).
    PlanTiltAndSwing(tilt_, params_.robot, u.prediction, u.t_contact_ms, command_.spin_az_vy_per_s, p.t_ms,
                     PracticeOffset(command_.plan_spin), &command_);
    if (KeepSentPlan(previous)) return;
    events_ |= kEventRefined;
    if (u.committed || late_next()) Commit();
  } else if (!params_.refine && (command_.spin != SpinClass::kNone || spin_final_ || committing || late_next())) {
    // An undecided point-11 plan commits once the class is clear (re-planned above), the
    // bounce shows, or the commit deadline comes.
    command_.points = n_;
    command_.t_latest_ms = p.t_ms;
    Commit();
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
  unsigned events = 0;
  if (rig_) {
    rig_->Flush();
    FeedRigPoints(FrameStatus::kCameraStored);
    events = events_;
  }
  events_ = 0;
  Apply(segmenter_.Finish());
  events_ |= events;
}

FrameStatus Controller::FeedRigPoints(FrameStatus none) noexcept {
  unsigned events = 0;
  FrameStatus status = none;
  for (int k = 0; k < rig_->count(); ++k) {
    const RigPoint& p = rig_->points()[k];
    Frame f;
    f.t_ms = p.t_ms;
    if (p.ok) {
      f.valid = true;
      f.x_cm = p.world_cm.x();
      f.y_cm = p.world_cm.y();
      f.z_cm = p.world_cm.z();
    }
    status = Update(f);
    events |= events_;
  }
  events_ = events;
  return status;
}

FrameStatus Controller::UpdateCamera(int camera, double t_ms, double u_px, double v_px) noexcept {
  if (!rig_) {
    events_ = 0;
    return FrameStatus::kNoCalibration;
  }
  switch (rig_->Add(camera, t_ms, u_px, v_px)) {
    case RigAddStatus::kStored:
    case RigAddStatus::kCandidateDropped: break;
    case RigAddStatus::kNotFinite: events_ = 0; return FrameStatus::kNotFinite;
    case RigAddStatus::kUnknownCamera: events_ = 0; return FrameStatus::kUnknownCamera;
    case RigAddStatus::kTimeBackwards: events_ = 0; return FrameStatus::kTimeBackwards;
  }
  return FeedRigPoints(FrameStatus::kCameraStored);
}

ThrowDecision Controller::Decide(const WorldPoint* points, int count,
                                 const std::function<void(const StrikeCommand&)>& after_point) {
  Reset();
  ThrowDecision d;
  auto after = [&] {
    if ((events_ & kEventPlanned) && !d.planned) {
      d.planned = true;
      d.first = command_;
    }
    if ((events_ & kEventThrowEnded) && d.planned) {
      d.last = last_command_;
      d.throw_id = last_throw_id_;
      return true;
    }
    if (d.planned && after_point && (events_ & (kEventPlanned | kEventRefined | kEventReclassified | kEventCommitted)))
      after_point(command_);
    return false;
  };
  bool done = false;
  for (int i = 0; i < count && !done; ++i) {
    Update({points[i].t_ms, true, points[i].x_cm, points[i].y_cm, points[i].z_cm});
    done = after();
  }
  if (!done) {
    Finish();
    after();
  }
  d.tracks = throws_;
  return d;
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
  FeatureVector x;
  return Plan(pts, count, &x);
}

StrikeCommand Controller::Plan(const WorldPoint* pts, int count, FeatureVector* x) const noexcept {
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
  const bool decided = c.spin != SpinClass::kNone;
  // Predictors: the physics estimate when something needs it (the primary, the hybrid's
  // features, every predictor for replay, or an undecided class).
  const PlaneFeatures pf{f.x2, f.y2, f.z2, f.x11, f.y11, f.z11, f.vx11, f.vy11, f.vz11, f.az11, f.az_vy11};
  const bool need_physics = params_.all_predictors || regs.HasHybrid() || regs.primary != PredictorKind::kPaper || !decided;
  PhysicsPrediction ph;
  if (need_physics) {
    ph = PredictPhysics(regs, pts, k);
    c.physics = ph.prediction;
  }
  *x = MakeFeatures(pf, regs.y_hp_cm, ph.prediction.ok ? &ph : nullptr);
  // The class models and tilt controller: the classifier's class, or the physics estimate's.
  Predict(decided ? c.spin : PhysicsSpinClass(ph, regs), !decided, *x, &c);
  c.refined = c.primary;
  if (!c.primary.ok) return c;
  PlanTiltAndSwing(tilt_, params_.robot, c.primary, c.t11_ms + c.primary.t_h_ms, f.az_vy11, c.t11_ms,
                   PracticeOffset(c.plan_spin), &c);
  return c;
}

}  // namespace spinstrike

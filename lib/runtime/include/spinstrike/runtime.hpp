// spinstrike/runtime.hpp — the robot's controller: one call per camera frame with a
// timestamped 3-D ball position; it tracks the current throw, and at the feature point
// (the paper's point 11) emits a strike command (hitting-plane prediction, spin class and
// strength, fuzzy tilt, Joint-0..5 targets, swing start), which later frames refine until
// the commit deadline. Umbrella header of the runtime: it includes the features,
// predictors, fuzzy controller and kinematics the controller is built from.
//
// The one decision path: the Controller is the only code that turns measured points into a
// strike command. evaluate-dataset and the closed loop (simulate --strike) run it over one
// throw's points (Decide), replay over a whole log (Update), so they decide alike by
// construction (docs/runtime.md).
//
// Doubt about the spin class is explicit. Where the point-11 classifier cannot tell topspin
// from backspin (`none`: the measured flight is within the noise of the drag-only model),
// the physics estimate of the spin (the sign of the fitted k_M w_x, the physics predictor's
// fit) picks the class models and the tilt controller (plan_spin, spin_from_physics). Every
// later pre-bounce point re-classifies; once the class is clear the command is re-planned
// with it (kEventReclassified). A non-refining controller commits an undecided plan once the
// class is clear, the bounce shows or the deadline comes. An undecided class never falls
// back to the topspin table. (Aiming with the class-free physics predictor instead was
// measured and is worse: docs/runtime.md.)
//
// Frames come as 3-D positions (Update(const Frame&)), as a stereo pair of detections in
// raw pixels (UpdateStereo(const StereoFrame&)), triangulated with stereo.yml's calibration by
// spinstrike/triangulation.hpp, the same code extract-dataset uses, or as free-running
// cameras' detections one at a time (UpdateCamera, rig.yml: RigTriangulator's points on a
// grid, the code of extract-dataset --camera-method causal). Segmentation is
// extract-dataset's Segmenter, the features and spin class spinstrike/features.hpp's, the
// predictions spinstrike/predict.hpp's.
//
// Target spinstrike_runtime: Eigen only. Loading a parameter folder (LoadParamFolder) is
// spinstrike_params (spinstrike/params.hpp).
//
// Real time: Controller::Update is noexcept, allocates nothing and does bounded work
// (fixed-capacity buffers sized at compile time). A Controller is not thread-safe: one
// thread owns it (docs/runtime.md). Units: cm, ms, deg; times on the caller's frame clock.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/features.hpp"
#include "spinstrike/fuzzy.hpp"
#include "spinstrike/kinematics.hpp"
#include "spinstrike/predict.hpp"
#include "spinstrike/triangulation.hpp"

namespace spinstrike {

// Everything the controller needs, already loaded (LoadParamFolder) or built in code.
struct RuntimeParams {
  Regressors regressors;    // regressors.yml
  FuzzyParams fuzzy;        // fuzzy.yml
  RobotParams robot;        // robot.yml
  FeatureOptions features;  // point-11 features (extract-dataset's options)
  SpinOptions spin;         // spin classifier over the first feature_point points
  SegmentOptions tracker;   // track gating: extract-dataset's segmentation (spinstrike/features.hpp)
  // stereo.yml (LoadParamFolder: when present): needed only for UpdateStereo(const StereoFrame&).
  std::optional<StereoGeometry> stereo;
  TriangulationOptions triangulation;  // extract-dataset's stereo options
  // rig.yml (LoadParamFolder: when present): needed only for UpdateCamera, with the causal
  // triangulation's settings (extract-dataset --camera-method causal uses the same).
  std::optional<RigGeometry> rig;
  RigTriangulationOptions rig_triangulation;
  bool refine = true;       // refine after the feature point (one physics fit per frame)
  bool all_predictors = false;  // also compute the predictors the primary does not need (replay)
  // Every violated constraint, each naming its file and key; empty when the set is usable:
  // each part valid, finite, and the parts agree (one hitting plane, one feature point).
  Violations Validate() const;
  // The part of Validate that needs no regressors.yml: fuzzy.yml, robot.yml and their
  // agreement (tilt universes inside the robot's tilt limits).
  Violations ValidateTiltAndArm() const;
};

// Which prediction the controller strikes with: the refinement (the point-11 plan from
// regressors.yml's primary predictor, refined with every later point until the commit
// deadline) or one point-11 predictor, committed at the plan (no refinement).
enum class StrikePredictor { kRefined, kHybrid, kPhysics, kPaper };
const char* ToString(StrikePredictor predictor) noexcept;  // refined, hybrid, physics, paper
bool StrikePredictorFromString(const std::string& text, StrikePredictor* predictor) noexcept;
// Sets params->refine and params->regressors.primary for `predictor`; an empty string when
// the regressors can serve it, else what is missing (e.g. no hybrid models).
std::string UsePredictor(StrikePredictor predictor, RuntimeParams* params);

// One camera frame. valid = false: the ball was not measured in this frame.
struct Frame {
  double t_ms = 0;
  bool valid = false;
  double x_cm = 0, y_cm = 0, z_cm = 0;  // world frame
};

// One stereo frame: the ball's centre in raw (distorted) pixels of the left and right
// image, NaN where a camera did not see it; both at t_ms.
struct StereoFrame {
  double t_ms = 0;
  double left_u_px = std::numeric_limits<double>::quiet_NaN(), left_v_px = std::numeric_limits<double>::quiet_NaN();
  double right_u_px = std::numeric_limits<double>::quiet_NaN(), right_v_px = std::numeric_limits<double>::quiet_NaN();
};

// What the controller made of a frame.
enum class FrameStatus {
  kAccepted,       // the point joined the current throw
  kPending,        // kept as a candidate start of a throw
  kNoMeasurement,  // frame.valid == false
  kNotFinite,      // a NaN/inf time or coordinate: ignored
  kTimeBackwards,  // t_ms not after the previous frame's: ignored (5 in a row: clock reset)
  kImpossibleJump, // no ball of the current throw can be there (gating): kept as a candidate
  kStereoRejected, // a stereo pair breaking the epipolar constraint or behind a camera: no measurement
  kNoCalibration,  // a stereo frame (camera detection), but the parameters have no stereo.yml (rig.yml): ignored
  kCameraStored,   // a camera detection kept; no grid point completed with it
  kUnknownCamera,  // a camera detection of a camera index the rig does not have: ignored
};
const char* ToString(FrameStatus status) noexcept;

// Bits of Controller::events(): what happened during the last Update.
enum ControllerEvent : unsigned {
  kEventPlanned = 1u,        // a strike command was emitted (the feature point)
  kEventRefined = 2u,        // the command was updated by a later point
  kEventCommitted = 4u,      // the command is final (commit deadline reached)
  kEventThrowEnded = 8u,     // a throw ended (gap or a new launch); see last_throw()
  kEventTrackLost = 16u,     // the track ended before its feature point (no command)
  kEventReclassified = 32u,  // the spin class became clear (or changed): the command was re-planned
};

enum class ThrowState { kIdle, kTracking, kPlanned, kCommitted };
const char* ToString(ThrowState state) noexcept;

// The strike command. Times on the frame clock unless named t_h (from the feature point).
struct StrikeCommand {
  bool ok = false;            // prediction and plan succeeded
  int points = 0;             // points of the throw when it was computed
  double t11_ms = 0;          // time of the feature point
  SpinClass spin = SpinClass::kNone;  // the classifier's verdict so far (none: undecided)
  double spin_az_vy_per_s = 0;  // spin strength a_z/v_y at the feature point (az_vy11)
  double spin_score = 0;      // the classifier's a_z / sd
  int spin_points = 0;        // points it classified from: feature_point at the plan, then more
                              // while undecided, every pre-bounce point once the bounce shows
  // The class whose models and tilt controller the plan uses: `spin` once decided, else the
  // physics estimate's (spin_from_physics: the sign of the fitted k_M w_x).
  SpinClass plan_spin = SpinClass::kTop;
  bool spin_from_physics = false;
  Prediction primary;         // what the plan at the feature point aims at (t_h from t11_ms)
  Prediction paper, physics, hybrid;  // every predictor computed (ok = false if not)
  Prediction refined;         // the refinement's latest (= primary at the feature point)
  double t_contact_ms = 0;    // predicted contact time (t11_ms + primary/refined t_h)
  double t_latest_ms = 0;     // time of the latest point the command used
  double t_planned_ms = 0;    // the frame the plan (tilt, joints, swing start) was computed at
  // The tilt and its inputs: tilt_deg is plan_spin's controller at (tilt_z_cm,
  // tilt_spin_per_s), the numbers an exported FLL reproduces it from.
  TiltStatus tilt_status = TiltStatus::kOk;
  double tilt_z_cm = 0, tilt_spin_per_s = 0;
  double tilt_deg = 0;        // fuzzy tilt + tilt_offset_deg (Joint-5 target)
  double tilt_offset_deg = 0; // practice offset (Controller::SetPracticeTiltOffsets), 0 in play
  StrikePlan plan;            // Joint-0..5 targets and swing_start_ms (frame clock)
  int replans = 0;            // re-plans after a re-classification
  bool committed = false;
};

// The last step of every plan: plan_spin's fuzzy tilt at (prediction.z_hp_cm, spin_per_s)
// plus tilt_offset_deg (a practice round's exploration; the sum kept inside the robot's tilt
// limits), then PlanStrike for a contact at t_contact_ms, planned from the frame at t_now_ms
// (frame clock): the swing cannot start before t_now_ms + robot.swing_latency_ms (kTooLate).
// Fills the command's tilt fields, t_contact_ms, plan and ok. Real-time safe.
void PlanTiltAndSwing(const TiltController& tilt, const RobotParams& robot, const Prediction& prediction,
                      double t_contact_ms, double spin_per_s, double t_now_ms, double tilt_offset_deg,
                      StrikeCommand* command) noexcept;

// True when a command for a contact at t_contact_ms must be final at the frame at t_now_ms:
// the next frame (frame_dt_ms later) would reach the arm after its swing has to start
// (swing_lead_ms before the contact, robot.swing_latency_ms after the frame). Real-time safe.
bool NextFrameTooLate(const RobotParams& robot, double swing_lead_ms, double t_contact_ms, double t_now_ms,
                      double frame_dt_ms) noexcept;

// What the controller decided for one throw (Controller::Decide): the command at the
// feature point and the final one (committed, or the latest when the points ended first).
struct ThrowDecision {
  int throw_id = 0;           // the controller's throw number (Controller::last_throw_id)
  bool planned = false;       // the throw reached its feature point
  StrikeCommand first, last;
  int tracks = 0;             // Decide: tracks of at least min_points the points made (1 for a clean throw)
};

// The controller. Invariant: constructed from validated parameters (Create checks); after
// construction no member allocates.
class Controller {
 public:
  // Validates `params` (all problems listed in one Error). The only allocation: the
  // controller itself (it holds its buffers inline; not copyable, since the refiner points
  // into its parameters).
  static Result<std::unique_ptr<Controller>> Create(const RuntimeParams& params);

  // One frame. noexcept, allocation-free; bounded work: tracking costs a few hundred ns,
  // the feature-point frame one planning step, each refined frame one physics fit, each
  // pre-bounce frame of an undecided throw one classifier fit.
  FrameStatus Update(const Frame& frame) noexcept;
  // One stereo frame: triangulated (spinstrike/triangulation.hpp; ~0.3 us, no allocation),
  // then Update(const Frame&) with the point, or with no measurement when a camera missed
  // the ball (no_measurement) or the pair was rejected (stereo_rejected). last_stereo()
  // tells why.
  FrameStatus UpdateStereo(const StereoFrame& frame) noexcept;
  const StereoPoint& last_stereo() const noexcept { return last_stereo_; }
  // One detection of one camera of a rig of free-running cameras (rig.yml; `camera` its
  // index there, params().rig->Find(name)); t_ms the camera's own timestamp, (u, v) the raw
  // pixel; a frame's candidates as consecutive calls with one t_ms. The causal N-view
  // triangulation (RigTriangulator, spinstrike/triangulation.hpp) turns the detections into
  // points on a regular grid of the rig clock (rig_triangulation.point_rate_hz); each
  // completed grid point goes through Update(const Frame&) (a miss as no measurement), and
  // events() holds what all of them did. Returns the last point's status, kCameraStored when
  // none completed, or why the detection was ignored. noexcept, allocation-free.
  FrameStatus UpdateCamera(int camera, double t_ms, double u_px, double v_px) noexcept;
  // The grid points the last UpdateCamera (or Finish) completed.
  int rig_point_count() const noexcept { return rig_ ? rig_->count() : 0; }
  const RigPoint* rig_points() const noexcept { return rig_ ? rig_->points() : nullptr; }
  // The end of the log: decides the camera detections' open grid points, closes the
  // current throw (events() says what ended).
  void Finish() noexcept;
  // Forgets everything seen (a new log): the state of a freshly created controller.
  void Reset() noexcept;

  // One throw's measured points in time order (offline callers: evaluate-dataset, the
  // closed loop): Reset, Update with every point, Finish. The decision of the first track
  // that reached its feature point. `after_point`, when given, sees the command after every
  // point of that track from the plan on (a trace). Allocation-free but for what the caller's
  // function does.
  ThrowDecision Decide(const WorldPoint* points, int count,
                       const std::function<void(const StrikeCommand&)>& after_point = {});

  unsigned events() const noexcept { return events_; }
  ThrowState state() const noexcept { return state_; }
  // The current throw's command (ok once planned).
  const StrikeCommand& command() const noexcept { return command_; }
  // The throw that ended last (kEventThrowEnded): id (1-based, counting tracks of at least
  // min_points, as extract-dataset numbers throws) and its final command.
  int last_throw_id() const noexcept { return last_throw_id_; }
  const StrikeCommand& last_throw() const noexcept { return last_command_; }
  int points() const noexcept { return n_; }
  const RuntimeParams& params() const noexcept { return params_; }

  // Practice rounds (tune-fuzzy --strikes proposes them): from the next plan on, each class's
  // tilt is its fuzzy tilt plus this offset (deg; StrikeCommand::tilt_offset_deg says which
  // was used). 0, 0 (the default) is play. Non-finite offsets count as 0.
  void SetPracticeTiltOffsets(double top_deg, double back_deg) noexcept;

  // The planning step alone over a throw's first points (benchmarks, tests): features,
  // spin, the predictors, tilt, kinematics. points[0] is point 1; count >= feature_point.
  StrikeCommand Plan(const WorldPoint* points, int count) const noexcept;

  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

 private:
  Controller(const RuntimeParams& params, const TiltController& tilt) noexcept;

  static constexpr int kMaxTrack = kMaxEstimatorPoints;

  // Plan, keeping the point-11 features (for a re-plan).
  StrikeCommand Plan(const WorldPoint* points, int count, FeatureVector* x) const noexcept;
  // The point-11 predictions with `spin`'s models (paper, hybrid, the primary; from_physics:
  // the class is the physics estimate's). Fills c's predictions, plan_spin and
  // spin_from_physics.
  void Predict(SpinClass spin, bool from_physics, const FeatureVector& x, StrikeCommand* c) const noexcept;
  void Apply(const Segmenter::Step& step) noexcept;  // the segmenter's verdict on a frame
  void Append(const WorldPoint& p) noexcept;
  void Reclassify(int n_pre) noexcept;  // the classifier over the first n_pre points; re-plans
  void Commit() noexcept;
  bool KeepSentPlan(const StrikeCommand& previous) noexcept;  // after a re-plan: see controller.cpp
  void StartTrack() noexcept;
  void Close() noexcept;
  // Update with the grid points the rig triangulator completed; returns the last status
  // (`none` when there were none) and leaves events_ the union of theirs.
  FrameStatus FeedRigPoints(FrameStatus none) noexcept;

  RuntimeParams params_;
  TiltController tilt_;
  RefiningPredictor refiner_;
  double g_cm_s2_ = 981;
  // The features' drag-model fit over points 1..k is the spin classifier's fit (same
  // points, model and reference time): Plan fits once.
  bool feature_fit_serves_spin_ = false;
  double swing_lead_ms_ = 0;  // swing start to the hitting plane (robot.yml's swing)
  double practice_top_deg_ = 0, practice_back_deg_ = 0;  // SetPracticeTiltOffsets
  double PracticeOffset(SpinClass spin) const noexcept {
    return spin == SpinClass::kTop ? practice_top_deg_ : spin == SpinClass::kBack ? practice_back_deg_ : 0.0;
  }
  bool spin_final_ = false;  // classified from the whole pre-bounce flight (bounce seen or committed)
  std::optional<StereoTriangulator> triangulator_;  // from params_.stereo, when given
  StereoPoint last_stereo_;
  std::optional<RigTriangulator> rig_;  // from params_.rig, when given
  // The plan's point-11 features, kept for a re-plan when the class becomes clear.
  FeatureVector plan_features_{};

  Segmenter segmenter_;                        // the extract-dataset segmentation
  std::array<WorldPoint, kMaxTrack> track_{};  // the first kMaxTrack points of the throw
  int n_ = 0;                                   // points in the throw (may exceed kMaxTrack)
  bool have_last_t_ = false;
  double last_t_ms_ = 0;
  // Consecutive frames not after last_t_ms_; at kClockResyncFrames the frame clock is taken
  // to have been reset (or one corrupt far-future time was seen) and tracking restarts.
  static constexpr int kClockResyncFrames = 5;
  int backwards_run_ = 0;
  ThrowState state_ = ThrowState::kIdle;
  unsigned events_ = 0;
  StrikeCommand command_, last_command_;
  int throws_ = 0, last_throw_id_ = 0;
};

}  // namespace spinstrike

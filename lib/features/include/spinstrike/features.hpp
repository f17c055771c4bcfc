// spinstrike/features.hpp — the per-throw features of the paper's §3 at point 11 and the
// spin classifier of §3.1, computed from the first measured 3-D points of a throw. This
// is the ONE code path shared by offline extraction (spinstrike_dataset) and the robot's
// runtime controller, so both see exactly the same numbers. Eigen only.
//
// Units: cm, cm/s, cm/s^2, ms (world frame of INTERFACES.md, +Z up); k_D in 1/m as in
// PHYSICS.md. Real-time: every function below is noexcept and allocation-free (fixed-size
// Eigen buffers, at most kMaxFitPoints points); only the Validate()/ToString helpers use
// std::string and are meant for configuration time.
//
// The flight model is the paper's Eq. 1-2 (drag only) plus an "unexplained" acceleration
// fitted alongside, of fixed direction and proportional to the speed like Magnus
// (k_M |w x v| ~ k_M |w| |v| for spin across the flight):
//     dp/dt = v,   dv/dt = -g e_z - k_D |v| v + a_x |v| / |v(t_ref)|
// a_x (its value at t_ref) .z is the vertical acceleration the drag-only model does not
// explain (the Magnus part, the paper's Eq. 4): az11 in the dataset, and the spin
// classifier's statistic. (A constant a_x would be biased by the ~8 % speed loss over the
// 11-point window.)
#pragma once

#include <Eigen/Core>
#include <string>

#include "spinstrike/base.hpp"

namespace spinstrike {

inline constexpr int kMaxFitPoints = 256;  // largest number of points any fit here takes

// The drag-only flight model (the paper's Eq. 1-2).
struct DragModel {
  double k_drag_per_m = 0.14;   // k_D (the paper's K_m): a_drag = -k_D |v| v, 1/m
  double gravity_m_s2 = 9.81;
};

// Ball state of the model: position and velocity at t_ms.
struct ModelState {
  double t_ms = 0;
  Eigen::Vector3d p_cm = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_cm_s = Eigen::Vector3d::Zero();
};

// Drag-only acceleration -g e_z - k_D |v| v in cm/s^2 at velocity v_cm_s.
Eigen::Vector3d DragAcceleration(const DragModel& model, const Eigen::Vector3d& v_cm_s) noexcept;

// Integrates the model (RK4, steps <= 5 ms) from `state` to t_ms (forward or backward) with
// the extra acceleration a_extra_cm_s2 at `state` (zero: the drag-only model), constant or,
// with scale_with_speed, proportional to |v| as in FitDragModel.
ModelState Propagate(const DragModel& model, const ModelState& state, double t_ms,
                     const Eigen::Vector3d& a_extra_cm_s2 = Eigen::Vector3d::Zero(),
                     bool scale_with_speed = false) noexcept;

enum class FitStatus {
  kOk,
  kTooFewPoints,  // fewer points than the fit needs, or more than kMaxFitPoints
  kBadTimes,      // times not strictly increasing, or not finite
  kNotFinite,     // a coordinate is NaN or infinite
  kSingular,      // the normal equations are singular (e.g. all points at one time)
};
const char* ToString(FitStatus status);

// Least-squares fit of the drag model with the extra acceleration to points, by
// Gauss-Newton on (p, v) at t_ref_ms and a_extra (9 unknowns). Residuals are weighted per
// axis by 1/sigma_k^2, sigma_k re-estimated from the residuals (the depth axis of a stereo
// rig is several times noisier than the others), so the covariance is (J^T W J)^-1.
struct DragFit {
  FitStatus status = FitStatus::kTooFewPoints;
  ModelState state;                     // at t_ref_ms
  Eigen::Vector3d a_extra_cm_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_extra_sd_cm_s2 = Eigen::Vector3d::Zero();  // standard errors
  Eigen::Vector3d v_sd_cm_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d rms_cm = Eigen::Vector3d::Zero();            // residual rms per axis
  int points = 0;
  bool ok() const { return status == FitStatus::kOk; }
};
// Needs >= 5 points (9 unknowns, 3 equations each, and enough dof for the sigmas).
DragFit FitDragModel(const DragModel& model, const WorldPoint* points, int count, double t_ref_ms) noexcept;

// ---------------------------------------------------------------------------------------
// Point-11 features (the dataset of INTERFACES.md)

// How velocity and acceleration at the feature point are estimated.
enum class AccelerationFit {
  kDragModel,   // FitDragModel over the window; v and a_extra at the feature point (default)
  kPolynomial,  // per-axis polynomial of `order` in t over the window, derivatives at the
                // feature point; az = p_z'' - (drag-only a_z at the fitted v)
};
const char* ToString(AccelerationFit fit);
// Parses "drag_model" / "polynomial"; false when unknown.
bool FromString(const std::string& text, AccelerationFit* fit);

struct FeatureOptions {
  int point = 11;   // the feature point, 1-based (the paper's 11th point)
  int window = 11;  // points point-window+1 .. point enter the fit (only points <= point)
  int order = 2;    // polynomial order (kPolynomial only), 2..5
  AccelerationFit method = AccelerationFit::kDragModel;
  DragModel model;
  // Every violated constraint ("window: ..."); empty when valid.
  Violations Validate() const;
};

struct PointFeatures {
  double t11_ms = 0;                 // time of the feature point
  double x2 = 0, y2 = 0, z2 = 0;     // point 2 as measured (the paper's Eq. 6)
  double x11 = 0, y11 = 0, z11 = 0;  // the fitted position at the feature point
  double vx11 = 0, vy11 = 0, vz11 = 0;
  double az11 = 0;                   // vertical acceleration the drag-only model does not explain
  double az_vy11 = 0;                // az11 / vy11, 1/s
  double az11_sd = 0;                // standard error of az11 from the fit residuals
  double fit_rms_cm = 0;             // residual rms over the window, all axes
  int points_used = 0;
};

// Features from the first `count` points of a throw (point 1 = points[0]); needs count >=
// options.point and a valid `options` (check Validate() once at configuration). With the
// drag_model method and `fit` given, *fit receives the window's FitDragModel (referenced
// to the feature point), e.g. for ClassifySpin(const DragFit&, ...).
FitStatus ComputeFeatures(const WorldPoint* points, int count, const FeatureOptions& options,
                          PointFeatures* out, DragFit* fit = nullptr) noexcept;

// ---------------------------------------------------------------------------------------
// Spin classifier (the paper's §3.1)

// SpinClass (top, back, none) and ToString come from spinstrike/base.hpp.

// The measured flight is compared with the drag-only model by fitting FitDragModel to the
// pre-bounce points, referenced to the LAST of them: the extra vertical acceleration a_z and
// its standard error sd (from the residuals) give the score a_z / sd. Topspin pushes the ball down (a_z < 0), backspin
// lifts it. `none` when |score| < threshold_sigmas (the difference is within the noise) or
// |a_z| < min_abs_cm_s2 (a floor for model error, e.g. an uncertain k_D).
struct SpinOptions {
  DragModel model;
  double threshold_sigmas = 4.0;
  double min_abs_cm_s2 = 60.0;
  int min_points = 8;
  Violations Validate() const;
};

struct SpinResult {
  FitStatus status = FitStatus::kTooFewPoints;
  SpinClass spin = SpinClass::kNone;
  double az_cm_s2 = 0;     // fitted extra vertical acceleration
  double az_sd_cm_s2 = 0;  // its standard error
  double score = 0;        // az / sd
  double rms_cm = 0;       // residual rms over all axes
  int points = 0;
  DragFit fit;             // referenced to the last point
};

// Classifies from `count` pre-bounce points (any frame rate). status != kOk: spin = none.
SpinResult ClassifySpin(const WorldPoint* points, int count, const SpinOptions& options) noexcept;
// Classifies from a fit the caller already has. ClassifySpin(points, n, o) is exactly
// ClassifySpin(FitDragModel(o.model, points, n, points[n-1].t_ms), o); ComputeFeatures'
// fit over points 1..11 is that fit for n = 11, so the runtime controller fits once.
SpinResult ClassifySpin(const DragFit& fit, const SpinOptions& options) noexcept;

// ---------------------------------------------------------------------------------------
// Segmentation: the sample stream into tracks of one ball each (rules: docs/dataset.md).
// The one segmenter of extract-dataset, the runtime controller and the closed loop's
// observed predictor. Fixed capacity, noexcept, allocation-free; it keeps only what the
// rules need (the active track's last 4 points and length, a pool of 8 candidates) and
// tells the caller which points join which track: the caller stores the tracks.

struct SegmentOptions {
  double max_gap_ms = 100;       // a track ends when no point was accepted for this long
  double gate_cm = 10;           // a point is accepted within gate_cm + gate_cm_per_s * dt
  double gate_cm_per_s = 300;    //   of the track's prediction (dt since its last point)
  double max_speed_cm_s = 2500;  // starting a track: faster pairs are not one ball
  double new_launch_dy_cm = 100; // a consistent new track this far behind (+Y) starts a new throw
  int min_points = 5;            // shorter tracks are fragments (false detections), not throws
  int max_points = 4096;         // a longer track is closed
  double ball_radius_cm = 2;
  double bounce_max_z_cm = 10;   // a z minimum (vz - to +) below this height is a table bounce
  Violations Validate() const;  // every violated constraint ("key: what"); empty when valid
};

// The points of a track before its table bounce: the index of the first z minimum (z falls
// then rises) below bounce_max_z_cm, the minimum itself left out (it may be after the
// contact); `count` when no bounce is seen yet. The closed loop's and the runtime
// controller's rule (extract-dataset also weighs whether the minimum is pre- or post-contact).
int PreBounceCount(const WorldPoint* points, int count, double bounce_max_z_cm) noexcept;

class Segmenter {
 public:
  static constexpr int kPoolSize = 8;  // candidate points that fit no track

  // What one sample did. Apply in this order: `closed` (the active track ended, with
  // `closed_points` points; a fragment when fewer than min_points), then `started` (the
  // `count` points begin a new track) or else the `count` points join the active track.
  struct Step {
    bool closed = false;
    int closed_points = 0;
    bool started = false;
    int count = 0;
    WorldPoint points[3];
    long long ids[3] = {0, 0, 0};  // the ids given to Add with those points
    bool rejected = false;  // the sample did not fit the active track (kept as a candidate)
  };

  Segmenter(const SegmentOptions& options, double gravity_cm_s2) noexcept;

  // One sample in time order (valid = false: no measurement; its time still ends a track
  // after a gap). `id` is returned with the point (e.g. its frame number).
  Step Add(const WorldPoint& p, bool valid, long long id = 0) noexcept;
  // The end of the stream: closes the active track; the pool counts as outliers.
  Step Finish() noexcept;
  void Reset() noexcept;

  bool active() const noexcept { return n_ > 0; }
  int track_points() const noexcept { return n_; }
  long long outliers() const noexcept { return outliers_; }    // points that joined no track
  long long fragments() const noexcept { return fragments_; }  // tracks shorter than min_points
  const SegmentOptions& options() const noexcept { return o_; }

 private:
  struct Candidate {
    WorldPoint p;
    long long id = 0;
  };
  bool Consistent(const WorldPoint& p) const noexcept;
  bool Triple(const WorldPoint& a, const WorldPoint& b, const WorldPoint& c) const noexcept;
  void TryStart(Step* step) noexcept;
  void Close(Step* step) noexcept;
  void Push(const WorldPoint& p) noexcept;  // into the recent-points ring
  void PopPool() noexcept;
  const WorldPoint& Recent(int back) const noexcept;  // back = 0: the latest point

  SegmentOptions o_;
  double g_cm_s2_;
  WorldPoint recent_[4];
  int n_ = 0;
  bool close_pending_ = false;  // max_points reached: closed at the next Add or Finish
  Candidate pool_[kPoolSize];
  int pool_n_ = 0;
  long long outliers_ = 0, fragments_ = 0;
};

}  // namespace spinstrike

// spinstrike/predict.hpp — where and when a served ball crosses the robot's hitting plane
// y = y_hp: the paper's predictors (Eq. 6 for x_hp, the linear Eq. 7/8 for z_hp and T_h per
// spin class), a physics predictor (drag + Magnus flight fitted to the measured points,
// propagated through the Nakashima bounce), a hybrid (linear models on physics-informed
// features) and a progressive-refinement predictor that updates with every later point
// until a commit deadline before contact.
//
// Runtime library: Eigen only (the robot links it). Units at this interface are those of
// the dataset (cm, cm/s, cm/s^2, ms); physics parameters are SI (spinstrike/physics.hpp).
// Evaluation functions are noexcept and allocate nothing; LinearModel/Regressors allocate
// only when built or loaded. Models and file keys: docs/predict.md.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/physics.hpp"

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// Spin classes and point-11 features

// SpinClass (kTop = 0, kBack = 1, kNone = 2), ToString and SpinClassFromString come from
// spinstrike/base.hpp; the models are indexed by the class.
inline constexpr int kSpinClassCount = 3;
static_assert(static_cast<int>(SpinClass::kNone) == 2, "models are indexed by SpinClass");

// The dataset's point-11 features of one throw (INTERFACES.md): points 2 and 11, velocity
// and the Magnus part of the vertical acceleration at point 11 (cm, cm/s, cm/s^2).
struct PlaneFeatures {
  double x2 = 0, y2 = 0, z2 = 0;
  double x11 = 0, y11 = 0, z11 = 0;
  double vx11 = 0, vy11 = 0, vz11 = 0;
  double az11 = 0, az_vy11 = 0;  // az_vy11 = az11 / vy11 [1/s]
};

// The paper's Eq. 6: the straight line in the X-Y plane through points 2 and 11, evaluated
// at y = y_hp_cm. NaN when y11 == y2. Real-time safe.
double PaperXhp(const PlaneFeatures& f, double y_hp_cm) noexcept;

// Inputs a linear model can use. The first eight are dataset columns; the rest come from
// the physics estimate at point 11 (PhysicsPrediction).
enum class Feature {
  kZ11, kY11, kVz11, kVy11, kAzVy11, kX11, kVx11, kAz11,
  kXEq6,      // Eq. 6 x_hp [cm]
  kXPhys,     // physics x_hp [cm]
  kZPhys,     // physics z_hp [cm]
  kTPhys,     // physics T_h [ms]
  kKwx,       // fitted k_M w, x component [1/s] (top/backspin axis)
  kKwy,       // y component [1/s]
  kKwz,       // z component [1/s] (sidespin)
  kCount
};
inline constexpr int kFeatureCount = static_cast<int>(Feature::kCount);
// Names as in files: z11, y11, vz11, vy11, az_vy11, x11, vx11, az11, x_eq6, x_phys, z_phys,
// t_phys_ms, kwx, kwy, kwz.
const char* ToString(Feature feature);
bool FeatureFromString(const std::string& text, Feature* feature);
// Whether a feature needs the physics estimate (and so the measured points).
bool IsPhysicsFeature(Feature feature);

// Every feature's value for one throw; NaN where unknown.
using FeatureVector = std::array<double, kFeatureCount>;

// A linear model y = coef[0] + sum_i coef[i+1] * x[features[i]]. Invariant (checked by
// Valid()): coef.size() == features.size() + 1; se empty or the same size as coef.
struct LinearModel {
  std::vector<Feature> features;
  std::vector<double> coef;  // bias first
  std::vector<double> se;    // standard errors of coef (empty: unknown)
  bool Valid() const;
  bool empty() const { return coef.empty(); }
  // NaN if any used feature is NaN. Real-time safe.
  double Evaluate(const FeatureVector& x) const noexcept;
};

// The paper's feature set of Eq. 7/8: z11, y11, vz11, vy11, az11/vy11.
const std::vector<Feature>& PaperFeatures();

// ---------------------------------------------------------------------------------------
// Physics parameters and the flight propagator

// A rig's own table bounce, learned from its flights (fit-regressors, docs/predict.md): the
// Nakashima outcome plus a linear correction of its outgoing velocity. With u = [1, v, r w]
// just before the impact (m/s; r w: the spin as the speed of the ball's surface) the
// correction adds coef * u to v just after it (the spin is Nakashima's). Inactive:
// Nakashima alone.
struct BounceCorrection {
  bool active = false;
  Eigen::Matrix<double, 3, 7> coef = Eigen::Matrix<double, 3, 7>::Zero();
  int bounces = 0;  // training bounces it was fitted on
};
// The halves of the table a correction applies to: the robot's (y below the net) and the
// launcher's (a served ball's first bounce).
enum class TableHalf { kRobot = 0, kLauncher = 1 };
inline constexpr int kTableHalfCount = 2;
const char* ToString(TableHalf half);  // "robot", "launcher"

struct PhysicsParams {
  BallModel ball;       // k_D, k_M, radius, gravity (SI)
  SurfaceModel table;   // e, mu
  TableGeometry geometry;
  std::array<BounceCorrection, kTableHalfCount> bounce;  // indexed by TableHalf; inactive by default
};

// The table half under a ball at p_m.
TableHalf HalfAt(const TableGeometry& geometry, const Eigen::Vector3d& p_m) noexcept;
// The bounce the propagator applies: Nakashima's (TableBounce) with the correction of the
// half it lands on when that one is active. Real-time safe.
BallState ApplyTableBounce(const PhysicsParams& physics, const BallState& before) noexcept;

// Where the propagated flight crosses y = y_hp moving toward -Y.
struct PlaneCrossing {
  bool ok = false;       // false: fell off, stopped, or took longer than the limit
  double x_cm = 0, z_cm = 0;
  double t_ms = 0;       // on the clock of the start state
  int bounces = 0;       // table bounces on the way
  double t_bounce_ms = 0;  // first bounce (valid when bounces > 0)
  BallState after_bounce;  // SI, right after the first bounce (valid when bounces > 0)
  BallState at_plane;    // SI
};

// Which table contacts a propagation applies: none (a flight segment), on the table (the
// ball's centre within one radius of the outline: an edge ball bounces), or anywhere on the
// plane z = 0 (real logs whose table outline is uncertain, and
// predictions, which assume the serve bounces: see PredictPhysics).
enum class BounceMode { kNone, kTable, kInfinitePlane };

// Propagates a ball state (SI, at time t_ms) through drag + Magnus flight and table bounces
// (ApplyTableBounce: Nakashima's, corrected where physics.bounce is active) until it crosses
// y = y_hp_cm. The first bounce is applied as `first_bounce`
// says (inside the table outline by default; kInfinitePlane: wherever the ball meets the
// table's plane), later ones inside the outline only; kNone is treated as kTable. Uses RK4
// steps of at most step_ms with bounce and plane crossing located by bisection to 1e-7 s.
// Real-time safe: no allocation; ~0.6 s of flight costs about 1000 flight evaluations.
PlaneCrossing PropagateToPlane(const PhysicsParams& physics, const BallState& start, double t_ms, double y_hp_cm,
                               double step_ms = 1.0, double max_duration_ms = 2000.0,
                               BounceMode first_bounce = BounceMode::kTable) noexcept;

// Positions (cm) of the flight from `start` (SI, at t0_ms) at non-decreasing times
// t_ms[0..n) >= t0_ms, with bounces as `mode` says. Writes n positions. Real-time safe.
// Returns false on non-finite states or times before t0_ms.
bool PositionsAt(const PhysicsParams& physics, const BallState& start, double t0_ms, const double* t_ms, int n,
                 Eigen::Vector3d* p_cm, BounceMode mode, double step_ms = 2.0) noexcept;
// The state dt_ms later (dt_ms >= 0), with bounces as `mode` says. Real-time safe.
BallState Advance(const PhysicsParams& physics, const BallState& start, double dt_ms, BounceMode mode,
                  double step_ms = 2.0) noexcept;

// ---------------------------------------------------------------------------------------
// State estimation from measured points (runtime, Eigen only)

// A flight segment (no bounce inside) fitted with the drag + Magnus model: the state at
// the segment's last point and the spin term kw = k_M * w.
struct FlightEstimate {
  bool ok = false;
  BallState state;           // SI, at t_ms; w_radps = kw / k_M
  double t_ms = 0;
  Eigen::Vector3d kw_per_s = Eigen::Vector3d::Zero();  // k_M * w [1/s]
  double rms_cm = 0;         // residual RMS of the measured points
  int points = 0, iterations = 0;
};

// Options of EstimateFlight. Validate() names the violated constraint.
struct EstimatorOptions {
  double position_sd_cm = 0.3;     // expected measurement noise (weights the prior)
  double kw_prior_sd_per_s = 0.5;  // prior sd of each kw component around kw_prior
  // Prior sd of the kw component along the horizontal flight direction (spin along the
  // flight: the flight barely shows it, the bounce turns it into a sideways kick); 0 = the
  // same as the others. The heading is taken from the initial guess's velocity.
  double kw_prior_along_sd_per_s = 0.0;
  // Prior sd of the vertical kw component (sidespin: curves the flight sideways); 0 = the same
  // as the others.
  double kw_prior_vertical_sd_per_s = 0.0;
  Eigen::Vector3d kw_prior_per_s = Eigen::Vector3d::Zero();
  bool fit_spin = true;            // false: kw is fixed at kw_prior
  int max_iterations = 8;
  double step_ms = 4.0;            // RK4 step of the model
  // Every violated constraint; empty when valid.
  Violations Validate() const;
};

inline constexpr int kMaxEstimatorPoints = 128;

// Gauss-Newton (Levenberg-damped, Eigen LDLT, fixed-size) fit of initial position,
// velocity and kw to points[0..n) (3 <= n <= kMaxEstimatorPoints, time order, no bounce).
// Initial guess from a per-axis quadratic fit. Real-time safe (no allocation).
FlightEstimate EstimateFlight(const PhysicsParams& physics, const WorldPoint* points, int n,
                              const EstimatorOptions& options) noexcept;

// ---------------------------------------------------------------------------------------
// Predictors

enum class PredictorKind { kPaper, kPhysics, kHybrid };
const char* ToString(PredictorKind kind);  // "paper", "physics", "hybrid"
bool PredictorKindFromString(const std::string& text, PredictorKind* kind);

// Linear models of one spin class. Paper: z_hp and t_h (Eq. 7/8); x_hp is Eq. 6. Hybrid:
// z_hp, t_h and x_hp on physics-informed features (empty when not fitted).
struct ClassModels {
  LinearModel paper_z_hp, paper_t_h;
  LinearModel hybrid_z_hp, hybrid_t_h, hybrid_x_hp;
};

// Options of the progressive refinement.
struct RefineOptions {
  double deadline_ms = 100.0;      // commit when predicted contact is this close
  int min_post_bounce_points = 3;  // post-bounce points before the post-bounce fit is used
  double bounce_guard_ms = 8.0;    // points this close to the predicted bounce are skipped
  Violations Validate() const;
};

// A spin prior learned from the throws (fit-regressors, docs/predict.md): the mean of
// kw = k_M w is linear in the velocity a first fit finds at the feature point, kw = coef *
// [1, v (m/s)], with per-axis sd (x: the top/backspin axis, y: spin along the flight, z:
// sidespin) as the prior's; a launcher's wheel speeds set both. It applies to flights whose
// first bounce, propagated from the first fit, is on the robot's half (a served ball keeps the
// estimator's prior; docs/predict.md). Inactive: the estimator's fixed prior.
struct LearnedSpinPrior {
  bool active = false;
  Eigen::Matrix<double, 3, 4> coef = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Vector3d sd_per_s = Eigen::Vector3d::Constant(0.5);
  int throws = 0;  // training throws it was fitted on
  // The estimator options with this prior for a flight whose first fit found v_mps (the
  // estimator's own when inactive). Real-time safe.
  EstimatorOptions Apply(const EstimatorOptions& base, const Eigen::Vector3d& v_mps) const noexcept;
};

// Everything a predictor needs (regressors.yml, docs/predict.md).
struct Regressors {
  double y_hp_cm = table::kDefaultHittingPlaneYCm;
  int feature_point = 11;          // the paper's point 11
  PredictorKind primary = PredictorKind::kPaper;  // fills x_hp, z_hp, t_h_ms
  SpinClass none_uses = SpinClass::kTop;  // models used for spin "none" unless it has its own
  std::array<ClassModels, kSpinClassCount> models;
  std::array<bool, kSpinClassCount> has_class{{false, false, false}};
  PhysicsParams physics;
  EstimatorOptions estimator;
  RefineOptions refine;
  // The rig's learned bounce (FitBounceCorrections), applied by the refinement only: it
  // follows the spin of a whole pre-bounce flight, which 11 points do not pin down (at the
  // feature point the hybrid's regression learns the bounce's effect; docs/predict.md).
  std::array<BounceCorrection, kTableHalfCount> learned_bounce;
  LearnedSpinPrior spin_prior;  // used by the physics fit at the feature point and the refinement's pre-bounce fits
  // The class whose models serve `spin` (none -> none_uses when it has no models).
  SpinClass ModelClass(SpinClass spin) const;
  bool HasHybrid() const;
};

// One prediction: x, z on the hitting plane and T_h from the feature point (ms).
struct Prediction {
  bool ok = false;
  double x_hp_cm = 0, z_hp_cm = 0, t_h_ms = 0;
};

// The physics estimate at the feature point: fitted flight of points 1..11 and its
// propagation to the plane; also fills the physics features of `x`.
struct PhysicsPrediction {
  Prediction prediction;
  FlightEstimate flight;
  PlaneCrossing crossing;
};
// points: the throw's measured points in order (at least feature_point of them); t_h
// counts from points[feature_point-1]. The propagation's first bounce is on the table's
// plane, not only inside its outline (kPredictionBounce): the robot strikes balls that
// bounce on its half, and for a serve landing near the end line the bounce point's
// uncertainty at point 11 (several cm) would otherwise turn some of them into a fall past
// the table, tens of cm off (docs/decisions.md). Real-time safe.
inline constexpr BounceMode kPredictionBounce = BounceMode::kInfinitePlane;
PhysicsPrediction PredictPhysics(const Regressors& regs, const WorldPoint* points, int n) noexcept;

// The features of a throw: dataset values plus, when `physics` is given and ok, the physics
// ones (NaN otherwise).
FeatureVector MakeFeatures(const PlaneFeatures& f, double y_hp_cm, const PhysicsPrediction* physics) noexcept;

// Paper predictor: Eq. 6 and the class's paper models. Real-time safe.
Prediction PredictPaper(const Regressors& regs, SpinClass spin, const FeatureVector& x) noexcept;
// Hybrid predictor: the class's hybrid models (not ok when absent or features NaN).
Prediction PredictHybrid(const Regressors& regs, SpinClass spin, const FeatureVector& x) noexcept;

// Progressive refinement for one throw. Feed points in time order with AddPoint(); from the
// feature point on it predicts, refitting the flight with every point: before the bounce all
// points so far (pre-bounce fit, propagated through the bounce), after it the points since
// the latest bounce (kw carried through the bounce model as the prior), through every bounce
// before the plane (a served ball bounces on the launcher's half first). It commits, and ignores
// further points, once the predicted contact is within refine.deadline_ms of the latest
// point. Invariant: points are stored in time order, at most kMaxEstimatorPoints. Runtime:
// AddPoint is noexcept and allocates nothing.
class RefiningPredictor {
 public:
  RefiningPredictor(const Regressors& regs, SpinClass spin) noexcept;
  void Reset() noexcept;
  // Adds a measured point; returns the current prediction, ok from the feature point on.
  // Right after adding the feature point the caller may install its own point-11
  // prediction (e.g. the hybrid's) with SetFeaturePointPrediction; later points refit.
  struct Update {
    bool ok = false;
    Prediction prediction;  // t_h_ms from the feature point
    double t_contact_ms = 0;  // predicted absolute contact time
    double t_latest_ms = 0;   // time of the latest point
    bool post_bounce = false;  // the post-bounce fit was used
    bool committed = false;
  };
  Update AddPoint(const WorldPoint& point) noexcept;
  void SetFeaturePointPrediction(const Prediction& p) noexcept;
  bool committed() const { return committed_; }
  SpinClass spin() const { return spin_; }  // the class it was made for
  // The committed prediction, or the latest one if the deadline never came.
  const Update& latest() const { return latest_; }

 private:
  Update Predict() noexcept;
  const Regressors* regs_;
  PhysicsParams physics_;  // regs_->physics with the learned bounce
  SpinClass spin_;
  std::array<WorldPoint, kMaxEstimatorPoints> points_{};
  int n_ = 0;
  double t_feature_ms_ = 0;
  bool committed_ = false;
  bool have_feature_prediction_ = false;
  Prediction feature_prediction_;
  static constexpr int kMaxSegments = 8;  // flight segments followed: up to 7 bounces
  FlightEstimate pre_;  // latest pre-bounce fit
  EstimatorOptions pre_options_;  // its options: the spin prior set at the feature point
  // Bounce s as segment s's latest fit predicts it (0: none known).
  std::array<double, kMaxSegments> t_bounce_ms_{};
  // The latest fit of each later segment and its crossing, for its points [begin, end) and
  // prior: refitted only when those change (a segment before the latest bounce stops changing).
  struct SegmentFit {
    int begin = -1, end = -1;
    Eigen::Vector3d kw_prior = Eigen::Vector3d::Zero();
    FlightEstimate fit;
    PlaneCrossing crossing;
  };
  std::array<SegmentFit, kMaxSegments> segments_{};
  Update latest_;
};

}  // namespace spinstrike

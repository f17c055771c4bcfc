// spinstrike/fit.hpp — offline fitting of the hitting-plane predictors: linear least
// squares with diagnostics (Eigen QR/SVD, optional Huber via Ceres), seeded train/test
// splits and k-fold cross-validation, the regressors of fit-regressors, and the Ceres fits
// of a flight's state and spin and of the ball/table constants (k_D, k_M, e, mu) from logged
// flights (fit-physics). The files they write (regressors.yml, physics.yml) are
// spinstrike/params.hpp's. Offline (links Ceres). Errors name the file, column or key.
// Formats and models: docs/predict.md.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/predict.hpp"

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// Linear least squares

struct LinearFitOptions {
  bool robust = false;          // Huber loss via Ceres, started from the least-squares fit
  double huber_delta = 1.0;     // residual scale of the Huber loss, units of the target
  double max_condition = 1e7;   // condition number of the column-scaled design
  Violations Validate() const;
};

struct LinearFitSummary {
  std::vector<double> coef, se;  // bias first
  int n = 0;
  double rms = 0, mae = 0;       // of the training residuals
  double condition = 0;          // of the column-scaled design with intercept
  bool robust = false;
  std::string BriefReport() const;
};

// Fits y = b + X w. `names` names X's columns (for messages). Errors: fewer rows than
// parameters, non-finite values (row and column named), a constant column, a rank-deficient
// or ill-conditioned design (naming the columns involved). Standard errors from
// sigma^2 (X^T X)^-1 with sigma^2 = RSS / (n - p) (for a robust fit: at the final Huber
// weights).
Result<LinearFitSummary> FitLinear(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                   const std::vector<std::string>& names, const LinearFitOptions& options = {});

// Reproducible split: each class's ids shuffled with a seeded splitmix64 Fisher-Yates, the
// first round(n * test_fraction) go to test. Same ids + seed -> same split on every platform.
struct Split {
  std::vector<int> train, test;
};
Split SplitIds(std::vector<int> ids, double test_fraction, std::uint64_t seed);
// k folds of `n` items (fold of item i after a seeded shuffle), values 0..k-1.
std::vector<int> FoldAssignment(int n, int folds, std::uint64_t seed);

// ---------------------------------------------------------------------------------------
// Physics fits (Ceres)

// The 11-point fit of the brief with Ceres (offline reference of the runtime
// EstimateFlight): state at the first point and kw through drag + Magnus, the same priors.
FlightEstimate FitFlightCeres(const PhysicsParams& physics, const std::vector<WorldPoint>& points,
                              const EstimatorOptions& options);

// One logged flight: its measured points (cm, ms) and an optional spin label.
struct LoggedFlight {
  int id = 0;
  std::string spin;  // "top", "back", "none" or empty
  std::vector<WorldPoint> points;
};

// Splits a positions log (frame,t_ms,x_cm,y_cm,z_cm; NaN rows skipped) into flights at time
// gaps > gap_ms between finite points; flights with fewer than min_points points dropped.
// When `throws_csv` is given (throw,spin,t_first_ms and t_last_ms or n_points) flights are
// taken from it instead and labelled: from t_first_ms to t_last_ms, or n_points points.
Result<std::vector<LoggedFlight>> ReadFlights(const std::string& positions_csv, const std::string& throws_csv,
                                              double gap_ms = 150.0, int min_points = 20);

struct PhysicsFitOptions {
  PhysicsParams initial;        // starting values (and radius, gravity)
  double huber_cm = 1.0;        // robust loss scale
  double max_flight_ms = 1200;  // points later than this after a flight's start are ignored
  double step_ms = 5.0;         // RK4 step of the model (at most; 5 ms: ~1e-10 relative error)
  int max_iterations = 100;
  Violations Validate() const;
};

// One flight's own constants (k_D 1/m, k_M 1/rad, e, mu, in this order) and their standard
// errors, fitted with the flight's state and spin, held loosely at the population's.
struct FlightConstants {
  bool ok = false;
  Eigen::Vector4d value = Eigen::Vector4d::Zero();
  Eigen::Vector4d sd = Eigen::Vector4d::Zero();  // NaN where not computable
};

// Ball-to-ball variation of one constant over the flights that determine it: the median,
// the robust sd (1.4826 x MAD) of the per-flight estimates, their median standard error,
// and the spread left when that error is taken out: sqrt(max(0, robust_sd^2 - median_se^2)).
struct ConstantSpread {
  std::string name;  // k_D, k_M, e, mu
  int flights = 0;
  double median = 0, robust_sd = 0, median_se = 0, spread = 0;
};

// One used flight's fitted spin and where its axis points. The nominal axis is e_z x h
// (h = the horizontal launch heading) for topspin and its opposite for backspin (the
// simulator's convention); `side_deg` tilts it toward +Z (sidespin, measured by the lateral
// curve), `gyro_deg` rotates it about +Z (toward -h: spin along the flight, measured only
// through the bounce's sideways kick: meaningful when `bounce_used`). Both as the simulator
// draws its jitter angles.
struct FlightSpin {
  int id = 0;
  std::string spin;
  Eigen::Vector3d w_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d v0_mps = Eigen::Vector3d::Zero();
  bool bounce_used = false;
  int points = 0;
  int points_after_bounce = 0;  // fitted points after the bounce (0 without it)
  double side_deg = 0, gyro_deg = 0;  // NaN for a spin too small to have an axis (< 20 rad/s)
  Eigen::Vector3d p0_m = Eigen::Vector3d::Zero();  // fitted position at the first used point
  // Robust sd (1.4826 x median absolute deviation) of the fit's residuals per axis, cm.
  Eigen::Vector3d residual_sd_cm = Eigen::Vector3d::Zero();
  FlightConstants constants;  // this flight's own k_D, k_M, e, mu
};

// Per spin class: mean and sd of |w| and of the two tilt angles (gyro over bounce flights only).
struct SpinAxisStats {
  std::string spin;
  int flights = 0, bounce_flights = 0;
  double w_mean = 0, w_sd = 0, side_mean = 0, side_sd = 0, gyro_mean = 0, gyro_sd = 0;
};
std::vector<SpinAxisStats> SpinAxisStatistics(const std::vector<FlightSpin>& spins);

// Per spin class, what EstimateSpinAxisNoise (below) finds.
struct SpinAxisNoise {
  std::string spin;
  int flights = 0, bounce_flights = 0, replicates = 0;
  double side_rms_deg = 0, gyro_rms_deg = 0;        // estimation error
  double side_spread_deg = 0, gyro_spread_deg = 0;  // measured sd with the error removed
};

struct PhysicsFitSummary {
  PhysicsFile result;
  std::vector<FlightSpin> spins;  // per used flight
  std::vector<SpinAxisNoise> axis_noise;  // filled by the caller (EstimateSpinAxisNoise), may be empty
  std::vector<ConstantSpread> spreads;     // k_D, k_M, e, mu over the flights (k_M, e, mu: bounce flights)
  int flights_used = 0, flights_dropped = 0;
  std::vector<std::string> notes;   // why flights were dropped
  double rms_cm = 0;
  std::string BriefReport() const;
  std::string FullReport() const;
};

// Fits k_D, k_M, e and mu jointly with every flight's initial state and spin (rad/s)
// through drag + Magnus flight and the Nakashima bounce, with a Huber loss on the point
// residuals. Bounces count inside the table outline only (a ball past the end line falls
// on); a served ball bounces on both halves. A flight is used when its first bounce has 6
// points before it; with fewer than 6 after it only the pre-bounce part is used (drag and
// Magnus only). Each flight is first fitted alone with the starting constants, then all
// jointly (Schur elimination of the flights: memory grows with the points, not with points
// x flights), then each again with its own constants (`FlightSpin::constants`, `spreads`).
// Errors: no usable flight, invalid options.
Result<PhysicsFitSummary> FitPhysics(const std::vector<LoggedFlight>& flights, const PhysicsFitOptions& options);

// How much of the tilts' spread the measurement alone makes (parametric bootstrap). Every
// used top/back flight of `fit` with an axis is rebuilt with its fitted state and its spin
// turned onto the nominal axis (both tilts 0) at its own sample times, the fitted k_D, k_M,
// e, mu, and Gaussian noise of its own residual sd per axis; each of `replicates` noise
// draws is refitted as FitPhysics fits (constants held), and the tilts it finds are pure
// estimation error. Per class: their rms (gyro over bounce flights only) and the spread
// left for the launcher, sqrt(max(0, sd^2 - rms^2)) with sd from SpinAxisStatistics.
Result<std::vector<SpinAxisNoise>> EstimateSpinAxisNoise(const std::vector<LoggedFlight>& flights,
                                                         const PhysicsFitSummary& fit,
                                                         const PhysicsFitOptions& options, int replicates,
                                                         std::uint64_t seed);

// ---------------------------------------------------------------------------------------
// The rig's own table bounce (fit-regressors; docs/predict.md)

// One table bounce seen in a throw's points: the states just before and just after the
// impact at the time t_ms the pre-bounce flight reaches the table, from drag + Magnus fits
// of the points on either side (the post-bounce fit integrated back to that time).
struct MeasuredBounce {
  int throw_id = 0;
  TableHalf half = TableHalf::kRobot;
  double t_ms = 0;
  BallState before, after;  // SI
  int points_before = 0, points_after = 0;
  double contact_gap_cm = 0;  // post-bounce fit's ball bottom above the table at t_ms
};

// The bounces of one throw: a point lower than both neighbours within 6 cm of the table,
// whose neighbours rise by 2 cm together, separates two flight segments; each bounce with
// at least `min_points` points on both sides (at most 40 nearest used) whose fits meet
// within 3 cm at the contact is measured. Points in time order; never fails (a throw
// without a measurable bounce gives none).
std::vector<MeasuredBounce> MeasureBounces(const PhysicsParams& physics, const EstimatorOptions& estimator,
                                           int throw_id, const std::vector<WorldPoint>& points, int min_points = 5);

// Fits (*corrections)[half] on `train` for each half with at least `min_bounces` bounces,
// relative to the Nakashima bounce of `physics`: each component of the outgoing velocity
// less Nakashima's is a ridge regression on u = [1, v, r w] before the impact, with the
// penalty (or no correction, or a constant one) chosen by leave-one-out error. Halves with
// fewer bounces stay inactive. Scores the outgoing velocity on `train` (leave-one-out) and
// `test`. (The spin after the bounce stays Nakashima's: measured from the short flights
// between bounces it is too noisy to learn; docs/predict.md.)
std::array<BounceScores, kTableHalfCount> FitBounceCorrections(
    const PhysicsParams& physics, const std::vector<MeasuredBounce>& train, const std::vector<MeasuredBounce>& test,
    int min_bounces, std::array<BounceCorrection, kTableHalfCount>* corrections);

// What fitting the spin prior found: per axis of kw, the share of its variance the
// velocity explains (R^2) and the residual sd (1/s), over `throws`.
struct SpinPriorScores {
  int throws = 0;
  Eigen::Vector3d r2 = Eigen::Vector3d::Zero(), sd_per_s = Eigen::Vector3d::Zero();
};
// Fits *prior (LearnedSpinPrior: kw linear in [1, v]) by least squares per axis on pairs of the
// feature-point fit's velocity v_mps[i] and the spin term kw_per_s[i] the throw's whole
// pre-bounce flight shows; its sd is the residual sd. Fewer than `min_throws` pairs, or a
// singular design: inactive.
SpinPriorScores FitSpinPrior(const std::vector<Eigen::Vector3d>& v_mps, const std::vector<Eigen::Vector3d>& kw_per_s,
                             int min_throws, LearnedSpinPrior* prior);

// ---------------------------------------------------------------------------------------
// fit-regressors

struct RegressorFitOptions {
  double test_fraction = 0.23;  // the paper: 364/110 (z, topspin) etc.
  std::uint64_t seed = 1;
  int folds = 5;
  bool robust = false;
  double huber_z_cm = 2.0, huber_t_ms = 5.0, huber_x_cm = 2.0;
  int min_class_throws = 30;     // per fitted class (train + test)
  double y_hp_cm = table::kDefaultHittingPlaneYCm;
  std::vector<Feature> paper_features;   // empty: the paper's (Eq. 7/8)
  bool hybrid = true;            // also fit the hybrid models (needs the points file)
  PredictorKind primary = PredictorKind::kHybrid;  // when the hybrid is fitted
  PhysicsParams physics;
  std::string physics_source = "defaults (PHYSICS.md)";
  EstimatorOptions estimator;
  // Measure estimator.position_sd_cm on the dataset instead: the median of its fit_rms_cm
  // column (the point-11 fit's residual rms over the three axes) / sqrt(3), the noise of
  // this rig's points (kept as given when the column is missing).
  bool position_sd_from_data = false;
  RefineOptions refine;
  // Learn the rig's table bounce from the training throws' points (FitBounceCorrections);
  // false: Nakashima alone with the physics constants.
  bool learn_bounce = true;
  int min_bounces = 12;  // per table half
  // Learn the spin prior from the training throws (FitSpinPrior); false (the default): the
  // estimator's. Opt-in: on the real flights it trades point-11 z for T_h and x
  // (docs/predict.md).
  bool learn_spin_prior = false;
  Violations Validate() const;
};

// Fits the paper models (and the hybrid ones) per spin class. `points` may be null when
// !options.hybrid. Errors: a class with too few throws (named, with counts), a singular
// design (columns named), throws missing from the points file.
Result<RegressorsFile> FitRegressors(const Dataset& dataset, const ThrowPoints* points,
                                     const RegressorFitOptions& options);

// Writes the fit report (Markdown + plots) of fit-regressors into `dir`.
Status WriteFitReport(const std::string& dir, const RegressorsFile& file, const Dataset& dataset);
// Writes the fit-physics report into `dir`.
Status WritePhysicsReport(const std::string& dir, const PhysicsFitSummary& summary);

}  // namespace spinstrike

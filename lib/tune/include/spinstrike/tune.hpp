// spinstrike/tune.hpp — `spinstrike tune-fuzzy`: ideal tilts from the strike simulation and
// the membership sets of both tilt controllers fitted to them with Ceres.
//
// Method (docs/strike.md): every training throw gets its IDEAL tilt (FindIdealTilt with
// the true contact point and time, so it isolates the racket-angle question); the
// controller's inputs are what the runtime would see (contact height and |a_z/v_y|). The
// sets of every variable are re-parameterised as a Ruspini partition of its universe by
// 9 positive gaps (softmax of 9 logits), which keeps the sets ordered, overlapping,
// covering and shouldered by construction; Ceres (Levenberg-Marquardt, central numeric
// differences: the exact centroid is piecewise smooth) minimises the Huber-robust sum of
// (controller tilt - ideal tilt)^2 plus a weak prior toward the start, over the shared
// z_hp sets and each class's spin and tilt sets (45 parameters). Rules stay verbatim.
//
// Target spinstrike_tune: offline (Ceres, OpenCV through io, PLplot through report).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/fuzzy.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/kinematics.hpp"
#include "spinstrike/physics.hpp"
#include "spinstrike/strike.hpp"

namespace spinstrike {

// The ball at the hitting plane of one throw, as truth.csv (simulate) holds it, or as a
// real dataset's extra columns give it (see ReadPlaneStates). Units cm, cm/s, rad/s, ms.
struct PlaneState {
  int throw_id = 0;
  std::string spin;             // top / back / none
  double t_hit_abs_ms = 0.0;    // log clock
  Eigen::Vector3d p_cm = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_cm_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_rad_s = Eigen::Vector3d::Zero();
  double launch_deg = std::numeric_limits<double>::quiet_NaN();  // truth.csv only (analysis)
  BallState ToBallState() const;  // SI
};

// truth.csv of `spinstrike simulate`, read by its one reader (ReadTruthCsv,
// spinstrike/sim.hpp): x_hit, z_hit, t_hit_abs_ms, v/w_hit per throw; y is the hitting
// plane y_hp_cm. Errors name the file, line and column (missing columns, non-finite values).
Result<std::vector<PlaneState>> ReadTruthPlaneStates(const std::string& path, double y_hp_cm);

// Real data: the dataset's own extra columns vx_hit_cm_s, vy_hit_cm_s, vz_hit_cm_s,
// wx_hit_rad_s, wy_hit_rad_s, wz_hit_rad_s (a spin estimate at the plane) with its x_hit,
// z_hit and t11_ms + t_hit_ms. An Error names the dataset and the missing columns.
Result<std::vector<PlaneState>> DatasetPlaneStates(const Dataset& dataset, double y_hp_cm);

// One training/evaluation throw.
struct TuningSample {
  int throw_id = 0;
  SpinClass spin = SpinClass::kTop;   // the dataset's class (the controller the runtime would use)
  double z_hp_cm = 0.0;               // controller input 1
  double spin_per_s = 0.0;            // controller input 2, |a_z/v_y|
  double ideal_tilt_deg = 0.0;        // the aim's ideal (IdealTiltOptions::aim)
  double ideal_landing_error_cm = 0.0; // landing-target aim: |land_y - target|
  // The success window of tilt at the true contact (FindSuccessWindow) and the
  // landing-target tilt (FindIdealTilt), whichever the aim.
  double window_lo_deg = std::numeric_limits<double>::quiet_NaN();
  double window_hi_deg = std::numeric_limits<double>::quiet_NaN();
  double target_tilt_deg = std::numeric_limits<double>::quiet_NaN();
  // What the controller does not see, for the analysis of the report: the true ball at
  // the plane and the launch.
  double vy_cm_s = 0.0, vz_cm_s = 0.0, spin_rev_s = 0.0;
  double launch_deg = std::numeric_limits<double>::quiet_NaN();
  bool held_out = false;
  // To strike it again: the true incoming flight and plan.
  FlightPath incoming;
  double x_true_cm = 0.0, z_true_cm = 0.0, t_h_ms = 0.0, plan_t0_ms = 0.0;
};

// The controller's inputs for one dataset row: today the row's measured crossing height
// z_hit and |az_vy11| (what a perfect contact predictor would feed the controller); the
// real predictors (regressors.yml) replace this.
using TuningInputs = std::function<void(const DatasetRow& row, double* z_hp_cm, double* spin_per_s)>;

struct SampleBuildSummary {
  int rows = 0, used = 0;
  int no_spin_class = 0;    // spin "none"
  int no_plane_state = 0;   // no truth throw within max_match_ms of the row's crossing
  int no_ideal = 0;         // no success window (window aim) / no tilt lands within max_ideal_error_cm (target aim)
};

// Ideal tilts for every top/back row of a dataset, its ball state at the plane matched by
// time (t11_ms + t_hit_ms vs t_hit_abs_ms, nearest within max_match_ms).
Result<std::vector<TuningSample>> BuildTuningSamples(const Dataset& dataset, const std::vector<PlaneState>& states,
                                                     const StrikeModel& model, const RobotParams& robot,
                                                     const IdealTiltOptions& ideal, const TuningInputs& inputs,
                                                     SampleBuildSummary* summary, double max_match_ms = 30.0,
                                                     double max_ideal_error_cm = 5.0,
                                                     const std::function<void(int, int)>& progress = {});

// The tuning loss per throw. kTilt: controller tilt - ideal tilt (deg). kMargin: the same
// divided by the throw's half window width and multiplied by the median half width of the
// training windows (still deg-sized): a throw with a narrow window counts more, and
// |residual| < median half width means "inside the window".
// kWindow: the margin fit, then a second solve whose residual has a soft dead zone of
// dead_fraction of each throw's half window around its centre (e - d tanh(e / d)): throws
// already well inside their window stop pulling, those outside get the fit's attention —
// closer to "count the returns" than a least-squares fit to the centres.
enum class TuneLoss { kWindow = 0, kMargin, kTilt };
const char* ToString(TuneLoss loss) noexcept;  // window, margin, tilt
bool TuneLossFromString(const std::string& text, TuneLoss* loss) noexcept;

struct TuneOptions {
  TuneLoss loss = TuneLoss::kWindow;
  double dead_fraction = 0.6;     // window loss: dead zone as a share of the half window
  double holdout_fraction = 0.3;  // share of each class held out (deterministic from seed)
  std::uint64_t seed = 1;
  double huber_deg = 2.0;         // robust loss scale
  double prior_weight = 0.05;     // deg per unit logit change, pulls toward the start
  int max_iterations = 100;
  int restarts = 3;               // margin stage: seeded perturbed starts besides the start sets
  double output_margin_deg = 3.0; // output universes widened to cover the ideal tilts +- this
  // Every violated constraint, naming the option. Empty when valid.
  Violations Validate() const;
};

// Before/after figures of one spin class on the held-out throws.
struct ClassFigures {
  int train = 0, held_out = 0;
  double mae_train_before_deg = 0, mae_train_after_deg = 0;
  double mae_held_before_deg = 0, mae_held_after_deg = 0;
  int success_before = 0, success_after = 0, success_ideal = 0;  // held-out strikes with true contact
  int success_target = 0;  // held out, struck at the landing-target tilt
};

struct TuneSummary {
  FuzzyParams start, tuned;
  ClassFigures top, back;
  std::string solver_report;  // ceres BriefReport
  int iterations = 0;
  // Final training cost of the first (margin) stage: the best over the restarts, and the one
  // the start sets alone reached.
  double margin_cost = 0, margin_cost_from_start = 0;
  std::vector<double> err_before_top, err_after_top, err_before_back, err_after_back;  // held-out tilt errors
  std::string BriefReport() const;
  std::string FullReport() const;  // Markdown tables
  std::string window_analysis;       // Markdown: WindowAnalysis of the samples with both controllers
};

// Markdown analysis of the success windows of the samples (docs/strike.md): window widths
// per class; how much of the window centre the controller's two inputs can explain
// (least-squares fits of the centre on (z_hp, s) and on those plus the true v_y, v_z and
// spin rate at the plane and the launch angle: residual sd vs the half width); where the
// given controllers fall (inside, below, above the window) on the held-out throws.
std::string WindowAnalysis(const std::vector<TuningSample>& samples, const TiltController& before,
                           const TiltController& after);

// One target of the set fit: at the controller's inputs the tilt the sets should give and
// the half width of the success window around it (NaN: unknown; the margin and window
// losses then weigh the target as one of median width, without a dead zone).
struct TiltTarget {
  SpinClass spin = SpinClass::kTop;
  double z_hp_cm = 0.0, spin_per_s = 0.0;
  double tilt_deg = 0.0;
  double half_window_deg = std::numeric_limits<double>::quiet_NaN();
};
struct SetFitReport {
  std::string solver_report;  // ceres BriefReport of the stages
  int iterations = 0;
  double margin_cost = 0, margin_cost_from_start = 0;  // see TuneSummary
};

// The Ceres fit of the sets (rules unchanged, every variable a Ruspini partition) to tilt
// targets with options' loss, restarts and prior toward `start`; output universes widened to
// cover the targets. A class without targets keeps its own sets (the z_hp sets are shared).
// Both tune-fuzzy paths use it:
// the ideal tilts of the truth (TuneFuzzy) and the centres the strike outcomes imply
// (TuneFromStrikes, spinstrike/strike_learning.hpp).
Result<FuzzyParams> FitFuzzySets(const FuzzyParams& start, const std::vector<TiltTarget>& targets,
                                 const RobotParams& robot, const TuneOptions& options, SetFitReport* report);

// Tunes the sets (rules unchanged) on the training throws, evaluates both on the held-out
// ones (tilt error, and success when struck with the true contact point and time).
// Errors: invalid options, a class with fewer than 5 training throws, Ceres failing.
Result<TuneSummary> TuneFuzzy(const FuzzyParams& start, std::vector<TuningSample>& samples, const StrikeModel& model,
                              const RobotParams& robot, const TuneOptions& options);

// The tuning report: Markdown with the tables and PNG plots (membership functions before
// and after, control surfaces as line families, held-out tilt error histograms).
Status WriteTuneReport(const std::string& dir, const TuneSummary& summary, const std::vector<TuningSample>& samples,
                       const std::string& command);

}  // namespace spinstrike

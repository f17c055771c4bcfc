// spinstrike/strike_learning.hpp — `tune-fuzzy --strikes`: both tilt controllers learned from
// the robot's own strike outcomes alone (no truth file, no simulator), and the tilts of the
// next practice round.
//
// Method (docs/strike-learning.md): per spin class an ordered-logit model of the verdict
// against the tilt used, given the controller's inputs x = (z_hp, s): the success window
// of tilt is [mu(x) - h, mu(x) + h] with mu quadratic in the standardised inputs, and a
// strike at tilt t is net (face too closed) with probability L((mu - h - t) / sigma), long
// (too open) with L((t - mu - h) / sigma), ok otherwise (L the logistic function). Miss
// and wide say nothing about the tilt and are left out. The maximum a posteriori fit
// (Ceres; priors: the start controller for the centre, a few degrees for h and sigma)
// gives mu, h, sigma and mu's covariance; the sets are then fitted to mu at the logged
// inputs (FitFuzzySets, rules verbatim, sets kept ordered). The practice plan explores
// where mu is unsure: offsets of +-d around the learned tilt on a share of the strikes
// whose expected lost returns stay within a budget.
//
// Target spinstrike_tune (Ceres).
#pragma once

#include <Eigen/Core>

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/fuzzy.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/strike.hpp"
#include "spinstrike/tune.hpp"

namespace spinstrike {

// One logged strike (strikes CSV, INTERFACES.md): the controller that chose the tilt, its
// inputs, the tilt the arm used and the verdict.
struct StrikeOutcome {
  int throw_id = 0;
  SpinClass spin = SpinClass::kTop;  // plan_spin when the log has it (the controller used), else spin
  double z_hp_cm = 0.0, spin_per_s = 0.0, tilt_deg = 0.0;
  StrikeReason reason = StrikeReason::kOk;
};

struct StrikeLogSummary {
  int rows = 0, used = 0;
  int unplanned = 0;  // no tilt logged (no plan, or the tilt controller refused)
  int no_class = 0;   // spin none: neither controller struck
};

// Reads one strikes CSV (columns by name: throw, spin, success, reason, z_hp, spin_per_s,
// tilt_deg; plan_spin when present) and appends its strikes. Rows without z_hp, spin_per_s
// and tilt_deg (no plan) and of class none are counted, not used. Errors name the file,
// line and column: a missing column, an unknown reason or spin, success disagreeing with
// reason, some but not all of the three inputs given, a non-finite number.
Status ReadStrikeOutcomes(const std::string& path, std::vector<StrikeOutcome>* strikes, StrikeLogSummary* summary);

// The verdict model of one class. Invariant (Fitted): sd_z, sd_s, half_width_deg and
// sigma_deg positive, cov symmetric positive semi-definite.
struct OutcomeModel {
  bool fitted = false;
  int strikes = 0, ok = 0, net = 0, long_ = 0, other = 0;  // other: miss and wide (not used)
  double mean_z = 0, sd_z = 1, mean_s = 0, sd_s = 1;       // input standardisation
  std::array<double, 6> beta{};                            // mu = beta . (1, z', s', z'^2, z's', s'^2)
  double half_width_deg = 0, sigma_deg = 1;
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();  // of beta (Laplace)
  double Centre(double z_hp_cm, double spin_per_s) const;
  double CentreSd(double z_hp_cm, double spin_per_s) const;
  double PSuccess(double z_hp_cm, double spin_per_s, double tilt_deg) const;
  double PNet(double z_hp_cm, double spin_per_s, double tilt_deg) const;
  double PLong(double z_hp_cm, double spin_per_s, double tilt_deg) const;
};

struct StrikeLearningOptions {
  TuneOptions sets;                   // the set fit (FitFuzzySets; seed, loss, restarts, prior)
  // Priors of the verdict model: the centre near the start controller (intercept, linear
  // and quadratic terms of mu, deg per input sd), the half width and the verdict noise
  // log-normal around a median.
  double prior_centre_sd_deg = 10.0, prior_slope_sd_deg = 5.0, prior_curvature_sd_deg = 2.0;
  double prior_half_width_deg = 4.0, prior_sigma_deg = 1.0, prior_log_sd = 0.7;
  int min_strikes = 10;               // ok + net + long strikes for a class to be learned
  int max_iterations = 200;           // Ceres, verdict model
  // The sets are fitted to the centre at this many of each class's logged inputs at most (an
  // even stride through the log): the centre is smooth, and the set fit's cost grows with
  // its targets while a robot's log keeps growing.
  int max_targets_per_class = 200;
  // Practice plan: explore at +-max(h, explore_sd_factor * sd(mu)) (within
  // [explore_min_deg, explore_max_deg]) on a share of the strikes that is at most
  // explore_share_max, at most explore_sd_factor * sd(mu) / h (less where mu is sure), and
  // costs at most explore_budget of the round's strikes in expected returns.
  double explore_budget = 0.15, explore_share_max = 0.5, explore_sd_factor = 2.0;
  double explore_min_deg = 1.0, explore_max_deg = 15.0;
  int practice_cycle = 20;            // offsets per class in practice.yml
  Violations Validate() const;
};

struct ClassLearning {
  OutcomeModel model;
  bool learned = false;
  int logged = 0, logged_ok = 0;      // strikes of the class in the logs, and their returns
  // The model's expected success of a strike at the logged inputs: at the start sets' tilt,
  // at the tuned sets' tilt, at mu itself (the model's best).
  double expected_start = 0, expected_tuned = 0, expected_best = 0;
  double centre_sd_deg = 0;        // rms sd(mu) over the logged inputs
  double tuned_vs_centre_deg = 0;  // mean |tuned tilt - mu| at the logged inputs
  double explore_deg = 0.0, explore_share = 0.0, explore_cost = 0.0;  // the practice plan
};

struct StrikeLearningSummary {
  FuzzyParams start, tuned;
  PracticePlan practice;
  ClassLearning top, back;
  SetFitReport fit;
  std::string BriefReport() const;
  std::string FullReport() const;  // Markdown tables
};

// Learns the verdict models, fits the sets to their centres and proposes the practice plan.
// A class with fewer than options.min_strikes informative strikes keeps its sets (and gets
// no practice offsets). Errors: invalid options or start sets, no class with enough
// strikes, a singular fit, Ceres failing.
Result<StrikeLearningSummary> TuneFromStrikes(const FuzzyParams& start, const std::vector<StrikeOutcome>& strikes,
                                              const RobotParams& robot, const StrikeLearningOptions& options);

// The report: Markdown with the tables and PNG plots (per class: the logged verdicts
// against tilt and the centre as the model sees it, the start and tuned controllers).
Status WriteStrikeLearningReport(const std::string& dir, const StrikeLearningSummary& summary,
                                 const std::vector<StrikeOutcome>& strikes, const std::string& command);

}  // namespace spinstrike

// spinstrike/evaluate.hpp — the runtime Controller over recorded throws: evaluate-dataset
// (every throw of a dataset, its measured points through the controller, against the
// dataset's labels), replay (a whole log frame by frame, as the robot sees it), the
// predictions CSV both write (one writer, one format), and the evaluation report. Offline:
// the dataset's log readers, PLplot reports; no optimiser. Formats: INTERFACES.md,
// docs/predict.md; the decision itself is spinstrike/runtime.hpp's. With the simulator's
// truth (spinstrike/sim.hpp) it compares a simulated dataset and its predictions with the
// exact crossings, using the simulator's own flight model.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/dataset.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/runtime.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/tracks.hpp"

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// evaluate-dataset

// One throw of a dataset: the controller's decision on its measured points and the labels.
struct ThrowEvaluation {
  int throw_id = 0;                        // the dataset's
  SpinClass spin = SpinClass::kTop;        // the dataset's class (all pre-bounce points): groups the errors
  int spin_true = -1;                      // SpinClass index from a spin_true column, -1 if unknown
  double spin_rev_s = 0;                   // from a spin_rev_s column, NaN if unknown
  bool train = false;                      // in the fit's training split
  ThrowDecision decision;                  // first: the plan at point 11; last: the committed command
  // decision's predictions by name: "paper", "physics", "hybrid" (point 11, with the plan's
  // class models), "refined" (the committed command's aim, refinement on only).
  std::map<std::string, Prediction> by_predictor;
  Prediction primary;                      // decision.first.primary
  double x_hit = 0, z_hit = 0, t_hit_ms = 0;
  // The bounce pattern, from the dataset's bounce_y and n_bounces columns (NaN / 0 unknown).
  double first_bounce_y_cm = 0;
  int bounces = 0;  // table bounces before the plane
  // The refinement's trace: time to the labelled contact and errors after each point.
  std::vector<double> trace_ttc_ms, trace_err_z_cm, trace_err_x_cm, trace_err_t_ms;
  double refined_ttc_ms = 0;  // time to the labelled contact of the committed command's last point
};

// Every throw of `dataset` through one controller made from `params` (Controller::Decide on
// its points). `fit`, when given, marks the throws of its training split (when it was fitted
// on this dataset). The controller recomputes the point-11 features from the points; a throw
// whose t11_ms or az_vy11 differs from the dataset's is an Error (the dataset was extracted
// with other settings than params' features and spin options: pass its extract config).
// Errors: invalid params, a throw without points.
Result<std::vector<ThrowEvaluation>> EvaluateDataset(const Dataset& dataset, const ThrowPoints& points,
                                                     const RuntimeParams& params, const RegressorsFile* fit,
                                                     const std::function<void(int, int)>& progress = {});

// The paper's Tables 3-4 (mean |error| and sd, train and test) for reports.
struct PaperTableRow {
  const char* spin;
  const char* phase;
  double z_mae_cm, z_sd_cm, t_mae_ms, t_sd_ms;
};
const std::vector<PaperTableRow>& PaperTables();

// Writes the evaluation report of evaluate-dataset into `dir`.
Status WriteEvaluationReport(const std::string& dir, const std::vector<ThrowEvaluation>& evals,
                             const RegressorsFile& regs, const std::string& dataset_path, bool same_dataset);

// ---------------------------------------------------------------------------------------
// The predictions CSV (INTERFACES.md), written by evaluate-dataset and replay

// One row: a throw's decision, its class, and its labels when a dataset has them.
struct PredictionRow {
  int throw_id = 0;
  std::string spin;            // the dataset's class (evaluate-dataset) or the controller's final one (replay)
  const ThrowDecision* decision = nullptr;
  bool labelled = false;
  double x_hit = 0, z_hit = 0, t_hit_ms = 0;
};

// The columns: throw,spin,spin_pred,x_hp,z_hp,t_h_ms,tilt_deg,err_x_cm,err_z_cm,err_t_ms (the
// plan at point 11; the errors empty without labels), x_hp_<p>,z_hp_<p>,t_h_ms_<p> for
// paper, physics, hybrid and refined (the committed command's aim), then the tilt controller
// and its inputs at the plan and at the commit (plan_spin, tilt_z_cm, tilt_spin_per_s and
// the same with _refined, plus tilt_deg_refined): the exported FLL of plan_spin's controller
// at (tilt_z_cm, tilt_spin_per_s) gives tilt_deg. Then the command: spin_from_physics,
// spin_final, replans, committed, t11_ms, t_contact_ms, spin_az_vy, spin_score, plan_status,
// rail_x_cm, swing_radius_cm, theta2_deg, theta3_deg, theta4_deg, swing_start_ms,
// swing_start_ms_refined.
const std::vector<std::string>& PredictionColumns();
// Written atomically, numbers with 17 significant digits (they round-trip).
Status WritePredictionsCsv(const std::string& path, const std::vector<PredictionRow>& rows);

// ---------------------------------------------------------------------------------------
// replay

struct ReplaySummary {
  long long frames = 0, accepted = 0, not_finite = 0, time_backwards = 0, jumps = 0;
  int throws = 0, planned = 0, committed = 0, lost = 0;
  std::string BriefReport() const;
};

// Runs every sample of `source` through `controller` (Update per sample, Finish at the end);
// one ThrowDecision per ended throw that reached its feature point. Errors: the source's.
Result<ReplaySummary> Replay(SampleSource& source, Controller& controller, std::vector<ThrowDecision>* rows,
                             const std::function<void(long long)>& progress = {});
// A camera detections log (read with the controller's rig, ReadCameraLog) detection by
// detection through Controller::UpdateCamera, Finish at the end; frames counts the grid
// points the controller's causal triangulation made. Errors: a controller without a rig.
Result<ReplaySummary> ReplayCameraLog(const CameraLog& log, Controller& controller, std::vector<ThrowDecision>* rows,
                                      const std::function<void(long long)>& progress = {});

// ---------------------------------------------------------------------------------------
// evaluate-dataset --truth: a simulated dataset against the simulator's truth

// Settings of the truth analysis; Validate() names the violated constraint ("" if valid).
struct TruthOptions {
  double gross_miss_cm = 10.0;     // |z_hp - true z_hit| above this is a gross miss
  double near_end_line_cm = 15.0;  // a true bounce y below this counts as near the end line
  std::string Validate() const;
};

// The measured labels of one true spin class (or "all") against the exact crossing:
// mean and max |error| of x_hit, z_hit (cm) and t11_ms + t_hit_ms - t_hit_abs_ms (ms), and
// the signed mean z error (a calibrated world frame's height offset shows there).
struct LabelTruthRow {
  std::string spin;
  int n = 0;
  double x_mae_cm = 0, x_max_cm = 0, z_mae_cm = 0, z_max_cm = 0, z_mean_cm = 0, t_mae_ms = 0, t_max_ms = 0;
};

// One predictor's errors against the exact crossing (mean |error|, sd of the signed error),
// one true spin class. `predictor`: paper, physics, hybrid, refined (ThrowEvaluation's
// by_predictor) or plan (the controller's point-11 aim, decision.first.primary).
struct PredictorTruthRow {
  std::string spin, predictor;
  ErrorStats z_cm, t_ms, x_cm;
};

// Point-11 z_hp misses of the exact crossing by more than TruthOptions::gross_miss_cm, per
// true class and predictor over every throw, with the true bounce y; `near_end_line`
// counts the class's serves that bounced within near_end_line_cm of the end line (y = 0).
struct GrossMiss {
  int throw_id = 0;
  double z_err_cm = 0, bounce_y_cm = 0;
};
struct GrossMissRow {
  std::string spin, predictor;
  int throws = 0, near_end_line = 0;
  std::vector<GrossMiss> misses;
};

// The floor of a point-11 x predictor, per true class: the TRUE state at point 11
// (truth_frames.csv; the spin is truth.csv's launch spin decayed by the scenario's
// spin_decay_per_s) propagated to the plane with the simulator's model (FlightPath with
// the scenario's ball, table, step and plane), mean |x - x_hit| in cm:
//   exact: everything true (checks the integrator: ~0);
//   no_gyro: w_y set to 0 (spin along the flight unknown);
//   no_heading: only the spin component along the launch's horizontal heading removed
//     (the rest of w_y follows from the heading the flight shows): the floor;
//   no_side: w_y and w_z set to 0 (the lateral Magnus curve unknown as well).
// Per predictor: its mean |x error| and the mean |its error - the no_gyro error| (what
// is left without the unobservable part). heading_shift_*: how far the spin along the
// heading moves points 2..11 (true state at point 1, at the measured points' times), mm.
struct XDecompositionRow {
  std::string spin;
  int n = 0;
  double exact_cm = 0, no_gyro_cm = 0, no_heading_cm = 0, no_side_cm = 0;
  // The ball's own constants unknown: the true state and spin at point 11 propagated with the
  // scenario's constants instead of the throw's (0 without ball_to_ball), mean |error| of
  // (z cm, T_h ms, x cm): all constants, then k_D, k_M, e, mu alone.
  static constexpr int kConstantViews = 5;  // all, k_D, k_M, e, mu
  std::array<Eigen::Vector3d, kConstantViews> population{};
  std::map<std::string, std::pair<double, double>> predictors;  // name -> (mean |error|, minus no_gyro)
  double wy_sd_rad_s = 0;              // population sd of the true launch w_y
  double hybrid_corr = 0;              // corr(hybrid x error, no_gyro x error); NaN without hybrid
  int heading_n = 0;
  double heading_shift_mean_mm = 0, heading_shift_max_mm = 0;
};

// What EvaluateAgainstTruth found; FullReport() is the truth report (Markdown).
struct TruthSummary {
  std::string dataset_path, truth_path, frames_path, scenario_path, command;
  int dataset_throws = 0, truth_throws = 0;
  bool test_split = false;            // predictor and x tables over the fit's test throws (else all)
  int evaluated_throws = 0;           // throws in those tables
  std::vector<int> truth_without_row; // truth throws no dataset row was joined to
  std::vector<LabelTruthRow> labels;  // per true class, then "all"
  std::map<std::pair<std::string, std::string>, int> confusion;  // (true class, dataset class) -> throws
  std::vector<PredictorTruthRow> predictors;
  std::vector<GrossMissRow> gross_misses;
  std::vector<XDecompositionRow> x_decomposition;
  int x_without_state = 0;            // throws without a true pre-bounce state at point 11
  TruthOptions options;
  BallModel ball;                     // the scenario's model the x decomposition used
  SurfaceModel table;
  double step_ms = 0, hitting_plane_y_cm = 0;
  std::string BriefReport() const;    // a few lines for the terminal
  std::string FullReport() const;     // Markdown
};

// Joins every dataset row to the truth throw whose first_frame..last_frame contain the
// row's frame1 (an extra column extract-dataset writes) and compares: the labels, the
// spin classes, `evals` (EvaluateDataset on the same dataset, same order) against the
// exact crossing, gross misses, the x decomposition (needs truth.frames and `points`).
// Errors name the file and the row or column: no frame1 column, a NaN frame1, a frame1 no
// truth throw contains, evals of another dataset, invalid options.
Result<TruthSummary> EvaluateAgainstTruth(const Dataset& dataset, const ThrowPoints& points,
                                          const std::vector<ThrowEvaluation>& evals, const SimTruth& truth,
                                          const Scenario& scenario, const TruthOptions& options = {});

// Writes summary.FullReport() to `path` atomically.
Status WriteTruthReport(const std::string& path, const TruthSummary& summary);

}  // namespace spinstrike

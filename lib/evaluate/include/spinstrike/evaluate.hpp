// spinstrike/evaluate.hpp — the runtime Controller over recorded throws: evaluate-dataset
// (every throw of a dataset, its measured points through the controller, against the
// dataset's labels), replay (a whole log frame by frame, as the robot sees it), the
// predictions CSV both write (one writer, one format), and the evaluation report. Offline:
// the dataset's log readers, PLplot reports; no optimiser. Formats: INTERFACES.md,
// docs/predict.md; the decision itself is spinstrike/runtime.hpp's.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/dataset.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/runtime.hpp"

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

}  // namespace spinstrike

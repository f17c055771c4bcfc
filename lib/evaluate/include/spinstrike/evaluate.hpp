// spinstrike/evaluate.hpp — the runtime controller over recorded throws: evaluate-dataset
// (every throw of a dataset and its measured points, against the dataset's labels), replay
// (a whole log, frame by frame, as the robot would see it), the predictions CSV both write,
// and the evaluation report. Offline: the dataset's log readers, PLplot reports; no
// optimiser. Formats: INTERFACES.md, docs/predict.md.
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

// Per-throw predictions of every predictor (NaN where one does not apply).
struct ThrowEvaluation {
  int throw_id = 0;
  SpinClass spin = SpinClass::kTop;        // the dataset's (the model selector)
  SpinClass spin_pred = SpinClass::kTop;   // = spin (the dataset's classifier)
  SpinClass spin_physics = SpinClass::kTop;  // sign of the fitted kw_x
  int spin_true = -1;                      // SpinClass index from a spin_true column, -1 if unknown
  double spin_rev_s = 0;                   // from a spin_rev_s column, NaN if unknown
  bool train = false;                      // in the fit's training split
  std::map<std::string, Prediction> by_predictor;  // "paper", "physics", "hybrid", "refined"
  Prediction primary;
  double x_hit = 0, z_hit = 0, t_hit_ms = 0;
  // The refinement's trace: time to the true contact and errors after each point.
  std::vector<double> trace_ttc_ms, trace_err_z_cm, trace_err_x_cm, trace_err_t_ms;
  double refined_ttc_ms = 0;  // true time to contact when the refinement committed
};

struct EvaluationOptions {
  bool refine = true;
};
// Errors: throws without points when a physics predictor is needed.
Result<std::vector<ThrowEvaluation>> EvaluateDataset(const Dataset& dataset, const ThrowPoints* points,
                                                     const RegressorsFile& regs, const EvaluationOptions& options);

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
// replay

// One row of the replay: a throw the controller planned, or tracked without a command.
struct ReplayRow {
  int throw_id = 0;
  StrikeCommand first;   // the command at the feature point
  StrikeCommand last;    // the last (committed, or latest when the throw ended first)
};

struct ReplaySummary {
  long long frames = 0, accepted = 0, not_finite = 0, time_backwards = 0, jumps = 0;
  int throws = 0, planned = 0, committed = 0, lost = 0;
  std::string BriefReport() const;
};

// Runs every sample of `source` through `controller` (Update per sample, Finish at the end);
// one ReplayRow per ended throw that reached its feature point. Errors: the source's.
Result<ReplaySummary> Replay(SampleSource& source, Controller& controller, std::vector<ReplayRow>* rows,
                             const std::function<void(long long)>& progress = {});

// Header of the replay's predictions CSV (INTERFACES.md: throw,spin,spin_pred,x_hp,z_hp,
// t_h_ms,tilt_deg, then per predictor x_hp_<p>,z_hp_<p>,t_h_ms_<p> for paper, physics,
// hybrid, refined, then the command: committed, t11_ms, t_contact_ms, spin_az_vy,
// plan_status, rail_x_cm, swing_radius_cm, theta2_deg, theta3_deg, theta4_deg,
// swing_start_ms, and the refined command's tilt_deg_refined, swing_start_ms_refined).
const std::vector<std::string>& ReplayColumns();
Status WriteReplayCsv(const std::string& path, const std::vector<ReplayRow>& rows);

}  // namespace spinstrike

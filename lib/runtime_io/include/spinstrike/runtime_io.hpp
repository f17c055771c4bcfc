// spinstrike/runtime_io.hpp — the offline half of the runtime controller: loading and
// cross-checking a parameter folder, turning stereo detections into controller frames,
// and the replay of a log through the controller (`spinstrike replay`). Offline: OpenCV
// FileStorage (io), calib3d (stereo), the dataset's log readers. Never linked by the robot's
// real-time loop, which only needs spinstrike/runtime.hpp.
#pragma once

#include <string>
#include <vector>

#include "spinstrike/dataset.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/runtime.hpp"
#include "spinstrike/stereo.hpp"

namespace spinstrike {

// A parameter folder, loaded.
struct ParamSet {
  RuntimeParams runtime;
  bool has_stereo = false;
  StereoCalibration stereo;            // stereo.yml as read (has_stereo); runtime.stereo is its
                                       // geometry, runtime.triangulation extract.yml's stereo options
  std::vector<std::string> files;      // the files read
};

// Loads DIR/regressors.yml, DIR/fuzzy.yml, DIR/robot.yml, DIR/stereo.yml (required when
// need_stereo, else read when present) and, when present, DIR/extract.yml (the
// extract-dataset config, format spinstrike-extract: its segmentation, feature and spin
// options, so the controller uses the settings the dataset was extracted with). Every
// problem of every file — missing file, format, version, key, non-finite value, range —
// and every disagreement between them (RuntimeParams::Validate; stereo.yml's image size)
// is listed in one Error, each naming its file and key.
Result<ParamSet> LoadParams(const std::string& dir, bool need_stereo = true);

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

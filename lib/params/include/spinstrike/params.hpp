// spinstrike/params.hpp — every parameter file of spinstrike and the parameter folder, in
// one place: stereo.yml, regressors.yml, physics.yml, fuzzy.yml, robot.yml, strike.yml,
// extract.yml and rig.yml (OpenCV FileStorage YAML with `format` and `version`,
// INTERFACES.md), each with its loader and writer, and LoadParamFolder, which loads a folder
// of them for the runtime controller. The one owner of these formats: nothing else reads or writes them.
//
// Loaders validate completely: a missing file, an unknown format or version, a missing or
// unknown key, a wrong matrix size or a non-finite value — every problem is listed in one
// Error naming the file and the key. Writers write a temporary file and rename it.
//
// Target spinstrike_params: OpenCV core (FileStorage) and calib3d (stereo.yml's derived
// keys), yaml-cpp (foreign YAML in ImportCameraCalibration), the runtime's value types; no
// optimiser. Installed with the runtime, so a robot program can load a folder
// (find_package(spinstrike), spinstrike::params). Offline: load at start-up, never in the
// per-frame loop.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/runtime.hpp"
#include "spinstrike/strike.hpp"

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// stereo.yml (INTERFACES.md): OpenCV stereo calibration plus the left camera's pose in the
// world (table) frame. x_world_cm = R_world * x_left_cm + t_world_cm.

struct StereoCalibration {
  int image_width = 0, image_height = 0;
  cv::Mat K1, D1, K2, D2;  // 3x3 camera matrices, 1xN distortion (N = 4, 5, 8, 12 or 14)
  cv::Mat R, T;            // left camera -> right camera (T in cm), as cv::stereoCalibrate
  cv::Mat E, F;
  cv::Mat R1, R2, P1, P2, Q;  // cv::stereoRectify of the above
  double rms_px = 0.0;
  cv::Mat R_world, t_world_cm;  // world_from_cam_left
  // Standard deviations where known (empty otherwise), same layout as the values.
  cv::Mat K1_sd, D1_sd, K2_sd, D2_sd, rvec_sd_deg, T_sd_cm;
  Provenance provenance;
};

inline constexpr const char* kStereoFormat = "spinstrike-stereo";
inline constexpr int kStereoVersion = 1;

// Fills E, F, R1, R2, P1, P2, Q from K/D/R/T (cv::stereoRectify with alpha = 0).
void CompleteStereoCalibration(StereoCalibration& calib);
Status SaveStereoCalibration(const std::string& path, const StereoCalibration& calib);
// Validates everything (format, version, sizes, finiteness, R orthonormal) and lists all
// problems in one Error. E, F, R1, R2, P1, P2, Q are optional: the missing ones are derived
// (CompleteStereoCalibration), the present ones kept as written. rms_px is required.
Result<StereoCalibration> LoadStereoCalibration(const std::string& path);

// stereo.yml's matrices as the Eigen StereoGeometry of spinstrike/triangulation.hpp, checked
// for shape (the values are checked where they are used, by StereoTriangulator::Create).
// Errors start "stereo calibration: FIELD" (K1, D1, K2, D2, R, T, R_world, t_world_cm).
Result<StereoGeometry> ToStereoGeometry(const StereoCalibration& calib);
// ToStereoGeometry, then StereoTriangulator::Create.
Result<StereoTriangulator> MakeStereoTriangulator(const StereoCalibration& calib, const TriangulationOptions& options);

// ---------------------------------------------------------------------------------------
// regressors.yml (format spinstrike-regressors, version 1) and physics.yml
// (spinstrike-physics, version 1). Keys: docs/predict.md.

inline constexpr const char* kRegressorsFormat = "spinstrike-regressors";
inline constexpr int kRegressorsVersion = 1;
inline constexpr const char* kPhysicsFormat = "spinstrike-physics";
inline constexpr int kPhysicsVersion = 1;

// Error statistics of one model on one set: mean |error| and the sd of the signed error
// (the paper's Tables 3-4 are consistent with this: sd ~ 1.25 x mean |error|), count.
struct ErrorStats {
  int n = 0;
  double mae = 0, sd = 0;
};
ErrorStats AbsErrorStats(const std::vector<double>& errors);  // NaN errors are skipped

// What a fitted model's file entry records besides the model.
struct ModelScores {
  ErrorStats train, test;
  double cv_mae = 0, cv_sd = 0;  // k-fold MAE over folds of the training set
  int folds = 0;
};

// What fitting one half's bounce correction found (fit-regressors): measured bounces of the
// training and test throws, and the error of the outgoing velocity |v_after| (cm/s) with
// Nakashima alone and with the correction (train: leave-one-out).
struct BounceScores {
  int train_n = 0, test_n = 0;
  double train_nakashima_cm_s = 0, train_learned_cm_s = 0;  // rms, leave-one-out for learned
  double test_nakashima_cm_s = 0, test_learned_cm_s = 0;    // rms (NaN without test bounces)
  double contact_gap_cm = 0;  // median height of the post-bounce fit's ball bottom at contact
};

// A regressors.yml: the runtime parameters plus what made them.
struct RegressorsFile {
  Regressors regs;
  Provenance provenance;
  std::string dataset, dataset_hash;  // the fit's dataset and its fnv1a-64 hash
  std::string physics_source;         // where the physics constants came from
  std::string estimator_source;       // where estimator.position_sd_cm came from (the fit run's; not stored)
  std::string bounce_source;          // how regs.learned_bounce was made
  std::string spin_prior_source;      // how regs.spin_prior was made
  std::array<double, 3> spin_prior_r2{{0, 0, 0}};  // per axis of kw, on the training throws
  std::array<BounceScores, kTableHalfCount> bounce_scores;
  double test_fraction = 0;
  std::uint64_t seed = 0;
  int folds = 0;
  bool robust = false;
  std::map<std::string, int> counts;  // e.g. "top.train"
  std::map<std::string, std::vector<int>> split;  // "top.train" -> throw ids
  std::map<std::string, ModelScores> scores;      // "top.paper.z_hp" -> scores
};

// Loads and validates everything (format, version, every model's features and coefficient
// counts, physics ranges); all problems are listed, naming the file and key.
Result<RegressorsFile> LoadRegressors(const std::string& path);
Status SaveRegressors(const std::string& path, const RegressorsFile& file);

// physics.yml: the constants fit-physics estimated, with their standard errors.
struct PhysicsFile {
  PhysicsParams physics;
  double k_drag_sd = 0, k_magnus_sd = 0, restitution_sd = 0, friction_sd = 0;
  int flights = 0, points = 0;
  double rms_cm = 0;
  Provenance provenance;
};
Result<PhysicsFile> LoadPhysics(const std::string& path);
Status SavePhysics(const std::string& path, const PhysicsFile& file);

// ---------------------------------------------------------------------------------------
// fuzzy.yml (format spinstrike-fuzzy, version 1; docs/fuzzy.md) and robot.yml
// (spinstrike-robot, version 1; docs/kinematics.md).

inline constexpr const char* kFuzzyFormat = "spinstrike-fuzzy";
inline constexpr int kFuzzyVersion = 1;
Result<FuzzyParams> LoadFuzzyParams(const std::string& path);
// Writes atomically with provenance (command line, input files and their hashes).
Status SaveFuzzyParams(const std::string& path, const FuzzyParams& params, const std::string& command,
                       const std::vector<std::string>& input_paths);

// practice.yml (format spinstrike-practice, version 1; docs/strike-learning.md): the tilt
// offsets of the next practice round that tune-fuzzy --strikes proposes. The k-th strike a
// class's controller plans in the round adds that class's offsets[k mod size] to its fuzzy
// tilt (Controller::SetPracticeTiltOffsets); an empty or absent list is play (offset 0).
inline constexpr const char* kPracticeFormat = "spinstrike-practice";
inline constexpr int kPracticeVersion = 1;
struct PracticePlan {
  std::vector<double> top_offsets_deg, back_offsets_deg;
  // The offset of the k-th strike (0-based) of a class; 0 for an empty list or kNone.
  double Offset(SpinClass spin, int k) const noexcept;
  // Every violated constraint (finite offsets within +-45 deg, at most 1000 per class).
  Violations Validate() const;
};
Result<PracticePlan> LoadPracticePlan(const std::string& path);
Status SavePracticePlan(const std::string& path, const PracticePlan& plan, const std::string& description,
                        const std::string& command, const std::vector<std::string>& input_paths);

inline constexpr const char* kRobotFormat = "spinstrike-robot";
inline constexpr int kRobotVersion = 1;
Result<RobotParams> LoadRobotParams(const std::string& path);

// ---------------------------------------------------------------------------------------
// strike.yml (format spinstrike-strike, version 1; docs/strike.md): racket (radius,
// restitution, friction), contact scan step, ideal-tilt target, and the truth+error
// predictor's error sizes. Ball and table come from the scenario (simulate) or the
// defaults (tune-fuzzy without --scenario).

inline constexpr const char* kStrikeFormat = "spinstrike-strike";
inline constexpr int kStrikeVersion = 1;
struct StrikeParams {
  StrikeModel model;
  IdealTiltOptions ideal;
  PredictionErrors errors;
};
Result<StrikeParams> LoadStrikeParams(const std::string& path);

// ---------------------------------------------------------------------------------------
// extract.yml (configs/extract-dataset.yml, format spinstrike-extract, version 1;
// docs/dataset.md): the settings a dataset was extracted with, which the runtime controller
// must share (segmentation, point-11 features, spin classifier, stereo gate).

struct LabelOptions {
  double y_hp_cm = table::kDefaultHittingPlaneYCm;
  int points_each_side = 3;         // post-bounce points each side of the plane in the fit
};

struct ExtractionOptions {
  SegmentOptions segmentation;      // spinstrike/features.hpp's rules (the runtime controller's too)
  FeatureOptions features;          // .model is shared with spin (k_D, g)
  SpinOptions spin;
  TriangulationOptions stereo;
  RigTriangulationOptions rig_points;  // --camera-method causal (and the runtime's UpdateCamera)
  LabelOptions labels;
  int plot_throws = 3;              // throws per spin class kept for the report's Fig. 2 plot
  // Every violated constraint ("key: what"); empty when valid.
  Violations Validate() const;
};

inline constexpr const char* kExtractFormat = "spinstrike-extract";
inline constexpr int kExtractVersion = 1;

// Reads a config over `defaults`; absent keys keep their defaults; unknown keys, wrong
// types and out-of-range values are errors naming the file and key (all listed).
Result<ExtractionOptions> LoadExtractionOptions(const std::string& path, ExtractionOptions defaults = {});
// The controller's share of the extraction settings: features, the spin classifier (with
// the features' drag model, as ExtractDataset uses it), segmentation, stereo gate, the
// camera detections' causal triangulation.
void UseExtractionOptions(const ExtractionOptions& extract, RuntimeParams* params);

// ---------------------------------------------------------------------------------------
// rig.yml (format spinstrike-rig, version 1; INTERFACES.md, docs/rig.md): N >= 2 cameras,
// each `name, image_width, image_height, K, D, R_cam_from_world, t_cam_from_world_cm` and
// optionally `time_offset_ms` (added to that camera's timestamps), under `cameras`.

inline constexpr const char* kRigFormat = "spinstrike-rig";
inline constexpr int kRigVersion = 1;

struct RigFile {
  RigGeometry rig;
  // What made it (import-rig: the sources; a refinement: what changed), free text.
  std::vector<std::string> notes;
  Provenance provenance;
};

// Reads a rig.yml, or a stereo.yml as the two-camera rig "left", "right" (its world frame
// from R_world, t_world_cm). Validates everything (ValidateRig, every key); all problems
// listed in one Error naming the file and the key ("rig.yml: cameras[2].K: ...").
Result<RigFile> LoadRig(const std::string& path);
// Refuses a rig that ValidateRig rejects (the Error names `path`; nothing is written).
Status SaveRig(const std::string& path, const RigFile& file);

// Re-poses every camera of a rig from the source frame into the table frame:
// X_table = world_from_source * x_source (cm): cam_from_world = cam_from_source * source_from_world.
void TransformRig(RigGeometry& rig, const Eigen::Isometry3d& world_from_source);

// ---------------------------------------------------------------------------------------
// The parameter folder (`--params DIR`, INTERFACES.md)

// The files a folder may hold, by these names; the one list (ParamFolderFiles()).
enum class ParamFileKind { kStereo, kRegressors, kFuzzy, kRobot, kExtract, kStrike, kRig, kPractice };
struct ParamFileInfo {
  ParamFileKind kind;
  const char* name;  // "stereo.yml", ...
  const char* what;  // one line for messages and --help
};
const std::vector<ParamFileInfo>& ParamFolderFiles();
const char* FileName(ParamFileKind kind) noexcept;

// A parameter folder, loaded. `runtime` holds what the controller needs: the regressors,
// fuzzy sets and robot, the extraction settings (extract.yml, else the defaults the
// dataset tools use) and stereo.yml's geometry when it was read.
struct ParamFolder {
  std::string dir;
  std::set<ParamFileKind> present;     // the files read
  RuntimeParams runtime;
  std::optional<StereoCalibration> stereo;      // stereo.yml as read
  std::optional<RegressorsFile> regressors;     // regressors.yml as read (provenance, split)
  StrikeParams strike;                 // strike.yml, else the defaults (= configs/strike.yml)
  std::optional<PracticePlan> practice;  // practice.yml when present (applied only when asked)
  std::vector<std::string> files;      // the paths read, for provenance
  bool Has(ParamFileKind kind) const { return present.count(kind) != 0; }
};

// Loads DIR: the files in `required` must be there, the other known files are read when
// present, and any other *.yml / *.yaml file is an error naming it (a typo such as
// fuzy.yml must not be ignored). Every problem of every file — missing file, format,
// version, key, non-finite value, range — and every disagreement between them
// (RuntimeParams::Validate when regressors.yml is there: one hitting plane, one feature
// point, tilt universes inside the robot's limits; stereo.yml's image size; extract.yml's
// hitting plane) is listed in one Error, each naming its file and key.
Result<ParamFolder> LoadParamFolder(const std::string& dir, const std::set<ParamFileKind>& required);

}  // namespace spinstrike

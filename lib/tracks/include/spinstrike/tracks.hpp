// spinstrike/tracks.hpp — ball trajectories from N >= 2 free-running cameras (a camera
// detections log and a rig, INTERFACES.md): the log read with its data-level anomalies
// counted, not fatal; throws found from seed points; each throw's trajectory fitted to the
// pixels of every camera directly — a continuous-time fit of the flight model (drag +
// Magnus, bounces as events) with a robust loss — together with each camera's clock
// offset and, when asked, its extrinsics (a bundle adjustment with the flights as the
// target). Leave-one-camera-out checks the result on real data. Offline (Ceres). Method,
// decisions and figures: docs/rig.md.
//
// Frames and units: the rig's world (table) frame in cm, times in ms on the rig's common
// clock (a camera's timestamp plus its time_offset_ms). Inside the fit SI units.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/physics.hpp"
#include "spinstrike/triangulation.hpp"

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// The camera detections log: camera,t_ms,u,v[,r] (INTERFACES.md, logs 4)

struct CameraLogOptions {
  // A detection at most this far outside its image is dropped and counted
  // ("outside_image"); beyond, counted as "far_outside_image".
  double outside_margin_px = 3.0;
  // More than this share of one camera's detections outside its image means the wrong
  // calibration: an Error.
  double max_outside_fraction = 0.5;
  Violations Validate() const;
};

struct CameraDetection {
  int camera = 0;     // index into the rig
  double t_ms = 0;    // the camera's own timestamp (no offset applied)
  double u = 0, v = 0;  // raw (distorted) pixel of the ball's centre
  double r_px = 0;    // radius where the log has it, else NaN
};

struct CameraLog {
  std::string file;
  std::vector<CameraDetection> detections;  // time order
  std::vector<long long> per_camera;        // kept detections per rig camera
  long long rows = 0;                       // data rows read
  // Rows dropped or reordered, by kind: non_finite, duplicate, outside_image,
  // far_outside_image, unknown_camera (a name not in the rig), out_of_order (kept,
  // re-sorted). Nothing else is changed.
  std::map<std::string, long long> anomalies;
  std::string BriefReport() const;  // "file: N rows, K kept; 2 outside_image, ..."
};

// Errors name the file and line: no such file, a missing column, a field that is not a
// number, no row of any rig camera, most of one camera's pixels outside its image.
Result<CameraLog> ReadCameraLog(const std::string& path, const RigGeometry& rig, const CameraLogOptions& options = {});

// ---------------------------------------------------------------------------------------
// Trajectory fit

struct TrackOptions {
  BallModel ball;                 // k_D start and prior mean, radius, gravity
  double k_drag_prior_sd = 0.05;  // per m: prior on each throw's own k_D
  double pixel_sd_px = 1.0;       // detector noise per axis
  double robust_scale_px = 3.0;   // Cauchy scale of the pixel residuals
  double outlier_px = 8.0;        // after the fit: farther detections are not the ball
  double contact_sd_cm = 1.0;     // prior: the ball's bottom touches z = 0 at a bounce
  // ... while the extrinsics are refined: the table plane is what holds the frame's height
  // and tilt (the cameras' gauge holds only their mean placement).
  double refine_contact_sd_cm = 0.2;
  // Seeds: pairs of detections from two cameras within this time (ms) of each other after
  // interpolation, and within this epipolar distance (px; loose, the clocks are unknown).
  double seed_max_gap_ms = 12.0;
  double seed_epipolar_px = 25.0;
  // A throw: seed points closer in time than max_gap_ms, lasting at least min_duration_ms,
  // travelling at least min_travel_cm toward -Y.
  double max_gap_ms = 150.0;
  double min_duration_ms = 150.0;
  double min_travel_cm = 60.0;
  // A throw ends where the ball leaves the table's space: past end_y_cm (beyond the
  // robot's end line) or below min_z_cm (off the table, falling to the floor).
  double end_y_cm = -100.0;
  double min_z_cm = -5.0;
  // Detections up to this long before the first and after the last seed point (where one
  // camera alone sees the ball) belong to the throw (up to halfway to the next one).
  double extend_ms = 150.0;
  double step_ms = 2.0;           // integration step of the flight model
  bool estimate_offsets = true;   // each camera's clock offset (the first used camera fixed)
  bool refine_extrinsics = false;  // bundle adjustment of the cameras' poses
  double pose_prior_deg = 0.2, pose_prior_cm = 0.5;  // keep the input's world frame
  // With refine_extrinsics, also each camera's focal length, principal point, k1 and k2
  // (priors: relative focal change, px, coefficient change). Off by default: on the bundled
  // rig it lowers the left-out error by 0.1-0.2 px but moves the lenses far beyond their
  // priors (docs/rig.md).
  bool refine_intrinsics = false;
  double lens_prior_focal = 0.005, lens_prior_px = 5.0, lens_prior_k = 0.05;
  std::vector<int> cameras;       // the rig cameras to use (empty: all)
  int irls_rounds = 3;            // reweighting rounds per stage
  Violations Validate() const;
};

// One throw's fitted trajectory. Invariant: grid holds the flight model's states at the
// integration steps of each arc (arcs end at bounces), so Position() is exact to the
// interpolation (cubic Hermite on 2 ms steps: < 1e-6 cm).
struct FittedTrack {
  struct Node {
    double t_ms;
    Eigen::Vector3d p_cm, v_cm_s;
  };
  std::vector<std::vector<Node>> arcs;  // one per flight segment between bounces
  std::vector<double> bounce_t_ms;      // arcs.size() - 1 bounces
  std::vector<Eigen::Vector3d> spin_rad_s;  // per arc
  double k_drag_per_m = 0;
  double t_first_ms = 0, t_last_ms = 0;   // first and last inlier detection
  std::vector<int> inliers, outliers;     // per rig camera
  std::vector<double> median_residual_px; // per rig camera, inliers (NaN when none)
  std::vector<double> inlier_t_ms;        // the inlier detections' times on the fitted clock, sorted
  std::vector<std::vector<double>> camera_t_ms;  // the same per rig camera
  bool Covers(double t_ms) const { return t_ms >= arcs.front().front().t_ms && t_ms <= arcs.back().back().t_ms; }
  // Position at a time on the rig clock inside the fitted span (NaN outside).
  Eigen::Vector3d Position(double t_ms) const;
};

struct TrackSummary {
  long long seed_points = 0;
  int segments = 0;                        // seed segments looked at
  std::map<std::string, int> dropped;      // segments not fitted, by reason
  std::vector<double> time_offset_ms;      // per rig camera, the estimate (input + change)
  RigGeometry rig;                         // the rig as fitted (offsets, refined poses)
  std::vector<double> pose_change_deg, pose_change_cm;  // per camera (refine_extrinsics)
  // per camera (refine_intrinsics): focal change (relative), principal point change u, v
  // (px), k1, k2 change
  std::vector<std::array<double, 5>> lens_change;
  std::vector<double> median_residual_px;  // per rig camera, over all throws' inliers
  std::vector<long long> inliers, outliers;  // per rig camera
  int ceres_iterations = 0;
  double seconds = 0;
  std::string BriefReport() const;
};

struct TrackFit {
  std::vector<FittedTrack> tracks;  // in time order
  TrackSummary summary;
};

// Fits every throw of a log. Errors: invalid options or rig, fewer than two usable cameras.
// A log without any throw is not an error (an empty result, its reasons in summary.dropped).
Result<TrackFit> FitTracks(const CameraLog& log, const RigGeometry& rig, const TrackOptions& options);

// The positions log of fitted tracks: each track sampled at the times of its inlier
// detections (all cameras, on the rig clock), one sample per distinct time.
struct TrackSample {
  double t_ms;
  Eigen::Vector3d p_cm;
};
std::vector<TrackSample> SampleTracks(const TrackFit& fit);

// Leave one camera out: the tracks fitted without camera `left_out`, sampled at its
// detection times with its clock offset estimated (1-D, robust) and projected through its
// calibration; per detection the pixel distance to the nearest candidate of its frame.
// The left-out camera's frames are compared where the track is triangulated: each fitting
// camera has an inlier detection at most kLeaveOneOutBracketMs before and after the frame.
// Where fewer cameras see the ball (a track's ends, a camera's dropped frames) the track is
// the flight model's extrapolation along the one camera's ray; those frames count in the
// span figures only.
inline constexpr double kLeaveOneOutBracketMs = 15.0;
struct LeaveOneOutResult {
  int camera = 0;
  double offset_ms = 0;       // estimated offset of the left-out camera
  double median_px = 0, p90_px = 0;  // triangulated frames
  double span_median_px = 0, span_p90_px = 0;  // every frame inside a track's span
  long long detections = 0;   // compared where triangulated
  long long span_detections = 0;
  int tracks = 0;
  std::vector<double> errors_px, span_errors_px;  // per compared frame
};
Result<LeaveOneOutResult> LeaveOneCameraOut(const CameraLog& log, const RigGeometry& rig, const TrackOptions& options,
                                            int left_out);

// ---------------------------------------------------------------------------------------
// The runtime's causal triangulation over a whole log (extract-dataset --camera-method
// causal): every detection through one RigTriangulator in log order, as
// Controller::UpdateCamera takes them, so extraction and replay see the same points.

struct CausalTriangulation {
  std::vector<RigPoint> points;              // every grid point the ball was seen around (ok or a miss)
  std::map<std::string, long long> ignored;  // detections the triangulator ignored, by RigAddStatus
  long long detections = 0, ok = 0, missed = 0;
  std::map<std::string, long long> anomalies;  // the logs' (ReadCameraLog), over all logs
  // TriangulateCameraLogsCausally: each log's file and its first and last detection on the
  // points' clock.
  struct LogSpan {
    std::string file;
    double start_ms = 0, end_ms = 0;
  };
  std::vector<LogSpan> logs;
  std::string BriefReport() const;  // "N detections -> K points (M missed); ..."
};
// `cameras`: the rig cameras to use (empty: all); the others' detections are skipped.
// Errors: the triangulator's (rig, options), fewer than two cameras.
Result<CausalTriangulation> TriangulateCausally(const CameraLog& log, const RigGeometry& rig,
                                                const RigTriangulationOptions& options,
                                                const std::vector<int>& cameras = {});
// Several recordings: each read (ReadCameraLog), one after another on one clock
// (ConcatenateLogs, 2 s apart: the grid restarts in each), triangulated. progress(done, total)
// after each log read.
Result<CausalTriangulation> TriangulateCameraLogsCausally(const std::vector<std::string>& paths,
                                                          const RigGeometry& rig, const std::vector<int>& cameras,
                                                          const RigTriangulationOptions& options,
                                                          const std::function<void(int, int)>& progress = {});

// ---------------------------------------------------------------------------------------
// Several recordings of one rig (extract-dataset --camera-detections ... --rig)

// The logs one after another on one clock: the first log's own, each later log's times
// shifted so it starts gap_ms after the previous one's last detection (shifts[i] added to
// log i's times).
CameraLog ConcatenateLogs(const std::vector<const CameraLog*>& logs, double gap_ms, std::vector<double>* shifts);

struct RigTrackingOptions {
  TrackOptions track;
  CameraLogOptions log;
  // Each log's clock offsets estimated from its own flights (else the rig's are used).
  bool estimate_offsets = true;
  // First refine the rig's extrinsics and offsets on up to refine_logs of the logs (spread
  // over the list), jointly; the logs are then fitted with the refined rig.
  bool refine_rig = false;
  int refine_logs = 6;
  bool leave_one_camera_out = false;  // also check each log leaving each camera out
  double gap_ms = 2000.0;             // between logs in the samples' clock
  Violations Validate() const;
};

struct LogTracks {
  std::string file;
  long long rows = 0, detections = 0;
  std::map<std::string, long long> anomalies;
  TrackSummary summary;
  int tracks = 0;
  double shift_ms = 0;  // added to this log's times in `samples`
  double start_ms = 0, end_ms = 0;  // its first and last detection in `samples`' clock
  std::vector<LeaveOneOutResult> leave_one_out;  // per rig camera used (when asked)
};

struct RigTracking {
  RigGeometry input_rig, rig;  // as read; as used for the logs' fits (refined poses; offsets:
                               // the median of the logs' estimates)
  std::vector<int> cameras;    // rig cameras used
  std::vector<LogTracks> logs;
  std::vector<TrackSample> samples;  // every log's tracks on one clock
  std::map<std::string, long long> anomalies;  // over all logs
  // The refinement (refine_rig): logs used, per camera pose change and offset, seconds.
  std::vector<std::string> refine_files;
  TrackSummary refinement;
  // Pooled over logs, per rig camera: inlier residual median, leave-one-out median / p90
  // (triangulated frames; LeaveOneOutResult) and the whole span's median.
  std::vector<double> median_residual_px, loo_median_px, loo_p90_px, loo_span_median_px;
  std::vector<long long> loo_detections, loo_span_detections;
  int tracks = 0;
  double seconds = 0;
  std::string FullReport() const;  // a few lines for the terminal
};

// Reads and fits every log (errors name the file: ReadCameraLog's, FitTracks's).
// progress(done, total) after each log.
Result<RigTracking> TrackCameraLogs(const std::vector<std::string>& paths, const RigGeometry& rig,
                                    const RigTrackingOptions& options,
                                    const std::function<void(int, int)>& progress = {});
// DIR/tracks.md: anomalies, the rig as fitted against the input, per-log and per-camera
// residuals and offsets, the leave-one-camera-out table.
Status WriteTracksReport(const std::string& dir, const RigTracking& tracking);

}  // namespace spinstrike

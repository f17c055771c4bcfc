// spinstrike/calib.hpp — stereo calibration from chessboard image pairs: parallel,
// time-bounded chessboard detection with a sub-pixel window sized from the corner spacing,
// per-camera OpenCV initialisation, one joint Ceres refinement (both cameras' intrinsics
// and distortion, the stereo extrinsics, every board pose; sparse Schur), outlier views,
// swapped/flipped pair checks, covariance and cross-validation uncertainty, the world
// (table) frame from a board on the table, and the calibration report.
// Offline only (OpenCV + Ceres). Conventions: docs/calibration.md.
//
// Frames: board points are (col * square, row * square, 0) in cm; `cam_left_from_board`
// maps them into the left camera; R, T map left-camera coordinates into the right camera's
// (x_right = R x_left + T, as cv::stereoCalibrate). Pixels follow OpenCV (centre of the
// top-left pixel is (0, 0)).
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"

namespace spinstrike::calib {

// ---------------------------------------------------------------------------------------
// Settings and their names on the command line

enum class Detector { kClassic, kSectorBased };          // "classic", "sb"
enum class DistortionModel { kFive, kRational };         // "5" (k1 k2 p1 p2 k3), "rational" (8)
enum class RobustLoss { kNone, kHuber, kCauchy };         // "none", "huber", "cauchy"
const char* ToString(Detector d);
const char* ToString(DistortionModel m);
const char* ToString(RobustLoss l);
Result<Detector> DetectorFromString(const std::string& s);
Result<DistortionModel> DistortionModelFromString(const std::string& s);
Result<RobustLoss> RobustLossFromString(const std::string& s);
int DistortionCount(DistortionModel m);  // 5 or 8

// A chessboard: `cols` x `rows` inner corners (as cv::findChessboardCorners counts them),
// squares of `square_cm`.
struct Board {
  int cols = 9, rows = 6;
  double square_cm = 1.0;
  Violations Validate() const;  // every violated constraint ("key: what"); empty when valid
  // Corner k = row * cols + col at (col * square_cm, row * square_cm, 0).
  std::vector<cv::Point3f> ObjectPoints() const;
};

// ---------------------------------------------------------------------------------------
// Inputs

struct ImagePair {
  std::string left, right;
};

// Files matching the globs (POSIX glob, sorted; a folder means every .png/.jpg/.jpeg/.bmp/
// .tif in it), paired by order. Errors name the glob: no match, different counts.
Result<std::vector<ImagePair>> PairsFromGlobs(const std::string& left_glob, const std::string& right_glob);
// OpenCV's image-list XML/YAML (`imagelist`: left, right, left, right, ...; paths relative
// to the list's folder, as OpenCV's stereo_calib sample reads it). Errors name the list
// and the entry: missing file, unreadable list, odd count, missing `imagelist`.
Result<std::vector<ImagePair>> PairsFromList(const std::string& list_path);

// Reads an 8-bit grayscale image. Errors name the file: missing, undecodable, or
// truncated (a JPEG without its end-of-image marker, a PNG without IEND — decoders return
// partial images for those, which must never be used).
Result<cv::Mat> ReadGrayImage(const std::string& path);

// ---------------------------------------------------------------------------------------
// Detection

struct DetectionOptions {
  Detector detector = Detector::kClassic;
  // Sub-pixel half-window of each corner = clamp(round(window_factor * its spacing), min, max),
  // its spacing being the shortest distance to a grid neighbour.
  double window_factor = 0.3;
  int min_half_window = 2, max_half_window = 15;
  // Images larger than this (long side, px) are searched at reduced size first; the
  // corners are then refined at full resolution. Together with CALIB_CB_FAST_CHECK this
  // bounds the time per image (a frame without a board returns in a few ms).
  int max_search_side_px = 1280;
  int threads = 0;  // 0: hardware concurrency
  Violations Validate() const;  // every violated constraint ("key: what"); empty when valid
};

// One image's board: corners in the detector's order (row-major, first corner the
// detector's choice), or not found.
struct BoardDetection {
  bool found = false;
  std::vector<cv::Point2f> corners;
  double spacing_px = 0.0;  // median distance between neighbouring corners
  int half_window = 0;      // median cornerSubPix half-window used (px)
  double time_ms = 0.0;
};

struct PairDetection {
  ImagePair files;
  BoardDetection left, right;
};

struct DetectionSet {
  cv::Size image_size;
  std::vector<PairDetection> pairs;
  int pairs_found() const;  // both boards found
};

// Detects the board in every image, in parallel. Errors: unreadable/truncated image (named),
// image size different from the first image's (both files named). `progress(done, total)`
// is called from the calling thread.
Result<DetectionSet> DetectBoards(const std::vector<ImagePair>& pairs, const Board& board,
                                  const DetectionOptions& options,
                                  const std::function<void(int, int)>& progress = {});
// One image (used by DetectBoards and for the world-frame pair).
BoardDetection DetectBoard(const cv::Mat& gray, const Board& board, const DetectionOptions& options);

// ---------------------------------------------------------------------------------------
// Calibration

// One usable view: both images' corners of the same board pose, in the same order.
struct StereoView {
  std::string name;  // e.g. "left01.jpg|right01.jpg"
  std::vector<cv::Point2f> left, right;
};

struct CalibrationOptions {
  DistortionModel model = DistortionModel::kFive;
  RobustLoss loss = RobustLoss::kNone;
  double robust_scale_px = 1.0;
  // A view is an outlier when its RMS exceeds median + outlier_k * 1.4826 * MAD of the
  // per-view RMS values and also 1.5 x the median (docs/calibration.md).
  double outlier_k = 5.0;
  bool keep_outliers = false;
  int min_views = 4;  // usable pairs needed (after dropping outliers)
  // Cross-validation: leave-one-out up to this many views, odd/even halves beyond.
  int max_leave_one_out = 40;
  bool cross_validate = true;
  bool covariance = true;
  int max_iterations = 200;
  int threads = 0;  // refits run in parallel (each solve single-threaded, deterministic); 0: all cores
  Violations Validate() const;  // every violated constraint ("key: what"); empty when valid
};

// Residual statistics of one view after the final fit (OpenCV's RMS convention).
struct ViewReport {
  std::string name;
  double rms_left_px = 0.0, rms_right_px = 0.0, rms_px = 0.0;
  bool outlier = false;   // above the threshold
  bool dropped = false;   // removed before the final fit
  std::string note;       // e.g. "swapped left/right: fixed", "right corners reversed: fixed"
};

// Cross-validation spread of a parameter: refits without some views.
struct Spread {
  double range = 0.0;  // max - min over the refits
  double sd = 0.0;     // jackknife standard deviation (LOO) or half the halves' difference
};

struct CalibrationSummary {
  StereoCalibration calibration;  // K D R T E F R1 R2 P1 P2 Q rms_px, sd's; R_world = I
  std::vector<ViewReport> views;  // every input view, in input order
  int views_used = 0;
  double rms_left_px = 0.0, rms_right_px = 0.0;  // per-camera RMS of the final fit
  double mono_rms_left_px = 0.0, mono_rms_right_px = 0.0;  // cv::calibrateCamera of each camera
  double outlier_threshold_px = 0.0;
  double rectified_row_error_px = 0.0;  // mean |v_left - v_right| of rectified corners
  double baseline_cm = 0.0;             // |T|
  double baseline_sd_cm = 0.0;
  std::string cross_validation;         // "leave-one-out (13 refits)" or "odd/even halves"
  Spread fx_left, fy_left, fx_right, fy_right, baseline, rotation_deg;
  std::vector<std::string> warnings;    // deceptive RMS, fixed pairs, ...
  // Residuals of the final fit (dx, dy per corner) for the plots.
  std::vector<cv::Point2d> residuals_left, residuals_right;
  int iterations = 0;
  double solve_ms = 0.0;
  std::string linear_solver;
  std::string BriefReport() const;
  std::string FullReport() const;
};

// Calibrates the rig from views of `board`. Checks and fixes single swapped pairs and
// reversed corner orders (named in the views' notes); Errors: too few views, an
// all-swapped rig (the right camera's centre on the left of the left camera), a failed
// fit.
Result<CalibrationSummary> CalibrateStereo(const std::vector<StereoView>& views, const Board& board,
                                           cv::Size image_size, const CalibrationOptions& options);

// Views from detections: pairs where the board was found in both images.
std::vector<StereoView> UsableViews(const DetectionSet& set);

// ---------------------------------------------------------------------------------------
// World frame

// A board lying flat on the table, face up. After normalising the detected corner order
// (board z axis toward the camera = world +Z; board +x axis, along the `cols` corners,
// the one pointing rightward (+u) in the left image), its origin corner is at
// (origin_x_cm, origin_y_cm, 0) in the world and its +x axis at yaw_deg from world +X
// (counter-clockwise seen from above). docs/calibration.md.
struct WorldBoard {
  double origin_x_cm = 0.0, origin_y_cm = 0.0, yaw_deg = 0.0;
};

// Sets calib.R_world, calib.t_world_cm (world_from_cam_left) from the board's corners in
// both images (fit with the calibration fixed). Errors: too few corners, pose behind the
// camera. `residual_rms_px` receives the fit's RMS.
Status SetWorldFrame(StereoCalibration& calib, const Board& board, std::vector<cv::Point2f> left,
                     std::vector<cv::Point2f> right, const WorldBoard& placement, double* residual_rms_px = nullptr);

// ---------------------------------------------------------------------------------------
// Helpers shared with tests and benchmarks

// Projects points with OpenCV's model (same as cv::projectPoints) through the templated
// function used inside the Ceres cost. `distortion` has 0, 4, 5 or 8 values.
cv::Point2d ProjectPoint(const cv::Matx33d& K, const std::vector<double>& distortion, const cv::Point3d& p_cam);

// RMS over both cameras in OpenCV's stereoCalibrate convention:
// sqrt(sum over all corners of both images of (dx^2 + dy^2) / number of corners).
double StereoRms(const StereoCalibration& calib, const Board& board, const std::vector<StereoView>& views,
                 const std::vector<cv::Vec3d>& rvecs_left, const std::vector<cv::Vec3d>& tvecs_left);

// Writes the calibration report into `dir`: calibration.md and PNG plots.
struct ReportInputs {
  const CalibrationSummary* summary = nullptr;
  const DetectionSet* detections = nullptr;  // may be null
  std::string world_note;                    // how R_world was set
  std::vector<std::string> settings;         // lines for the "Settings" section
};
Status WriteCalibrationReport(const std::string& dir, const ReportInputs& inputs);

}  // namespace spinstrike::calib

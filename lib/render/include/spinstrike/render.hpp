// spinstrike/render.hpp — synthetic camera images of the simulated rig: the orange ball in
// flight over a textured table scene (motion blur over the exposure, anti-aliased edges,
// sensor noise) and chessboard stereo pairs with their true calibration and corners.
//
// Every pixel is ray cast through the camera's true distorted model (PinholeCamera of
// spinstrike/sim.hpp): the undistorted ray of each pixel centre is solved once per camera
// (Newton on PinholeCamera::ProjectCamera, so an image point and Project() agree to 1e-6 px)
// and sub-pixel rays are bilinear in that table. Pixel convention: OpenCV's (pixel (u, v)
// covers [u-0.5, u+0.5] x [v-0.5, v+0.5]). Images are 8-bit BGR.
// Deterministic: the same camera, options and seeds give the same bytes (the noise is our
// own xorshift generator seeded per frame, camera and row, mapped through a table of normal
// quantiles). Offline code (OpenCV); not real-time.
// Conventions, scene and measured accuracy: docs/render.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// Options

// How ball frames are rendered. Validate() names the violated constraint by its
// `spinstrike simulate` flag.
struct RenderOptions {
  double noise_sd = 2.0;          // Gaussian sensor noise per channel, 8-bit grey levels (--render-noise)
  int ball_supersample = 4;       // ball bounding box: n x n samples per pixel (--render-supersample)
  int motion_samples = 8;         // ball positions averaged over the exposure (--render-motion-samples)
  int background_supersample = 2; // static scene: n x n samples per pixel
  double exposure_ms = 4.0;       // from the scenario's cameras.exposure_ms
  double frame_period_ms = 1000.0 / 60.0;  // the exposure must fit in it
  // Light direction of the ball's Lambert shading (world, toward the light), and its
  // ambient share; the table scene is unlit texture.
  Eigen::Vector3d light_dir_world = Eigen::Vector3d(0.0, -0.6, 1.0);
  double ambient = 0.5;
  cv::Vec3d ball_bgr = cv::Vec3d(20, 115, 250);  // fully lit ball colour (orange)
  Violations Validate() const;  // every violated constraint ("key: what"); empty when valid
};

// A chessboard target. Board frame (OpenCV's object points): origin at the first inner
// corner, x along a row of corners (cols), y along a column (rows), z = x cross y (into
// the board, away from a camera that sees its printed side).
struct ChessboardSpec {
  int cols = 9, rows = 6;        // inner corners, as cv::findChessboardCorners counts them
  double square_cm = 4.0;
  double border_cm = -1.0;       // white margin around the squares; < 0: one square
  double border() const { return border_cm < 0 ? square_cm : border_cm; }
  double width_cm() const { return (cols + 1) * square_cm + 2 * border(); }
  double height_cm() const { return (rows + 1) * square_cm + 2 * border(); }
  // Inner corners in the board frame (cm), row-major as cv::findChessboardCorners orders them.
  std::vector<Eigen::Vector3d> Corners() const;
  Violations Validate() const;  // every violated constraint ("key: what"); empty when valid
};

struct ChessboardOptions {
  int pairs = 0;                  // --chessboards
  ChessboardSpec board;
  double max_tilt_deg = 40.0;     // board normal away from the rig's view direction
  double max_roll_deg = 15.0;     // in-plane rotation
  double min_fill = 0.2, max_fill = 0.6;  // board width / image width (rejection sampled)
  int supersample = 6;            // n x n samples per pixel on the board
  double blur_sd_px = 0.8;        // lens blur (Gaussian) over the whole image
  double noise_sd = 2.0;          // as RenderOptions::noise_sd
  bool world_board = false;       // also render the board flat on the table (docs/render.md)
  double world_square_cm = -1;    // its square size; < 0: board.square_cm (--world-square-cm)
  std::uint64_t seed = 1;
  Violations Validate() const;  // every violated constraint ("key: what"); empty when valid
};

// ---------------------------------------------------------------------------------------
// One camera's renderer

// Per-camera precomputation (ray table, static scene image, depth and net layers).
// Invariant: all tables have the camera's width x height and were built from `camera`.
// Create() takes ~0.2 s for 1280x1024; rendering a frame is then cheap and const.
class CameraRenderer {
 public:
  static Result<CameraRenderer> Create(const PinholeCamera& camera, const TableGeometry& geometry,
                                       const RenderOptions& options);

  const PinholeCamera& camera() const { return camera_; }
  // The noise-free static scene (table, net, floor, room), CV_32FC3 BGR 0..255.
  const cv::Mat& background() const { return background_; }
  // Undistorted normalised ray (x/z, y/z) through a (sub)pixel; bilinear in the ray table.
  Eigen::Vector2d RayAt(double u, double v) const;

  // A ball frame: the ball (radius_cm) at each of `ball_cm` (world, cm), the positions
  // along the exposure; each is 1/samples of the exposure, so samples > ball_cm.size()
  // means the ball is absent for the rest (before launch or after the flight ends).
  // Adds noise from noise_seed. Returns CV_8UC3.
  cv::Mat RenderBall(const std::vector<Eigen::Vector3d>& ball_cm, int samples, double radius_cm,
                     std::uint64_t noise_seed) const;
  // The same without noise, as float (for tests and blending).
  cv::Mat RenderBallNoiseFree(const std::vector<Eigen::Vector3d>& ball_cm, int samples, double radius_cm) const;

  // A chessboard posed by cam_from_board (cm) over the scene, supersampled, blurred and
  // noisy. Returns CV_8UC3.
  cv::Mat RenderBoard(const ChessboardSpec& board, const Eigen::Isometry3d& cam_from_board,
                      const ChessboardOptions& options, std::uint64_t noise_seed) const;

 private:
  CameraRenderer() = default;
  void BuildScene(const TableGeometry& geometry);
  cv::Mat AddNoise(const cv::Mat& image_f, double sd, std::uint64_t seed) const;

  PinholeCamera camera_;
  RenderOptions options_;
  Eigen::Matrix3d world_from_cam_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre_world_cm_ = Eigen::Vector3d::Zero();
  cv::Mat rays_;         // CV_64FC2 undistorted (x, y) per pixel centre; NaN where it fails
  cv::Mat background_;   // CV_32FC3
  cv::Mat depth_;        // CV_32F camera z of the nearest opaque surface (pixel centre)
  cv::Mat net_alpha_;    // CV_32F coverage x opacity of the net in front of depth_
  cv::Mat net_depth_;    // CV_32F camera z of the net (inf where none)
  cv::Vec3f net_colour_;
};

// Ball positions (world cm) at `samples` evenly spaced times over [t_start_ms, t_start_ms +
// exposure_ms] (sample k at (k + 0.5) / samples of the window), keeping only those inside
// the flight (none when ball is nullptr). exposure_ms = 0 gives a still ball.
std::vector<Eigen::Vector3d> ExposureSamples(const SimulatedThrow* ball, double t_start_ms, double exposure_ms,
                                             int samples);

// ---------------------------------------------------------------------------------------
// Rendering a simulation's log

enum class RenderMode { kNone, kImages, kVideo };
const char* ToString(RenderMode mode);  // none, images, video
// "none", "images" or "video"; an Error names the value otherwise.
Result<RenderMode> RenderModeFromString(const std::string& text);

struct LogRenderOptions {
  RenderMode mode = RenderMode::kNone;
  int max_throws = -1;       // render only the first N throws' frames (-1: all)
  int idle_frames = 3;       // idle frames rendered before and after each rendered throw
  RenderOptions options;
  std::uint64_t seed = 1;
  Violations Validate() const;  // every violated constraint ("key: what"); empty when valid
};

struct LogRenderSummary {
  long long frames = 0;      // stereo frames rendered
  std::string codec;         // video: "HuffYUV (lossless)", "FFV1 (lossless)" or "MJPG (quality 100)"; images: "PNG"
  std::vector<std::string> files;
  double render_ms = 0, write_ms = 0;  // wall time spent rendering and encoding/writing
  std::string BriefReport() const;
};

// Renders the frames of a simulation as they come (plug OnFrame into
// SimulationOptions::on_frame) and writes into out_dir:
//   images: left/frame_%06d.png, right/frame_%06d.png (named by the log's frame number);
//   video:  left.avi, right.avi (one video frame per rendered frame);
//   both:   frames.csv (frame,t_ms,t_right_ms,throw,index: the timestamps CSV, one row per
//           rendered frame in video order; t_ms is the left exposure start, as in
//           detections.csv) and render_truth.csv (the ball's projection at each camera's
//           exposure midpoint and its blur streak length).
// Files appear complete (atomic renames) only after Finish().
class LogRenderer {
 public:
  static Result<LogRenderer> Open(const std::string& out_dir, const Scenario& scenario, const LogRenderOptions& s);
  LogRenderer(LogRenderer&&) noexcept;
  LogRenderer& operator=(LogRenderer&&) noexcept;
  ~LogRenderer();
  Status OnFrame(const FrameTruth& frame);
  Result<LogRenderSummary> Finish();

 private:
  LogRenderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------------
// Chessboard pairs

struct ChessboardPair {
  Eigen::Isometry3d left_from_board = Eigen::Isometry3d::Identity();  // cm
  Eigen::Isometry3d world_from_board = Eigen::Isometry3d::Identity();
  double tilt_deg = 0, fill = 0;        // fill: board's bounding-box width / image width (left)
  std::vector<cv::Point2d> left_corners, right_corners;  // true distorted pixels
  cv::Mat left, right;                  // CV_8UC3
};

// Draws a random board pose that both cameras see whole (tilt, roll, fill as in options).
// An Error when none is found in many attempts (board too large for the rig's overlap).
Result<Eigen::Isometry3d> DrawBoardPose(const StereoRig& rig, const ChessboardOptions& options, Rng& rng,
                                        double* tilt_deg);
// The world board's documented pose: flat on the table (its printed face 2 mm above the
// surface), rows along +X, board y along -Y, board z along -Z, centred on x = 0 with its
// centre at y = 70 cm (docs/render.md).
inline constexpr double kWorldBoardThicknessCm = 0.2;
Eigen::Isometry3d WorldBoardPose(const ChessboardSpec& board);
// Renders the board at world_from_board in both cameras.
ChessboardPair RenderChessboardPair(const CameraRenderer& left, const CameraRenderer& right, const StereoRig& rig,
                                    const ChessboardOptions& options, const Eigen::Isometry3d& world_from_board,
                                    std::uint64_t noise_seed);

struct ChessboardSetSummary {
  int pairs = 0;
  double min_fill = 1, max_fill = 0, max_tilt_deg = 0;
  std::vector<std::string> files;
  std::string BriefReport() const;
};

// Writes out_dir/left_%02d.png, right_%02d.png (1-based), stereo_calib.xml (OpenCV image
// list, left then right, paths relative to out_dir), stereo.yml (the true rig,
// SaveStereoCalibration) and truth.yml (format spinstrike-chessboard-truth: board, true
// calibration, per pair the pose and the true corner pixels), and with world_board also
// world_left.png / world_right.png with their pose in truth.yml.
Result<ChessboardSetSummary> WriteChessboardSet(const std::string& out_dir, const Scenario& scenario,
                                                const ChessboardOptions& options, const Provenance& provenance);

inline constexpr const char* kChessboardTruthFormat = "spinstrike-chessboard-truth";
inline constexpr int kChessboardTruthVersion = 1;

}  // namespace spinstrike

// spinstrike/sim.hpp — the simulator of the paper's rig: a ball launcher at the far end,
// drag + Magnus flight with Nakashima table bounces (spinstrike/physics.hpp), a 60 fps
// stereo pair with OpenCV distortion (optionally 2..4 free-running cameras besides it, each on
// its own clock, as a real rig), and the logs a robot would record (detections, triangulated
// positions, camera detections) with the ground truth next to them.
//
// Units follow INTERFACES.md in everything a person reads or writes (cm, cm/s, ms, deg,
// pixels); spin rates are in rev/s (`_rev_s`). Internally the flight runs in SI.
// Deterministic: the same scenario and seed give the same bytes on the same platform
// (the random numbers come from mt19937_64 with our own uniform/normal transforms).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/physics.hpp"

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// Random numbers

// mt19937_64 with our own uniform and normal transforms (the standard library's
// distributions differ between implementations; these do not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  double Uniform();                       // [0, 1)
  double Uniform(double lo, double hi);   // [lo, hi)
  double Normal();                        // standard normal (Box-Muller)
  double Normal(double mean, double sd);
  std::uint64_t Bits();
  int Index(int n);                       // uniform in [0, n)

 private:
  std::mt19937_64 engine_;  // its output sequence is fixed by the C++ standard
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// A scalar scenario parameter: a constant, or a distribution to draw from per throw.
// In YAML: a plain number; {dist: uniform, min: a, max: b}; {dist: normal, mean: m, sd: s
// [, min: a, max: b]} (truncated by redrawing); {dist: choice, values: [..]}.
struct Distribution {
  enum class Kind { kConstant, kUniform, kNormal, kChoice };
  Kind kind = Kind::kConstant;
  double value = 0.0;               // constant; mean for normal
  double sd = 0.0;                  // normal
  double min = -1e300, max = 1e300; // uniform bounds; normal truncation
  std::vector<double> values;       // choice
  double Sample(Rng& rng) const;
  double Lowest() const;   // smallest value it can produce
  double Highest() const;  // largest value it can produce
  static Distribution Constant(double v);
};

// ---------------------------------------------------------------------------------------
// Scenario

// SpinClass (top, back, none) is spinstrike/base.hpp's.

// One launcher setting family (the paper: topspin at 11, 14.2, 17.4 deg; backspin at 8,
// 9.6, 11.2 deg). Directions: elevation above horizontal, azimuth from -Y toward +X.
struct LaunchProfile {
  SpinClass spin = SpinClass::kTop;
  double weight = 1.0;             // share of the launches
  Distribution elevation_deg;
  Distribution speed_cm_s;
  Distribution spin_rev_s;         // magnitude; the sign follows `spin`
  Distribution azimuth_deg;
  Distribution spin_axis_jitter_deg;  // tilt of the spin axis about the heading (sidespin)
  Distribution spin_gyro_jitter_deg;  // tilt about +Z (spin along the flight); file default: = spin_axis_jitter_deg
};

struct LauncherConfig {
  Distribution x_cm, y_cm, z_cm;   // launch position in the world frame
  std::vector<LaunchProfile> profiles;
};

// A pinhole camera with OpenCV's distortion (k1 k2 p1 p2 k3 [k4 k5 k6]), posed by its
// centre and a point it looks at (image rows point along -Z of the world as far as the
// view direction allows, then rolled by roll_deg).
struct CameraConfig {
  double fx = 1100, fy = 1100, cx = 640, cy = 512;
  std::vector<double> distortion = {0, 0, 0, 0, 0};
  Eigen::Vector3d position_cm = Eigen::Vector3d::Zero();
  Eigen::Vector3d look_at_cm = Eigen::Vector3d::UnitY();
  double roll_deg = 0.0;
};

struct RigConfig {
  int image_width = 1280, image_height = 1024;
  double fps = 60.0;
  double right_time_offset_ms = 0.0;  // right camera exposes this much later than the left
  double exposure_ms = 4.0;           // for rendering (motion blur)
  CameraConfig left, right;
};

// A camera that is not triggered with the others, as in a real multi-camera rig (the
// `free_running_cameras` section, docs/simulator.md). Clock convention (rig.yml's,
// INTERFACES.md: time_offset_ms is added to that camera's timestamps): frame k's exposure is
// centred at the true time t_true = phase_ms + k * 1000 / fps on the log's common clock (the
// stereo pair's), and the camera stamps it t_ms = t_true - time_offset_ms + N(0, jitter_ms);
// so t_true = t_ms + time_offset_ms up to the jitter. The frame shows the ball where it truly
// is at t_true.
struct FreeRunningCameraConfig {
  std::string name;                   // as in camera_detections.csv and rig.yml
  int image_width = 1280, image_height = 1024;
  CameraConfig camera;                // intrinsics, distortion and pose, as cameras.left's
  double fps = 0.0;                   // required, 0 < fps <= 10000
  double time_offset_ms = 0.0;        // |offset| < 1000 ms
  double jitter_ms = 0.0;             // sd of the timestamp noise, 0 <= jitter <= period / 10
  double phase_ms = 0.0;              // true time of frame 0, 0 <= phase < period
  double period_ms() const { return 1000.0 / fps; }
};

struct NoiseConfig {
  double pixel_sd_px = 0.3;           // detector centre noise per axis
  double radius_sd_px = 0.2;
  double dropout_prob = 0.01;         // per camera and frame: ball visible but not detected
  double false_detection_prob = 0.005;  // per camera and frame: a detection somewhere else
};

// Ball-to-ball variation: every throw draws its own constants from normals around the
// scenario's ball and table values with these sd's (0: every throw flies with the
// scenario's). Draws outside the valid ranges are redrawn. Sources: docs/simulator.md.
struct BallToBall {
  double k_drag_sd_per_m = 0.0;
  double k_magnus_sd_per_rad = 0.0;
  double restitution_sd = 0.0;
  double friction_sd = 0.0;
  bool any() const { return k_drag_sd_per_m > 0 || k_magnus_sd_per_rad > 0 || restitution_sd > 0 || friction_sd > 0; }
};

struct Scenario {
  std::string path;  // where it was loaded from (for messages and provenance)
  BallModel ball;
  SurfaceModel table;
  BallToBall ball_to_ball;
  // Serve mode: a kept throw bounces first on the launcher's half, then on the robot's only
  // (once or, slow, more often), then reaches the plane (a served ball). Off: exactly one
  // bounce, on the robot's half.
  bool serve = false;
  TableGeometry geometry;
  double step_ms = 0.5;               // RK4 step (<= 1 ms)
  double hitting_plane_y_cm = table::kDefaultHittingPlaneYCm;
  double after_plane_ms = 150.0;      // the flight is recorded this long past the plane
  int throws = 300;                   // kept throws to produce
  std::uint64_t seed = 1;
  int max_attempts_per_throw = 50;    // give up if the launcher keeps far fewer serves
  int min_visible_frames = 15;        // stereo frames before the plane a kept throw needs
  Distribution gap_ms;                // idle time between throws
  LauncherConfig launcher;
  RigConfig rig;
  NoiseConfig noise;
  // Empty (no section), or 2..4 cameras logged besides the stereo pair into
  // camera_detections.csv with rig.yml and the camera truth files (RunSimulation).
  std::vector<FreeRunningCameraConfig> free_running_cameras;
};

inline constexpr const char* kScenarioFormat = "spinstrike-scenario";
inline constexpr int kScenarioVersion = 1;

// Loads and validates a scenario file; every problem is listed (unknown keys, negative
// speeds, empty distributions, steps above 1 ms, ...), naming the file and key.
Result<Scenario> LoadScenario(const std::string& path);
// Checks value ranges of a scenario built in code; same messages as LoadScenario.
Status ValidateScenario(const Scenario& scenario);

// ---------------------------------------------------------------------------------------
// Stereo rig

// A posed camera: x_cam = R_cam_from_world x_world + t_cam_from_world_cm (OpenCV camera
// axes: x right, y down, z forward).
struct PinholeCamera {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<double> distortion;  // OpenCV order, 0, 4, 5 or 8 values
  Eigen::Matrix3d R_cam_from_world = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_cam_from_world_cm = Eigen::Vector3d::Zero();
  int width = 0, height = 0;

  static PinholeCamera FromConfig(const CameraConfig& config, int width, int height);
  Eigen::Vector3d ToCamera(const Eigen::Vector3d& p_world_cm) const;
  // Distorted pixel of a point in camera coordinates (z > 0), OpenCV's model.
  Eigen::Vector2d ProjectCamera(const Eigen::Vector3d& p_cam) const;
  Eigen::Vector2d Project(const Eigen::Vector3d& p_world_cm) const { return ProjectCamera(ToCamera(p_world_cm)); }
  // Apparent radius in pixels of a sphere of radius_cm at p_world_cm (ignores distortion).
  double ApparentRadiusPx(const Eigen::Vector3d& p_world_cm, double radius_cm) const;
  // In front of the camera and its disc inside the image.
  bool Sees(const Eigen::Vector3d& p_world_cm, double radius_cm) const;
};

struct StereoRig {
  PinholeCamera left, right;
  double right_time_offset_ms = 0.0;
  // The rig in stereo.yml form (true values, rms 0, R_world/t_world_cm from the poses).
  StereoCalibration ToCalibration() const;
};
StereoRig MakeRig(const RigConfig& config);

// ---------------------------------------------------------------------------------------
// Throws and the simulation run

enum class ServeOutcome { kKept, kNet, kShort, kLong, kWide, kDoubleBounce, kNoPlane, kNotVisible };
const char* ToString(ServeOutcome o);  // kept, net, short, long, wide, double_bounce, no_plane, not_visible

// One launched ball and what it did.
struct SimulatedThrow {
  int index = 0;                // 1-based among kept throws
  SpinClass spin = SpinClass::kTop;
  double launch_deg = 0, speed_cm_s = 0, azimuth_deg = 0, spin_rev_s = 0;
  double t_launch_ms = 0;       // on the log clock
  BallState launch;             // SI, world frame
  BallModel ball;               // the constants this ball flew with (BallToBall)
  SurfaceModel table;
  FlightPath path;
  ServeOutcome outcome = ServeOutcome::kKept;
  // First table bounce and the hitting-plane crossing, or nullptr.
  const FlightEvent* bounce() const { return path.Find(FlightEventType::kTableBounce); }
  const FlightEvent* plane() const { return path.Find(FlightEventType::kHittingPlane); }
  double t_end_ms() const { return SToMs(path.t_end_s()); }
};

// Draws one serve from the launcher and integrates its flight from t_launch_ms.
SimulatedThrow LaunchThrow(const Scenario& scenario, Rng& rng, double t_launch_ms);
// Classifies a flight by the keep rules: clears the net, bounces exactly once on the
// robot's half (serve mode: first on the launcher's half, then on the robot's only), then
// reaches the hitting plane (visibility is checked by the caller).
ServeOutcome ClassifyServe(const Scenario& scenario, const FlightPath& path);

// What a frame of the log shows, for renderers and other per-frame consumers.
struct FrameTruth {
  long long frame = 0;
  double t_left_ms = 0, t_right_ms = 0;   // exposure starts of the two cameras
  const SimulatedThrow* ball = nullptr;   // the throw in flight, or nullptr (valid during the call)
};

struct SimulationOptions {
  std::string out_dir;
  int throws = -1;              // overrides scenario.throws when >= 0
  long long seed = -1;          // overrides scenario.seed when >= 0
  std::string command_line;     // for provenance
  std::function<void(int kept, int wanted)> progress;  // called after every kept throw
  // Called for every frame of the log in order (rendering); an Error stops the run.
  std::function<Status(const FrameTruth&)> on_frame;
  // Called for every kept throw after its frames are written, with the positions the log
  // holds for the frames it was in flight (both cameras detected something and it
  // triangulated; false detections included), in time order; an Error stops the run.
  // The closed-loop strike simulation runs here.
  std::function<Status(const SimulatedThrow&, const std::vector<WorldPoint>&)> on_throw;
};

struct SpinSummary {
  int throws = 0;
  double z_hit_min_cm = 1e300, z_hit_max_cm = -1e300;
  double x_hit_min_cm = 1e300, x_hit_max_cm = -1e300;
  double flight_min_ms = 1e300, flight_max_ms = -1e300;  // launch to hitting plane
  double speed_hit_min_cm_s = 1e300, speed_hit_max_cm_s = -1e300;
};

// One free-running camera's share of a run (camera_truth.csv holds the same counts).
struct FreeRunningCameraSummary {
  std::string name;
  long long frames = 0;            // frames over the whole log
  long long ball_frames = 0;       // of them, with a throw in flight (camera_truth_positions.csv rows)
  long long detections = 0;        // rows in camera_detections.csv, false ones included
  long long false_detections = 0;
};

struct SimulationSummary {
  int attempted = 0, kept = 0;
  std::map<std::string, int> rejected;   // by ServeOutcome name
  std::map<std::string, SpinSummary> per_spin;
  long long frames = 0, left_detections = 0, right_detections = 0, false_detections = 0;
  std::vector<FreeRunningCameraSummary> free_running;  // in the scenario's order; empty without the section
  std::vector<std::string> files;
  std::string BriefReport() const;  // one line
  std::string FullReport() const;   // a few lines per spin type
};

// Runs the scenario and writes into options.out_dir: detections.csv, positions.csv,
// truth.csv (per throw), truth_frames.csv (per frame in flight), stereo.yml (the true rig)
// and summary.md; with free-running cameras also camera_detections.csv (`camera,t_ms,u,v,r`,
// time order), rig.yml (their true poses and lenses, every time_offset_ms 0),
// camera_truth.csv (their true clocks) and camera_truth_positions.csv (the true ball at
// every camera frame with a throw in flight). All files are written atomically. The
// free-running cameras draw from their own random streams: the stereo outputs are the same
// bytes with or without them.
Result<SimulationSummary> RunSimulation(const Scenario& scenario, const SimulationOptions& options);

// ---------------------------------------------------------------------------------------
// The truth files (RunSimulation writes them; this is their one reader)

// truth.csv, one row per kept throw: the launch, the first table bounce and the exact
// hitting-plane crossing (the scenario's hitting_plane_y_cm). Columns in file order.
const std::vector<std::string>& TruthColumns();
// truth_frames.csv, one row per frame a kept throw is in flight (the true state at the
// left camera's exposure start, its pixels, whether the first bounce has happened).
const std::vector<std::string>& TruthFrameColumns();

// One row of truth.csv. Units: cm, cm/s, rad/s, ms on the log clock, deg, rev/s.
struct TruthThrow {
  int throw_id = 0;                 // 1-based among kept throws
  SpinClass spin = SpinClass::kTop;
  double launch_deg = 0, speed_cm_s = 0, azimuth_deg = 0, spin_rev_s = 0, t_launch_ms = 0;
  Eigen::Vector3d p0_cm = Eigen::Vector3d::Zero(), v0_cm_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d w0_rad_s = Eigen::Vector3d::Zero();  // at launch; decays by the ball's spin_decay_per_s
  double t_bounce_ms = 0, bounce_x_cm = 0, bounce_y_cm = 0;
  bool bounce_rolling = false;
  double x_hit = 0, z_hit = 0, t_hit_abs_ms = 0;  // the crossing of the hitting plane
  Eigen::Vector3d v_hit_cm_s = Eigen::Vector3d::Zero(), w_hit_rad_s = Eigen::Vector3d::Zero();
  long long first_frame = 0, last_frame = 0;  // the frames of the log it is in (inclusive)
  int visible_frames = 0;
  // The constants the ball flew with (per throw under BallToBall).
  double k_drag_per_m = 0, k_magnus_per_rad = 0, restitution = 0, friction = 0;
};

// One row of truth_frames.csv (the pixel columns are not read).
struct TruthFrame {
  long long frame = 0;
  double t_ms = 0;
  int throw_id = 0;
  Eigen::Vector3d p_cm = Eigen::Vector3d::Zero(), v_cm_s = Eigen::Vector3d::Zero();
  bool after_bounce = false;
};

// Errors name the file, line and column: a missing file or column, text or a non-finite
// number in a field, an unknown spin, first_frame > last_frame, a duplicate throw id.
Result<std::vector<TruthThrow>> ReadTruthCsv(const std::string& path);
// Errors as ReadTruthCsv's (after_bounce must be 0 or 1).
Result<std::vector<TruthFrame>> ReadTruthFramesCsv(const std::string& path);

// A simulation's truth: truth.csv and, when read, truth_frames.csv beside it.
struct SimTruth {
  std::string truth_path, frames_path;  // frames_path empty when the frames were not read
  std::vector<TruthThrow> throws;       // by first_frame (the order simulate writes them)
  std::vector<TruthFrame> frames;       // in file order (by frame)
  // The throw whose first_frame..last_frame contain `frame`, or nullptr.
  const TruthThrow* ThrowAtFrame(long long frame) const;
  // The frames of one throw, in frame order (empty when the frames were not read).
  std::vector<const TruthFrame*> FramesOf(int throw_id) const;
};

// camera_truth.csv, one row per free-running camera: its true clock (FreeRunningCameraConfig)
// and counts. Columns in file order.
const std::vector<std::string>& CameraTruthColumns();
// camera_truth_positions.csv, one row per free-running camera frame with a throw in flight,
// rows by t_true_ms: the camera's frame index, the frame's true time and timestamp, the
// throw, the ball's true position at t_true_ms and its true (noise-free, distorted) pixel
// u, v and apparent radius r (empty when the ball's disc is not inside the image).
const std::vector<std::string>& CameraTruthPositionColumns();

struct CameraTruth {
  std::string camera;
  double fps = 0, time_offset_ms = 0, jitter_ms = 0, phase_ms = 0;
  long long frames = 0, ball_frames = 0, detections = 0, false_detections = 0;
};

struct CameraTruthPosition {
  std::string camera;
  long long frame = 0;              // the camera's own frame index, from 0
  double t_true_ms = 0, t_ms = 0;   // mid-exposure on the common clock; the camera's timestamp
  int throw_id = 0;
  Eigen::Vector3d p_cm = Eigen::Vector3d::Zero();
  Eigen::Vector3d uvr_px = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // NaN: not in the image
};

// Errors name the file, line and column (missing file or column, text or a non-finite
// number where a number belongs, an empty camera name, a repeated camera in camera_truth.csv).
Result<std::vector<CameraTruth>> ReadCameraTruthCsv(const std::string& path);
Result<std::vector<CameraTruthPosition>> ReadCameraTruthPositionsCsv(const std::string& path);

// `path` is a simulate output folder or its truth.csv; with_frames reads truth_frames.csv
// from the same folder. Errors: the readers', frames of a throw truth.csv does not have,
// throws whose frame ranges overlap.
Result<SimTruth> ReadSimTruth(const std::string& path, bool with_frames = true);

}  // namespace spinstrike

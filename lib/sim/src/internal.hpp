// spinstrike_sim internals shared by simulate.cpp and free_running.cpp (not installed).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "spinstrike/sim.hpp"

namespace spinstrike::internal {

// What one camera's detector reports in one frame (raw pixels; NaN when nothing).
struct Detection {
  bool valid = false;
  double u = std::numeric_limits<double>::quiet_NaN();
  double v = std::numeric_limits<double>::quiet_NaN();
  double r = std::numeric_limits<double>::quiet_NaN();
};

// One camera's detector in one frame: a false detection (false_detection_prob, *is_false set)
// replaces whatever it saw; else the ball at ball_cm (nullptr: none in flight) if its disc is
// in the image and not dropped, with pixel and radius noise. Draws the same 7 numbers from
// `rng` whatever happens, so one noise setting does not shift the others' streams.
Detection Detect(const PinholeCamera& cam, const Eigen::Vector3d* ball_cm, double radius_cm, const NoiseConfig& noise,
                 Rng& rng, bool* is_false);

// The free-running cameras of a run (FreeRunningCameraConfig): RunSimulation advances them
// along the log, throw by throw, then writes their files. Each camera has its own random
// stream (derived from the seed), drawn per frame in a fixed order: the jitter, then
// Detect's numbers.
class FreeRunningLog {
 public:
  FreeRunningLog(const Scenario& scenario, std::uint64_t seed);
  bool empty() const { return cameras_.empty(); }
  // Every camera's frames whose true time is < until_ms (inclusive: <= until_ms); a frame
  // shows `ball` (nullptr: none) when its true time lies in the ball's flight.
  void Advance(double until_ms, bool inclusive, const SimulatedThrow* ball);
  // Writes camera_detections.csv, camera_truth_positions.csv, camera_truth.csv and rig.yml
  // into out_dir (each atomically) and appends their paths to *files.
  Status Write(const std::string& out_dir, const Provenance& provenance, std::vector<std::string>* files) const;
  std::vector<FreeRunningCameraSummary> Summaries() const;

 private:
  struct Camera {
    FreeRunningCameraConfig config;
    PinholeCamera pinhole;
    Rng rng;
    long long next_frame = 0;
    FreeRunningCameraSummary summary;
  };
  struct Row {  // one detection
    double t_ms;
    int camera;
    Detection d;
  };
  struct TruthRow {  // one frame with a throw in flight
    double t_true_ms, t_ms;
    int camera;
    long long frame;
    int throw_id;
    Eigen::Vector3d p_cm, uvr_px;
  };
  std::string scenario_path_;
  double radius_cm_ = 0;
  NoiseConfig noise_;
  std::vector<Camera> cameras_;
  std::vector<Row> rows_;
  std::vector<TruthRow> truth_;
};

}  // namespace spinstrike::internal

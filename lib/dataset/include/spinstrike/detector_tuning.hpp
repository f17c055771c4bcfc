// spinstrike/detector_tuning.hpp — learns a rig's ball-detector config from its own footage,
// with no labels (spinstrike tune-detector). Offline: OpenCV video and images.
//
// Method (docs/vision.md "tune-detector"): each camera's static scene is the median of frames
// sampled from its footage (the detector's background model); the difference threshold is
// set above what the pixels do without a ball (the 99.9th percentile of the sampled frames'
// differences from that median). Every frame pair is then searched with a permissive
// detector (any colour, any ball-like size and shape, only what differs from the scene);
// a candidate is the ball when it is (1) in both cameras on one epipolar line (stereo.yml)
// and (2) moving: the same camera's candidate one frame before or after lies 0.5-200 px
// away. The accepted candidates give the ball's size, streak and fill distributions and its
// colour (HSV of the ball's core); the learned config keeps them with margins.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/vision.hpp"

namespace spinstrike {

struct DetectorTuningOptions {
  std::string left, right;      // video files or image folders (as extract-dataset reads them)
  DetectorOptions start;        // keys tuning does not learn (roi, search, tracker) come from here
  long long max_frames = 0;     // frame pairs searched; 0: all
  double epipolar_px = 3.0;     // |Sampson distance| of a consistent pair
  int min_balls = 20;           // accepted frame pairs needed to learn anything
  std::function<void(long long done, long long total)> progress;  // total <= 0: unknown
};

// One candidate of one camera in one frame.
struct TuningCandidate {
  int camera = 0;  // 0 left, 1 right
  long long frame = 0;
  double u_px = 0, v_px = 0, radius_px = 0, streak_px = 0, fill = 0;
  double hue_deg = 0, sat = 0, val = 0;  // mean colour of the core (OpenCV 8-bit S, V)
  bool epipolar = false, moving = false;
  bool accepted() const { return epipolar && moving; }
};

struct DetectorTuning {
  DetectorOptions config;             // the learned config
  long long frames = 0;               // frame pairs searched
  std::vector<TuningCandidate> candidates;  // every candidate, accepted or not
  Background background[2];           // per camera
  double threshold_noise[2] = {0, 0};  // 99.9th percentile of the ball-free differences
  bool neutral_ball = false;          // white / grey: hue not learned
  bool mixed_balls = false;           // white and coloured balls: any colour
  int accepted() const;
};

Result<DetectorTuning> TuneDetector(const DetectorTuningOptions& options, const StereoCalibration& calib);

// README.md (what was learned against the start config, the counts, the distributions)
// and tune-detector.png (both backgrounds with the accepted and rejected candidates) in dir.
Status WriteDetectorTuningReport(const std::string& dir, const DetectorTuning& tuning,
                                 const DetectorTuningOptions& options);

}  // namespace spinstrike

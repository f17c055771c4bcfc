// spinstrike/vision.hpp — the ball detector (the paper's §2.2: an HSV threshold and the
// ball's circle), with a sub-pixel centre, size and roundness checks, and a
// region-of-interest tracker that keeps one camera's ball from frame to frame.
//
// Pixels follow OpenCV: (u, v) = (column, row), the centre of pixel (i, j) is at (i, j).
// A motion-blurred ball is a disc swept along a short segment during the exposure; its
// centre is the middle of that segment (the ball at mid-exposure), its radius the disc's.
//
// Links OpenCV core and imgproc only. Real-time use: BallDetector::Detect and
// BallTracker::Track are noexcept, return a status instead of failing, and allocate nothing
// after the first full-frame search of a given image size (buffers are reused).
// Threading: a BallDetector or BallTracker holds per-call buffers, so an instance is used
// by one thread at a time. Use one tracker per camera; trackers of different cameras may
// run concurrently on different threads.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"

namespace spinstrike {
struct Provenance;  // spinstrike/io.hpp
}

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// Configuration (a `spinstrike-detector` YAML file, configs/detector.yml)

// How the centre is measured from the thresholded blob.
enum class CentreMethod {
  kSoftMoments,      // moments of per-pixel ball coverage, unmixed from the ball and
                     // background colours: uses the anti-aliased and blurred edge (default)
  kMaskMoments,      // moments of the binary HSV mask
  kEnclosingCircle,  // cv::minEnclosingCircle of the mask pixels (the paper's method)
};
const char* ToString(CentreMethod m);  // "soft_moments", "mask_moments", "enclosing_circle"
std::optional<CentreMethod> CentreMethodFromString(const std::string& text);

// What the static scene looks like, so that only what changed can be the ball.
enum class BackgroundModel {
  kNone,    // colour alone (the paper's method): every pixel in the HSV box is a candidate
  kMedian,  // per-pixel median of frames sampled from the footage itself: a candidate pixel
            // must also differ from it (moving things only; clutter of the ball's colour,
            // a white ball over anything but white)
};
const char* ToString(BackgroundModel m);  // "none", "median"
std::optional<BackgroundModel> BackgroundModelFromString(const std::string& text);

struct DetectorOptions {
  // HSV box. Hue in degrees [0, 360]; hue_min_deg > hue_max_deg wraps through 0 (reds).
  // Saturation and value on OpenCV's 8-bit scale [0, 255].
  double hue_min_deg = 0.0, hue_max_deg = 50.0;
  int sat_min = 110, sat_max = 255;
  int val_min = 70, val_max = 255;
  // Accepted ball radius in pixels (the disc's radius, not the blur streak's).
  double min_radius_px = 2.5, max_radius_px = 40.0;
  // Roundness: blob area over the area of the smallest disc-swept-along-its-axis that holds
  // it (1 for a perfect disc or blur streak, ~0.64 for a square, ~0.41 for a triangle).
  double min_fill = 0.78;
  // Longest accepted blur streak: (half length + radius) / radius.
  double max_elongation = 4.0;
  CentreMethod centre_method = CentreMethod::kSoftMoments;
  // Tracked search window: half-size = roi_radius_factor * predicted radius + roi_margin_px
  // + the prediction's own margin (capped at roi_max_margin_px).
  double roi_radius_factor = 3.0;
  double roi_margin_px = 6.0;
  double roi_max_margin_px = 120.0;
  // Search the whole frame when the ball is not in the window.
  bool full_frame_fallback = true;
  // Full-frame search: the frame is sampled every search_step_px pixels (0: chosen from
  // min_radius_px so that every ball of the accepted size covers a sample), and at most
  // max_candidates blobs of the sampled mask are refined at full resolution.
  int search_step_px = 0;
  int max_candidates = 6;
  // Tracker: the ball counts as lost after this many frames in a row without it.
  int max_missed_frames = 3;
  // Background (kMedian): the median of background_frames frames spread evenly over the
  // first background_span_frames of each camera's footage. A pixel differs from it when
  // its largest channel difference exceeds background_threshold + background_spread_factor
  // x the pixel's own spread over those frames (interquartile range, largest channel: a
  // flickering light or a JPEG-noisy edge asks for more).
  BackgroundModel background_model = BackgroundModel::kNone;
  int background_frames = 25;
  int background_span_frames = 600;
  double background_threshold = 20.0;
  double background_spread_factor = 2.0;

  // Every violated constraint, listed, naming the key ("size.min_radius_px: ...").
  Violations Validate() const;
  // The sampling step the full-frame search uses.
  int SearchStep() const;
};

inline constexpr const char* kDetectorFormat = "spinstrike-detector";
inline constexpr int kDetectorVersion = 1;

// Reads and validates a detector config; every problem (unknown key, wrong type, a value
// out of range, min > max) is listed in one Error naming the file and the key. Missing
// keys keep the defaults above.
Result<DetectorOptions> LoadDetectorOptions(const std::string& path);
// With a provenance (tune-detector), it is written after the version.
Status SaveDetectorConfig(const std::string& path, const DetectorOptions& config,
                          const Provenance* provenance = nullptr);

// ---------------------------------------------------------------------------------------
// Detection

enum class DetectStatus {
  kFound,
  kNoBlob,           // nothing in the HSV box
  kTooSmall,         // the best blob's radius is below min_radius_px
  kTooLarge,         // above max_radius_px
  kNotRound,         // fill below min_fill or streak longer than max_elongation
  kAtImageBorder,    // the blob touches the image border (its centre would be biased)
  kEmptyImage,
  kWrongImageType,   // not 8-bit, 3-channel BGR
  kInvalidConfig,    // the detector was built from a config that fails Validate()
  kBackgroundMismatch,  // the background image is not of the frame's size
  kInternalError,    // OpenCV threw (should not happen; reported, not thrown)
};
const char* ToString(DetectStatus s);

// Where the ball is expected: centre and radius in pixels, and how far off the prediction
// may be (pixels, added to the window's half-size).
struct ImagePrediction {
  double u_px = 0.0, v_px = 0.0;
  double radius_px = 0.0;
  double margin_px = 0.0;
};

struct Detection {
  DetectStatus status = DetectStatus::kNoBlob;
  bool found = false;             // status == kFound
  double u_px = 0.0, v_px = 0.0;  // centre (mid-exposure for a blurred ball)
  double radius_px = 0.0;
  double streak_px = 0.0;         // blur streak length (0 for a still ball)
  double streak_angle_deg = 0.0;  // its direction, from +u toward +v
  double score = 0.0;             // fill (roundness) of the accepted blob, (0, 1]
  bool full_frame = false;        // found by the full-frame search, not the window
  cv::Rect roi;                   // last window searched at full resolution
};

// A camera's static scene: the per-pixel median of sampled frames and, per pixel, the
// largest channel's interquartile range over them (what the pixel does without a ball).
struct Background {
  cv::Mat median;  // CV_8UC3
  cv::Mat spread;  // CV_8UC1
  int frames = 0;  // how many frames it was computed from
  bool empty() const { return median.empty(); }
};
// The Background of `frames` (same size, CV_8UC3, at least one). A ball that moves is in
// any pixel in few of them, so the median is the scene without it. Offline (allocates).
Result<Background> MedianBackground(const std::vector<cv::Mat>& frames);
// Which frames of a footage of n_frames (n_frames <= 0: unknown) the config's background
// is computed from: background_frames indices spread evenly over the first
// background_span_frames (all of them when there are fewer).
std::vector<long long> BackgroundSampleFrames(const DetectorOptions& config, long long n_frames);

namespace vision_detail {
struct StadiumFit;  // blob shape: a disc swept along a segment (detector.cpp)

// The light may change from frame to frame (auto exposure, clouds, mains flicker at short
// exposures): a frame is compared with its background times a gain, smooth over the image.
// GainGrid: per cell of cell_px (cols x rows cells from rect's corner), the median ratio of
// the frame's brightness (sum of channels) to the background's over every stride-th pixel
// (dark and clipped pixels skipped; the ball is a small share of a cell); 1 where a cell has
// too few usable pixels, clamped to [1/2, 2]. Real-time safe.
inline constexpr int kGainCellPx = 64;
void GainGrid(const cv::Mat& frame, const cv::Mat& background, cv::Rect rect, int cell_px, int stride, float* out,
              int cols, int rows) noexcept;
// Bilinear between the cells' centres (full-frame grid from the image origin).
inline double GainAt(const float* grid, int cols, int rows, int cell_px, double x, double y) noexcept {
  const double gx = std::clamp((x + 0.5) / cell_px - 0.5, 0.0, cols - 1.0);
  const double gy = std::clamp((y + 0.5) / cell_px - 0.5, 0.0, rows - 1.0);
  const int x0 = std::min(static_cast<int>(gx), cols - 1), y0 = std::min(static_cast<int>(gy), rows - 1);
  const int x1 = std::min(x0 + 1, cols - 1), y1 = std::min(y0 + 1, rows - 1);
  const double fx = gx - x0, fy = gy - y0;
  return (1 - fy) * ((1 - fx) * grid[y0 * cols + x0] + fx * grid[y0 * cols + x1]) +
         fy * ((1 - fx) * grid[y1 * cols + x0] + fx * grid[y1 * cols + x1]);
}
// How far a pixel is from its background at gain g (in 1/128: g128 = 128 g): the largest
// channel difference, in integers (it runs on every pixel of a full-frame search). Near the
// sensor's top the comparison is one-sided: a clipped background channel (>= 250) says only
// that the scene was at least that bright (a frame value between g x 250 and 255 is no
// difference), and an expected value g x b above 250 is clipped in the frame.
inline int BackgroundDifference(const std::uint8_t* f, const std::uint8_t* b, int g128) noexcept {
  // Branch-free (min / max): with sensor noise a branch on the sign mispredicts half the time.
  int d = 0;
  for (int c = 0; c < 3; ++c) {
    const int bc = b[c], fc = f[c];
    const int expected = (g128 * std::min(bc, 250) + 64) >> 7;
    const int lo = std::min(expected, 250), hi = bc >= 250 ? 255 : expected;
    d = std::max(d, std::max(fc - hi, lo - fc));  // distance outside [lo, hi]
  }
  return d;
}
// mask[i] = 1 where pixel i of a run of n contiguous BGR pixels differs from its background
// at gain g128 by more than limit[i] (BackgroundDifference, 16 pixels at a time with
// OpenCV's universal intrinsics where the build has them; the same results). Real-time safe.
void DifferenceMaskRun(const std::uint8_t* f, const std::uint8_t* b, const std::uint8_t* limit, std::uint8_t* mask,
                       int n, int g128) noexcept;
// A gain (1/2 .. 2) in 1/128, as BackgroundDifference takes it.
inline int GainToFixed(double g) noexcept { return std::clamp(static_cast<int>(g * 128.0 + 0.5), 64, 256); }
}  // namespace vision_detail

// The detector. Guards its reusable buffers; see the threading note at the top.
class BallDetector {
 public:
  explicit BallDetector(const DetectorOptions& config = {});

  // Finds the ball in a BGR 8-bit frame. With a prediction it searches the window around
  // it first, then (full_frame_fallback) the whole frame; without one, the whole frame.
  // Bad images give kEmptyImage / kWrongImageType. Real-time safe.
  Detection Detect(const cv::Mat& bgr, const std::optional<ImagePrediction>& prediction = std::nullopt) noexcept;
  // Only the window around the prediction, never the whole frame.
  Detection DetectInWindow(const cv::Mat& bgr, const ImagePrediction& prediction) noexcept;
  // Only the full-frame search (sampled pass + full-resolution refinement).
  Detection DetectFullFrame(const cv::Mat& bgr) noexcept;
  // Every blob the full-frame search accepts (at most search.max_candidates), not only the
  // best: for tune-detector, which tells the ball by its motion and the other camera.
  // Offline (allocates the result; a bad image gives none).
  std::vector<Detection> DetectCandidates(const cv::Mat& bgr);

  // The static scene of this camera (see BackgroundModel), used by every later call when
  // the config asks for a background: a Background of the frames' size (a frame of
  // another size gives kBackgroundMismatch). Without one a kMedian config detects by
  // colour alone. Not real-time: copies the images.
  void SetBackground(const Background& background);
  bool has_background() const { return !background_.empty(); }

  const DetectorOptions& config() const { return config_; }

 private:
  // A connected blob of a thresholded mask, in the mask's pixel coordinates.
  struct Blob {
    int begin = 0, end = 0;  // its pixels' range in pixels_
    int min_x = 0, min_y = 0, max_x = 0, max_y = 0;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    int area() const { return end - begin; }
  };
  // A thresholded view: mask and labels of a w x h image (a window or the sampled frame).
  struct View {
    cv::Rect rect;  // full-resolution rectangle it covers (sampled: step pixels per cell)
    int step = 1;
    int width = 0, height = 0;
    std::uint8_t* mask = nullptr;
    int* labels = nullptr;
    const std::uint8_t* hsv = nullptr;
  };

  Detection Fail(DetectStatus s) const;
  bool Better(const Detection& a, const Detection& b) const;
  Detection FullFrame(const cv::Mat& bgr, std::vector<Detection>* all) noexcept;
  bool use_background() const { return config_.background_model != BackgroundModel::kNone && !background_.empty(); }
  DetectStatus CheckImage(const cv::Mat& bgr) const;
  void ThresholdHsv(View& view, const cv::Mat& bgr) const;
  void LabelBlobs(const View& view);
  Detection SearchWindow(const cv::Mat& bgr, cv::Rect window, bool grow);
  bool Measure(const cv::Mat& bgr, const View& view, const Blob& blob, int label, Detection& out,
               DetectStatus& why);
  void SoftMoments(const cv::Mat& bgr, const View& view, const Blob& blob, int label, double cx, double cy,
                   const vision_detail::StadiumFit& mask_fit, double& u, double& v,
                   vision_detail::StadiumFit& fit) const;
  cv::Rect WindowAround(double u, double v, double half, const cv::Size& image) const;
  void EnsureCapacity(size_t pixels);

  DetectorOptions config_;
  bool config_ok_ = true;
  std::array<bool, 180> hue_ok_{};  // OpenCV hue (0..179, degrees / 2) inside the box
  bool any_colour_ = false;         // the box holds every colour
  int max_window_ = 0;              // longest side of a full-resolution window
  std::vector<std::uint8_t> hsv_buf_, mask_buf_;  // window or sampled-frame buffers
  std::vector<int> label_buf_;
  std::vector<int> pixels_;         // blob pixels (index y * width + x), flood-fill queue
  std::vector<Blob> blobs_;         // at most kMaxBlobs, the largest ones
  std::vector<cv::Point> points_;   // enclosing-circle input
  // Soft-moment weights of the current blob's pixels, valid where weight_gen_ == generation_.
  mutable std::vector<double> weight_buf_;
  mutable std::vector<std::uint32_t> weight_gen_;
  mutable std::uint32_t generation_ = 0;
  cv::Mat small_bgr_;               // the sampled frame
  cv::Mat background_;              // CV_8UC3, empty without a background
  cv::Mat background_limit_;        // CV_8UC1: per-pixel difference threshold (saturated)
  cv::Mat background_small_, limit_small_;  // both sampled every SearchStep() pixels
  mutable std::vector<int> gain_fixed_;   // the same in 1/256
  mutable std::vector<float> gain_grid_;  // full-frame search: this frame's gain per cell
  mutable float window_gain_ = 1.0f;  // the last window's gain (ThresholdHsv -> SoftMoments)
  static constexpr int kMaxBlobs = 64;
};

// Keeps one camera's ball across frames: predicts its centre from the last detections
// (constant acceleration in the image with three, constant velocity with two), searches
// the window there, and falls back to the full frame when the ball is lost (more than
// max_missed_frames misses in a row) or when there is no track yet. One per camera; not
// shared between threads.
class BallTracker {
 public:
  explicit BallTracker(const DetectorOptions& config = {});
  // Frame taken at t_ms (any monotonic clock in ms; frames may be skipped). Real-time safe.
  Detection Track(const cv::Mat& bgr, double t_ms) noexcept;
  // The prediction for a frame at t_ms, if the ball is tracked.
  std::optional<ImagePrediction> Predict(double t_ms) const noexcept;
  void Reset() noexcept;
  bool tracking() const { return count_ > 0; }
  int missed_frames() const { return missed_; }
  BallDetector& detector() { return detector_; }
  void SetBackground(const Background& background) { detector_.SetBackground(background); }

 private:
  struct Sample {
    double t_ms, u_px, v_px, radius_px;
  };
  BallDetector detector_;
  std::array<Sample, 3> history_{};  // newest last
  int count_ = 0;                    // valid samples in history_ (0..3)
  int missed_ = 0;
};

}  // namespace spinstrike

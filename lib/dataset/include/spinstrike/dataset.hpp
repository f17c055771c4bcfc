// spinstrike/dataset.hpp — extract-dataset: from a log of 3-D ball positions (a positions
// CSV, or detections triangulated with spinstrike/triangulation.hpp) to the per-throw dataset of
// INTERFACES.md. Streaming: one sample at a time, one throw in memory at a time, so peak
// memory does not grow with the log (only the dataset's rows, one per throw, accumulate).
// Offline (OpenCV through io/stereo). Rules and figures: docs/dataset.md.
//
// Per throw: segmentation (gap, a new launch, gating against the track's prediction),
// table-bounce detection, point-11 features and the spin class (spinstrike/features.hpp,
// the runtime's own code), and the hitting-plane labels from a local quadratic fit around
// the crossing. Dropped throws are counted by reason.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/features.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/vision.hpp"

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// Inputs

// One frame of a log in the world frame. valid = false: no (usable) measurement.
struct LogSample {
  long long frame = 0;
  double t_ms = 0;
  bool valid = false;
  Eigen::Vector3d p_cm = Eigen::Vector3d::Zero();
};

// Counts of what a source saw (stereo sources fill the stereo ones).
struct SourceStats {
  long long frames = 0, measured = 0;
  long long missing_left = 0, missing_right = 0, epipolar_rejected = 0, behind_camera = 0;
};

// A stream of samples in time order. Next() returns false at the end, an Error naming the
// file and line for bad input (unsorted or duplicate times, a non-number, a NaN time, a
// pixel outside the calibrated image).
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  virtual Result<bool> Next(LogSample* sample) = 0;
  virtual const SourceStats& stats() const = 0;
  virtual std::string name() const = 0;
};

// positions CSV: frame,t_ms,x_cm,y_cm,z_cm (frame optional). A row with any NaN coordinate
// is "not measured".
Result<std::unique_ptr<SampleSource>> OpenPositionsLog(const std::string& path);

// Samples already in memory (time order), e.g. tracks fitted to free-running cameras'
// detections (spinstrike/tracks.hpp). Frame numbers count the samples from 1.
std::unique_ptr<SampleSource> SamplesFromMemory(std::string name, std::vector<LogSample> samples);

// Passes a source through and writes its measured samples as a positions CSV
// (frame,t_ms,x_cm,y_cm,z_cm; extract-dataset --positions-out). The file appears only on
// Commit() (after a successful extraction); otherwise nothing is written.
class PositionsTee : public SampleSource {
 public:
  static Result<std::unique_ptr<PositionsTee>> Open(std::unique_ptr<SampleSource> in, const std::string& path);
  Result<bool> Next(LogSample* sample) override;
  const SourceStats& stats() const override { return in_->stats(); }
  std::string name() const override { return in_->name(); }
  Status Commit() { return out_.Commit(); }

 private:
  PositionsTee(std::unique_ptr<SampleSource> in, CsvWriter out) : in_(std::move(in)), out_(std::move(out)) {}
  std::unique_ptr<SampleSource> in_;
  CsvWriter out_;
};

// What a camera at `hz` frames per second would have seen of a faster log (real recordings
// at ~180-380 Hz against the paper's 60 fps cameras): frame times t_first + k / hz, each with
// the measured sample nearest it within half a frame, with that sample's own time and
// position (nothing interpolated, the noise as recorded); frames without one are left out.
// Frame numbers count those frame times from 1. hz must be > 0.
std::unique_ptr<SampleSource> ResampleToFrameRate(std::unique_ptr<SampleSource> source, double hz);

// One stereo frame of detections in raw pixels; NaN where a camera saw no ball.
struct DetectionFrame {
  long long frame = 0;
  double t_ms = 0;
  double lu = 0, lv = 0, ru = 0, rv = 0;
  double lr = std::numeric_limits<double>::quiet_NaN(), rr = std::numeric_limits<double>::quiet_NaN();  // radii, px
  std::string where;  // "file:line" or "video frame N", for messages
};
// Supplies frames in order: true and a frame, false at the end, or an Error.
using DetectionProvider = std::function<Result<bool>(DetectionFrame*)>;

// Passes a provider through and writes every frame it supplies as a detections CSV
// (frame,t_ms,lu,lv,lr,ru,rv,rr: raw pixels and radii, empty where a camera saw no ball;
// t_ms the frame's sample time, mid-exposure for video, so `extract-dataset --detections` on
// the file gives the same samples; extract-dataset --detections-out). The file appears only
// on commit() (after a successful extraction); otherwise nothing is written.
struct DetectionsTee {
  DetectionProvider provider;
  std::function<Status()> commit;
};
Result<DetectionsTee> TeeDetections(DetectionProvider in, const std::string& path);

// Triangulates a stream of detections (any provider: the detections CSV below, or a video
// detector). Detections outside the calibrated image are an Error (wrong stereo.yml).
Result<std::unique_ptr<SampleSource>> TriangulateDetections(std::string name, DetectionProvider provider,
                                                            const StereoCalibration& calib,
                                                            const TriangulationOptions& options);
// detections CSV: frame,t_ms,lu,lv,ru,rv (lr, rr and extra columns are ignored).
Result<std::unique_ptr<SampleSource>> OpenDetectionsLog(const std::string& path, const StereoCalibration& calib,
                                                        const TriangulationOptions& options);

// Stereo video: two video files (any container OpenCV's FFmpeg backend reads) or two
// folders of images (sorted by name), one frame pair at a time, the ball found in each
// image by spinstrike/vision.hpp's tracker (one per camera).
struct StereoVideoOptions {
  std::string left, right;   // video files or image folders
  std::string timestamps;    // CSV frame,t_ms, one row per frame pair; empty: the video's fps
  DetectorOptions detector;
  // Timestamps are exposure starts; a blurred ball's centre is where it was at mid-exposure,
  // so sample times are t_ms + exposure_ms / 2 (0 for a timestamp already at mid-exposure).
  double exposure_ms = 0.0;
  std::function<void(long long frames)> progress;  // after every frame pair
};
// Errors name the file: unreadable video or folder, an empty folder, an image that does not
// decode, videos (or timestamps) of different lengths, an image folder without timestamps.
Result<DetectionProvider> OpenStereoVideo(const StereoVideoOptions& options);

// ---------------------------------------------------------------------------------------
// Extraction

// Extra dataset columns written after the required ones, in this order.
const std::vector<std::string>& ExtraDatasetColumns();

// A few throws for the report's Fig. 2: measured points and the drag-only model started
// from the spin fit's state at point 1 (no Magnus), over the pre-bounce times.
struct ThrowPlot {
  int throw_id = 0;
  std::string spin;
  std::vector<double> t_ms, y_cm, z_cm;              // measured, whole throw
  std::vector<double> model_y_cm, model_z_cm;        // drag-only model, pre-bounce
};

// Every throw found, kept or not (one per throw, so small): for reports and for checking
// the spin classes of throws that never reach the plane.
struct ThrowSummary {
  int throw_id = 0;
  double t1_ms = 0;            // time of point 1
  int n_points = 0, n_pre_bounce = 0;
  std::string status;          // "kept" or the drop reason
  std::string spin;            // class from the pre-bounce points ("none" if not classified)
  double spin_az_cm_s2 = 0, spin_score = 0;
};

struct ExtractionSummary {
  SourceStats source;
  long long outliers = 0;        // points rejected by the gating (false detections)
  long long fragments = 0;       // tracks shorter than min_points
  int found = 0, kept = 0;
  std::map<std::string, int> dropped;      // by reason
  std::map<std::string, int> spin_counts;  // kept throws by class
  std::vector<ThrowPlot> plots;
  std::vector<ThrowSummary> throws;
  std::string BriefReport() const;
  std::string FullReport() const;
};

struct ExtractionResult {
  Dataset dataset;  // required columns + ExtraDatasetColumns()
  ThrowPoints points;  // the measured points of every kept throw (the dataset's _points.csv)
  ExtractionSummary summary;
};

// Runs the whole extraction over a source. progress(frames) is called every few thousand
// frames. An Error for bad input, invalid options, or a log without any kept throw.
Result<ExtractionResult> ExtractDataset(SampleSource& source, const ExtractionOptions& options,
                                        const std::function<void(long long)>& progress = {});

// Writes DIR/extraction.md and its PNG plots (counts, spin classes, feature histograms,
// the Fig. 2 plot of a few throws with the drag-only model).
Status WriteExtractionReport(const std::string& dir, const ExtractionResult& result,
                             const ExtractionOptions& options, const std::string& input);

}  // namespace spinstrike

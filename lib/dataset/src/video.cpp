// Stereo video input of extract-dataset: frame pairs -> ball detections.
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/videoio.hpp>

#include "frame_reader.hpp"
#include "spinstrike/dataset.hpp"

namespace spinstrike {
namespace {

using dataset_detail::FootageBackground;
using dataset_detail::FrameReader;

struct VideoState {
  std::shared_ptr<FrameReader> left, right;
  std::unique_ptr<CsvReader> stamps;
  int stamp_frame = -1, stamp_t = -1;
  BallTracker left_tracker, right_tracker;
  cv::Mat left_image, right_image;
  double period_ms = 0.0, half_exposure_ms = 0.0;
  std::function<void(long long)> progress;
  VideoState(const DetectorOptions& c) : left_tracker(c), right_tracker(c) {}
};

}  // namespace

namespace dataset_detail {

Result<Background> FootageBackground(const std::string& path, const DetectorOptions& config,
                                     std::vector<cv::Mat>* samples) {
  auto reader = FrameReader::Open(path);
  if (!reader) return reader.error();
  const std::vector<long long> picks = BackgroundSampleFrames(config, (*reader)->FrameCount());
  std::vector<cv::Mat> frames;
  long long index = 0;
  for (long long pick : picks) {
    for (; index < pick; ++index)
      if (!(*reader)->Skip()) break;
    if (index < pick) break;  // the footage is shorter than its container said
    cv::Mat image;
    auto more = (*reader)->Next(image);
    if (!more) return more.error();
    if (!*more) break;
    ++index;
    if (!frames.empty() && image.size() != frames.front().size())
      return Error{path + ": frame " + std::to_string(index - 1) + " differs in size from the first"};
    frames.push_back(image);
  }
  if (frames.empty()) return Error{path + ": no frames to learn the background from"};
  auto background = MedianBackground(frames);
  if (!background) return Error{path + ": " + background.error().message};
  if (samples) *samples = std::move(frames);
  return background;
}

}  // namespace dataset_detail

Result<DetectionProvider> OpenStereoVideo(const StereoVideoOptions& o) {
  if (Violations v = o.detector.Validate(); !v.empty()) return ViolationError("detector options", v);
  if (!(o.exposure_ms >= 0.0 && o.exposure_ms < 1000.0)) return Error{"--exposure-ms: expected 0..1000 ms"};
  auto left = FrameReader::Open(o.left);
  if (!left) return left.error();
  auto right = FrameReader::Open(o.right);
  if (!right) return right.error();
  auto state = std::make_shared<VideoState>(o.detector);
  state->left = *left;
  state->right = *right;
  state->half_exposure_ms = 0.5 * o.exposure_ms;
  if (o.detector.background_model != BackgroundModel::kNone) {
    auto left_background = FootageBackground(o.left, o.detector);
    if (!left_background) return left_background.error();
    auto right_background = FootageBackground(o.right, o.detector);
    if (!right_background) return right_background.error();
    state->left_tracker.SetBackground(*left_background);
    state->right_tracker.SetBackground(*right_background);
  }
  state->progress = o.progress;
  if (!o.timestamps.empty()) {
    auto stamps = CsvReader::Open(o.timestamps, {"frame", "t_ms"});
    if (!stamps) return stamps.error();
    state->stamps = std::make_unique<CsvReader>(std::move(*stamps));
    state->stamp_frame = state->stamps->Column("frame");
    state->stamp_t = state->stamps->Column("t_ms");
  } else {
    if ((*left)->folder()) return Error{o.left + ": an image folder needs --timestamps (frame,t_ms)"};
    const double fps = (*left)->fps();
    if (!(fps > 0.0 && fps < 100000.0))
      return Error{o.left + ": the video does not state its frame rate; pass --timestamps (frame,t_ms)"};
    state->period_ms = 1000.0 / fps;
  }

  return DetectionProvider([state](DetectionFrame* f) -> Result<bool> {
    auto l = state->left->Next(state->left_image);
    if (!l) return l.error();
    auto r = state->right->Next(state->right_image);
    if (!r) return r.error();
    if (*l != *r) {
      const auto& shorter = *l ? *state->right : *state->left;
      const auto& longer = *l ? *state->left : *state->right;
      return Error{shorter.path() + ": ended after " + std::to_string(shorter.frames_read()) + " frames, but " +
                   longer.path() + " has more (the two videos differ in length)"};
    }
    long long index = state->left->frames_read() - 1;
    if (state->stamps) {
      auto more = state->stamps->Next();
      if (!more) return more.error();
      if (*more != *l) {
        return Error{state->stamps->file() + ": " +
                     (*l ? std::string("has fewer rows than the videos have frames (") +
                               std::to_string(state->left->frames_read()) + ")"
                         : std::string("has more rows than the videos have frames (") +
                               std::to_string(state->left->frames_read()) + ")")};
      }
      if (!*l) return false;
      auto frame = state->stamps->FiniteNumber(state->stamp_frame);
      if (!frame) return frame.error();
      auto t = state->stamps->FiniteNumber(state->stamp_t);
      if (!t) return t.error();
      f->frame = static_cast<long long>(*frame);
      f->t_ms = *t + state->half_exposure_ms;
    } else {
      if (!*l) return false;
      f->frame = index;
      f->t_ms = static_cast<double>(index) * state->period_ms + state->half_exposure_ms;
    }
    if (state->left_image.size() != state->right_image.size())
      return Error{state->right->path() + ": frame " + std::to_string(index) + " is " +
                   std::to_string(state->right_image.cols) + "x" + std::to_string(state->right_image.rows) +
                   ", the left one " + std::to_string(state->left_image.cols) + "x" +
                   std::to_string(state->left_image.rows)};
    const Detection dl = state->left_tracker.Track(state->left_image, f->t_ms);
    const Detection dr = state->right_tracker.Track(state->right_image, f->t_ms);
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    f->lu = dl.found ? dl.u_px : kNaN;
    f->lv = dl.found ? dl.v_px : kNaN;
    f->ru = dr.found ? dr.u_px : kNaN;
    f->rv = dr.found ? dr.v_px : kNaN;
    f->lr = dl.found ? dl.radius_px : kNaN;
    f->rr = dr.found ? dr.radius_px : kNaN;
    f->where = "video frame " + std::to_string(index);
    if (state->progress) state->progress(index + 1);
    return true;
  });
}

Result<DetectionsTee> TeeDetections(DetectionProvider in, const std::string& path) {
  auto w = CsvWriter::Open(path, {"frame", "t_ms", "lu", "lv", "lr", "ru", "rv", "rr"}, 12);
  if (!w) return w.error();
  auto out = std::make_shared<CsvWriter>(std::move(*w));
  DetectionsTee tee;
  tee.provider = [in = std::move(in), out](DetectionFrame* f) -> Result<bool> {
    auto more = in(f);
    if (more && *more) out->Row({f->frame, f->t_ms, f->lu, f->lv, f->lr, f->ru, f->rv, f->rr});
    return more;
  };
  tee.commit = [out] { return out->Commit(); };
  return tee;
}

}  // namespace spinstrike

// Frames of one camera's footage (a video file or a folder of images), for the stereo-video
// input of extract-dataset and for tune-detector. Internal to spinstrike_dataset.
#pragma once

#include <algorithm>
#include <filesystem>
#include <memory>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/vision.hpp"

namespace spinstrike {
namespace dataset_detail {

// Frames of one camera: a video file or a sorted folder of images.
class FrameReader {
 public:
  static Result<std::shared_ptr<FrameReader>> Open(const std::string& path) {
    namespace fs = std::filesystem;
    auto r = std::make_shared<FrameReader>();
    r->path_ = path;
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      for (const auto& e : fs::directory_iterator(path, ec)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff")
          r->files_.push_back(e.path().string());
      }
      std::sort(r->files_.begin(), r->files_.end());
      if (r->files_.empty()) return Error{path + ": folder holds no images (.png, .jpg, .bmp, .tif)"};
      r->folder_ = true;
      return r;
    }
    // OpenCV's backends log their own failures (GStreamer warnings, exceptions) on stderr;
    // our one-line error says it, so they are silenced while opening.
    const auto level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    const bool opened = r->capture_.open(path, cv::CAP_FFMPEG) || r->capture_.open(path);
    cv::utils::logging::setLogLevel(level);
    if (!opened) return Error{path + ": cannot open as a video (or image folder)"};
    r->fps_ = r->capture_.get(cv::CAP_PROP_FPS);
    return r;
  }

  // Next frame into `image`: true, false at the end, or an Error naming the image.
  Result<bool> Next(cv::Mat& image) {
    if (folder_) {
      if (index_ >= files_.size()) return false;
      const std::string& file = files_[index_++];
      image = cv::imread(file, cv::IMREAD_COLOR);
      if (image.empty()) return Error{file + ": not a decodable image"};
      return true;
    }
    if (!capture_.read(image) || image.empty()) return false;
    ++index_;
    return true;
  }

  // Passes over the next frame without decoding it: true, false at the end.
  bool Skip() {
    if (folder_) {
      if (index_ >= files_.size()) return false;
      ++index_;
      return true;
    }
    if (!capture_.grab()) return false;
    ++index_;
    return true;
  }
  // Frames in the footage; <= 0 when the container does not say.
  long long FrameCount() const {
    return folder_ ? static_cast<long long>(files_.size())
                   : static_cast<long long>(capture_.get(cv::CAP_PROP_FRAME_COUNT));
  }

  bool folder() const { return folder_; }
  double fps() const { return fps_; }
  long long frames_read() const { return static_cast<long long>(index_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool folder_ = false;
  std::vector<std::string> files_;
  size_t index_ = 0;
  cv::VideoCapture capture_;
  double fps_ = 0.0;
};


// The background of one camera's footage (the detector config's background model): the
// frames BackgroundSampleFrames picks, read by a separate pass over the file's start.
// The sampled frames are kept in *samples when given.
Result<Background> FootageBackground(const std::string& path, const DetectorOptions& config,
                                     std::vector<cv::Mat>* samples = nullptr);

}  // namespace dataset_detail
}  // namespace spinstrike

// Chessboard detection: search (optionally downscaled, FAST_CHECK), then cornerSubPix at
// full resolution with a half-window sized from the detected corner spacing.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <thread>

#include "spinstrike/calib.hpp"

namespace spinstrike::calib {

Violations DetectionOptions::Validate() const {
  Violations v;
  if (!(window_factor > 0.0 && window_factor < 0.5))
    v.push_back("window_factor: expected (0, 0.5) of the corner spacing");
  if (min_half_window < 1 || max_half_window < min_half_window)
    v.push_back("min_half_window/max_half_window: expected 1 <= min <= max");
  if (max_search_side_px < 160) v.push_back("max_search_side_px: expected >= 160 px");
  if (threads < 0) v.push_back("threads: expected >= 0");
  return v;
}

int DetectionSet::pairs_found() const {
  return static_cast<int>(std::count_if(pairs.begin(), pairs.end(),
                                        [](const PairDetection& p) { return p.left.found && p.right.found; }));
}

namespace {

double MedianSpacing(const std::vector<cv::Point2f>& c, int cols, int rows) {
  std::vector<double> d;
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < cols; ++k) {
      const cv::Point2f& p = c[static_cast<size_t>(r * cols + k)];
      if (k + 1 < cols) d.push_back(cv::norm(c[static_cast<size_t>(r * cols + k + 1)] - p));
      if (r + 1 < rows) d.push_back(cv::norm(c[static_cast<size_t>((r + 1) * cols + k)] - p));
    }
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// Per corner: the shortest distance to a grid neighbour.
std::vector<double> LocalSpacing(const std::vector<cv::Point2f>& c, int cols, int rows) {
  std::vector<double> d(c.size(), 1e30);
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < cols; ++k) {
      const size_t i = static_cast<size_t>(r * cols + k);
      for (size_t j : {k + 1 < cols ? i + 1 : i, r + 1 < rows ? i + static_cast<size_t>(cols) : i}) {
        if (j == i) continue;
        const double e = cv::norm(c[j] - c[i]);
        d[i] = std::min(d[i], e);
        d[j] = std::min(d[j], e);
      }
    }
  return d;
}

}  // namespace

BoardDetection DetectBoard(const cv::Mat& gray, const Board& board, const DetectionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BoardDetection det;
  const cv::Size pattern(board.cols, board.rows);
  const int side = std::max(gray.cols, gray.rows);
  const double scale = side > options.max_search_side_px ? double(options.max_search_side_px) / side : 1.0;
  cv::Mat search = gray;
  if (scale < 1.0) cv::resize(gray, search, cv::Size(), scale, scale, cv::INTER_AREA);
  std::vector<cv::Point2f> corners;
  bool found = false;
  try {
    if (options.detector == Detector::kClassic) {
      found = cv::findChessboardCorners(
          search, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
    } else {
      found = cv::findChessboardCornersSB(search, pattern, corners, cv::CALIB_CB_NORMALIZE_IMAGE);
    }
  } catch (const cv::Exception&) {
    found = false;
  }
  if (found && corners.size() == static_cast<size_t>(board.cols * board.rows)) {
    if (scale < 1.0)
      for (auto& p : corners) p = cv::Point2f(float((p.x + 0.5) / scale - 0.5), float((p.y + 0.5) / scale - 0.5));
    det.spacing_px = MedianSpacing(corners, board.cols, board.rows);
    // Each corner's window follows its own spacing (the shortest of its grid edges), so
    // foreshortened parts of a tilted board do not pull in the neighbouring corners.
    const cv::TermCriteria criteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4);
    const auto local = LocalSpacing(corners, board.cols, board.rows);
    std::vector<int> windows(corners.size());
    for (size_t k = 0; k < corners.size(); ++k)
      windows[k] = std::clamp(static_cast<int>(std::lround(options.window_factor * local[k])), options.min_half_window,
                              options.max_half_window);
    for (int w = options.min_half_window; w <= options.max_half_window; ++w) {
      std::vector<cv::Point2f> group;
      for (size_t k = 0; k < corners.size(); ++k)
        if (windows[k] == w) group.push_back(corners[k]);
      if (group.empty()) continue;
      cv::cornerSubPix(gray, group, cv::Size(w, w), cv::Size(-1, -1), criteria);
      size_t g = 0;
      for (size_t k = 0; k < corners.size(); ++k)
        if (windows[k] == w) corners[k] = group[g++];
    }
    std::vector<int> sorted = windows;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    det.half_window = sorted[sorted.size() / 2];
    det.found = true;
    det.corners = std::move(corners);
  }
  det.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return det;
}

Result<DetectionSet> DetectBoards(const std::vector<ImagePair>& pairs, const Board& board,
                                  const DetectionOptions& options, const std::function<void(int, int)>& progress) {
  if (Violations v = board.Validate(); !v.empty()) return ViolationError("board", v);
  if (Violations v = options.Validate(); !v.empty()) return ViolationError("detection", v);
  if (pairs.empty()) return Error{"no image pairs given"};
  const int total = static_cast<int>(pairs.size() * 2);
  std::vector<BoardDetection> dets(static_cast<size_t>(total));
  std::vector<std::optional<Error>> errors(static_cast<size_t>(total));
  std::vector<cv::Size> sizes(static_cast<size_t>(total));
  std::atomic<int> next{0};
  int done = 0;
  std::mutex mutex;
  std::condition_variable cv_done;
  auto work = [&] {
    for (int i = next++; i < total; i = next++) {
      const ImagePair& p = pairs[static_cast<size_t>(i / 2)];
      const std::string& file = i % 2 == 0 ? p.left : p.right;
      auto image = ReadGrayImage(file);
      if (!image) {
        errors[static_cast<size_t>(i)] = image.error();
      } else {
        sizes[static_cast<size_t>(i)] = image->size();
        dets[static_cast<size_t>(i)] = DetectBoard(*image, board, options);
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      cv_done.notify_one();
    }
  };
  int n_threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  n_threads = std::clamp(n_threads, 1, total);
  std::vector<std::thread> workers;
  for (int t = 0; t < n_threads; ++t) workers.emplace_back(work);
  {
    std::unique_lock<std::mutex> lock(mutex);
    int reported = -1;
    while (done < total) {
      cv_done.wait(lock, [&] { return done != reported; });
      reported = done;
      if (progress) {
        lock.unlock();
        progress(reported, total);
        lock.lock();
      }
    }
  }
  for (auto& w : workers) w.join();
  if (progress) progress(total, total);

  for (const auto& e : errors)
    if (e) return *e;
  DetectionSet set;
  set.image_size = sizes[0];
  for (int i = 0; i < total; ++i) {
    const cv::Size s = sizes[static_cast<size_t>(i)];
    if (s != set.image_size) {
      const ImagePair& p = pairs[static_cast<size_t>(i / 2)];
      return Error{(i % 2 == 0 ? p.left : p.right) + ": image is " + std::to_string(s.width) + "x" +
                   std::to_string(s.height) + " but " + pairs[0].left + " is " + std::to_string(set.image_size.width) +
                   "x" + std::to_string(set.image_size.height) + "; all images must have one size"};
    }
  }
  for (size_t k = 0; k < pairs.size(); ++k)
    set.pairs.push_back({pairs[k], std::move(dets[2 * k]), std::move(dets[2 * k + 1])});
  return set;
}

std::vector<StereoView> UsableViews(const DetectionSet& set) {
  std::vector<StereoView> views;
  for (const auto& p : set.pairs)
    if (p.left.found && p.right.found)
      views.push_back({std::filesystem::path(p.files.left).filename().string() + "|" +
                           std::filesystem::path(p.files.right).filename().string(),
                       p.left.corners, p.right.corners});
  return views;
}

}  // namespace spinstrike::calib

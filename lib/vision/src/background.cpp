// The static scene of a camera: per-pixel median and spread of sampled frames.
#include <algorithm>
#include <array>
#include <string>

#include "spinstrike/vision.hpp"

namespace spinstrike {

Result<Background> MedianBackground(const std::vector<cv::Mat>& frames) {
  if (frames.empty()) return Error{"background: no frames"};
  const cv::Size size = frames.front().size();
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].type() != CV_8UC3) return Error{"background: frame " + std::to_string(i) + " is not 8-bit BGR"};
    if (frames[i].size() != size) return Error{"background: frame " + std::to_string(i) + " differs in size"};
  }
  if (frames.size() > 255) return Error{"background: at most 255 frames"};
  const int n = static_cast<int>(frames.size());
  Background b;
  b.frames = n;
  b.median.create(size, CV_8UC3);
  b.spread.create(size, CV_8UC1);
  std::vector<const std::uint8_t*> rows(frames.size());
  std::array<std::uint8_t, 255> v{};
  for (int y = 0; y < size.height; ++y) {
    for (int i = 0; i < n; ++i) rows[static_cast<size_t>(i)] = frames[static_cast<size_t>(i)].ptr<std::uint8_t>(y);
    std::uint8_t* med = b.median.ptr<std::uint8_t>(y);
    std::uint8_t* spread = b.spread.ptr<std::uint8_t>(y);
    for (int x = 0; x < size.width; ++x) {
      int widest = 0;
      for (int c = 0; c < 3; ++c) {
        const int o = 3 * x + c;
        for (int i = 0; i < n; ++i) v[static_cast<size_t>(i)] = rows[static_cast<size_t>(i)][o];
        std::sort(v.begin(), v.begin() + n);  // n <= 255, small: a sort is as fast as three selections
        med[o] = v[static_cast<size_t>(n / 2)];
        widest = std::max(widest, v[static_cast<size_t>((3 * n) / 4)] - v[static_cast<size_t>(n / 4)]);
      }
      spread[x] = static_cast<std::uint8_t>(widest);
    }
  }
  return b;
}

std::vector<long long> BackgroundSampleFrames(const DetectorOptions& config, long long n_frames) {
  const long long span = n_frames > 0 ? std::min<long long>(n_frames, config.background_span_frames)
                                      : config.background_span_frames;
  const long long k = std::min<long long>(config.background_frames, span);
  std::vector<long long> out;
  for (long long i = 0; i < k; ++i) out.push_back(k == 1 ? 0 : (i * (span - 1)) / (k - 1));
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace spinstrike

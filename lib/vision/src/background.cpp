// The static scene of a camera: per-pixel median and spread of sampled frames.
#include <algorithm>
#include <cmath>
#include <limits>
#include <array>
#include <string>

#include "spinstrike/vision.hpp"

namespace spinstrike {
namespace vision_detail {

// Ratios are binned over [1/2, 2]: 192 bins of 0.0078 (the median of the ratios, no log).
constexpr int kGainBins = 192;
constexpr double kGainLo = 0.5, kGainHi = 2.0, kBinsPerUnit = kGainBins / (kGainHi - kGainLo);

void GainGrid(const cv::Mat& frame, const cv::Mat& background, cv::Rect rect, int cell_px, int stride,
              float* out, int cols, int rows) noexcept {
  for (int cy = 0; cy < rows; ++cy) {
    for (int cx = 0; cx < cols; ++cx) {
      const int x0 = rect.x + cx * cell_px, y0 = rect.y + cy * cell_px;
      const int x1 = std::min(x0 + cell_px, rect.x + rect.width), y1 = std::min(y0 + cell_px, rect.y + rect.height);
      std::array<int, kGainBins> histogram{};
      int n = 0;
      for (int y = y0; y < y1; y += stride) {
        const std::uint8_t* f = frame.ptr<std::uint8_t>(y);
        const std::uint8_t* b = background.ptr<std::uint8_t>(y);
        for (int x = x0; x < x1; x += stride) {
          const int fs = f[3 * x] + f[3 * x + 1] + f[3 * x + 2], bs = b[3 * x] + b[3 * x + 1] + b[3 * x + 2];
          if (bs < 60 || fs == 0) continue;  // dark: the ratio is noise
          // Clipped (a lamp, a screen): the ratio says nothing about the light.
          if (std::max({f[3 * x], f[3 * x + 1], f[3 * x + 2], b[3 * x], b[3 * x + 1], b[3 * x + 2]}) >= 250) continue;
          const int bin = static_cast<int>((static_cast<float>(fs) / static_cast<float>(bs) - kGainLo) * kBinsPerUnit);
          if (bin < 0 || bin >= kGainBins) continue;
          ++histogram[static_cast<size_t>(bin)];
          ++n;
        }
      }
      float gain = std::numeric_limits<float>::quiet_NaN();  // filled from the neighbours below
      if (n >= 8) {
        int below = 0, bin = 0;
        while (bin < kGainBins - 1 && below + histogram[static_cast<size_t>(bin)] <= n / 2)
          below += histogram[static_cast<size_t>(bin++)];
        // Interpolated inside the median's bin.
        const double within = (n / 2.0 - below) / std::max(histogram[static_cast<size_t>(bin)], 1);
        gain = static_cast<float>(kGainLo + (bin + within) / kBinsPerUnit);
      }
      out[cy * cols + cx] = gain;
    }
  }
  // A cell without usable pixels (dark, clipped) takes the mean of its measured neighbours,
  // repeatedly, so the light stays smooth across it; with no measured cell at all, 1.
  bool any = false;
  for (int i = 0; i < cols * rows; ++i) any = any || !std::isnan(out[i]);
  if (!any) {
    std::fill(out, out + cols * rows, 1.0f);
    return;
  }
  for (bool missing = true; missing;) {
    missing = false;
    for (int cy = 0; cy < rows; ++cy)
      for (int cx = 0; cx < cols; ++cx) {
        float& g = out[cy * cols + cx];
        if (!std::isnan(g)) continue;
        float sum = 0.0f;
        int k = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = cx + dx, y = cy + dy;
            if ((dx || dy) && x >= 0 && y >= 0 && x < cols && y < rows && !std::isnan(out[y * cols + x]) &&
                out[y * cols + x] > 0.0f) {
              sum += out[y * cols + x];
              ++k;
            }
          }
        if (k > 0) {
          g = -sum / k;  // negative: filled in this pass, not yet a neighbour's source
        } else {
          missing = true;
        }
      }
    for (int i = 0; i < cols * rows; ++i)
      if (out[i] < 0.0f) out[i] = -out[i];
  }
}

}  // namespace vision_detail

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
  std::array<double, 255> v{}, inverse_gain{};
  // Two passes: the median of the frames as they are; then each frame's brightness against
  // it (a gain grid, as the detector estimates it per frame: auto exposure, clouds, mains
  // flicker) is divided out, and the median and spread are taken again. The spread is then
  // what a pixel does at constant light.
  std::vector<std::vector<float>> gains(frames.size());
  const int cell = vision_detail::kGainCellPx;
  const int cols = (size.width + cell - 1) / cell, grid_rows = (size.height + cell - 1) / cell;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1)
      for (int i = 0; i < n; ++i) {
        gains[static_cast<size_t>(i)].resize(static_cast<size_t>(cols * grid_rows));
        vision_detail::GainGrid(frames[static_cast<size_t>(i)], b.median, cv::Rect({0, 0}, size), cell, 2,
                                gains[static_cast<size_t>(i)].data(), cols, grid_rows);
      }
    for (int y = 0; y < size.height; ++y) {
      for (int i = 0; i < n; ++i) rows[static_cast<size_t>(i)] = frames[static_cast<size_t>(i)].ptr<std::uint8_t>(y);
      std::uint8_t* med = b.median.ptr<std::uint8_t>(y);
      std::uint8_t* spread = b.spread.ptr<std::uint8_t>(y);
      for (int x = 0; x < size.width; ++x) {
        for (int i = 0; i < n; ++i)
          inverse_gain[static_cast<size_t>(i)] =
              pass == 0 ? 1.0 : 1.0 / vision_detail::GainAt(gains[static_cast<size_t>(i)].data(), cols, grid_rows, cell, x, y);
        int widest = 0;
        for (int c = 0; c < 3; ++c) {
          const int o = 3 * x + c;
          for (int i = 0; i < n; ++i)
            v[static_cast<size_t>(i)] = rows[static_cast<size_t>(i)][o] * inverse_gain[static_cast<size_t>(i)];
          std::sort(v.begin(), v.begin() + n);  // n <= 255, small: a sort is as fast as three selections
          med[o] = cv::saturate_cast<std::uint8_t>(v[static_cast<size_t>(n / 2)]);
          widest = std::max(widest, static_cast<int>(std::lround(v[static_cast<size_t>((3 * n) / 4)] -
                                                                  v[static_cast<size_t>(n / 4)])));
        }
        spread[x] = cv::saturate_cast<std::uint8_t>(widest);
      }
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

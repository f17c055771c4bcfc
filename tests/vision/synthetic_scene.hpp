// Synthetic camera frames with a known ball, for the detector's tests and benchmark: an
// orange disc with an exactly anti-aliased edge and optional linear motion blur, over a
// textured dark-blue table with white lines, plus Gaussian noise. The detector never sees
// the truth this returns. Pixel (i, j) covers [i - 0.5, i + 0.5] x [j - 0.5, j + 0.5].
#pragma once

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace spinstrike::synthetic {

struct Ball {
  double u_px = 0, v_px = 0;    // centre at mid-exposure
  double radius_px = 6;
  double blur_du_px = 0, blur_dv_px = 0;  // motion of the centre during the exposure
  cv::Vec3d bgr{20, 110, 240};  // orange
  double shading = 0.0;         // brightness falls by this fraction from top to bottom
};

// A dark-blue table: smooth texture, fine grain and white lines (anti-aliased).
inline cv::Mat TableBackground(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat coarse(std::max(size.height / 32, 2), std::max(size.width / 32, 2), CV_32FC1);
  rng.fill(coarse, cv::RNG::NORMAL, 0.0, 10.0);
  cv::Mat smooth;
  cv::resize(coarse, smooth, size, 0, 0, cv::INTER_CUBIC);
  cv::Mat grain(size, CV_32FC1);
  rng.fill(grain, cv::RNG::NORMAL, 0.0, 4.0);
  cv::Mat img(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const float t = smooth.at<float>(y, x) + grain.at<float>(y, x);
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(105 + t), cv::saturate_cast<uchar>(55 + 0.6 * t),
                                          cv::saturate_cast<uchar>(25 + 0.4 * t));
    }
  }
  const cv::Scalar white(235, 235, 235);
  const int w = size.width, h = size.height;
  cv::line(img, {0, h / 2}, {w - 1, h / 2 + h / 40}, white, 4, cv::LINE_AA);       // centre line
  cv::line(img, {w / 3, 0}, {w / 3 + w / 20, h - 1}, white, 5, cv::LINE_AA);       // side line
  cv::line(img, {0, h / 5}, {w - 1, h / 6}, white, 3, cv::LINE_AA);                // end line
  cv::line(img, {2 * w / 3, 0}, {2 * w / 3 - w / 25, h - 1}, white, 3, cv::LINE_AA);
  return img;
}

// Blends the ball into img by its exact coverage (6x6 sub-pixel samples, 24 time samples
// over the exposure when blurred).
inline void DrawBall(cv::Mat& img, const Ball& b) {
  const double half_blur = 0.5 * std::hypot(b.blur_du_px, b.blur_dv_px);
  const double reach = b.radius_px + half_blur + 2.0;
  const int x0 = std::max(0, static_cast<int>(std::floor(b.u_px - reach)));
  const int x1 = std::min(img.cols - 1, static_cast<int>(std::ceil(b.u_px + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(b.v_px - reach)));
  const int y1 = std::min(img.rows - 1, static_cast<int>(std::ceil(b.v_px + reach)));
  const int ns = 6, nt = (half_blur > 0) ? 24 : 1;
  const double r2 = b.radius_px * b.radius_px;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      int inside = 0;
      for (int it = 0; it < nt; ++it) {
        const double tt = nt == 1 ? 0.0 : (it + 0.5) / nt - 0.5;
        const double cu = b.u_px + tt * b.blur_du_px, cv_ = b.v_px + tt * b.blur_dv_px;
        for (int sy = 0; sy < ns; ++sy) {
          const double py = y - 0.5 + (sy + 0.5) / ns - cv_;
          for (int sx = 0; sx < ns; ++sx) {
            const double px = x - 0.5 + (sx + 0.5) / ns - cu;
            inside += px * px + py * py <= r2;
          }
        }
      }
      if (!inside) continue;
      const double a = static_cast<double>(inside) / (ns * ns * nt);
      const double shade = 1.0 - b.shading * std::clamp((y - b.v_px) / (2.0 * b.radius_px) + 0.5, 0.0, 1.0);
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>((1 - a) * p[c] + a * b.bgr[c] * shade);
    }
  }
}

// Adds zero-mean Gaussian noise of sd grey levels to every channel.
inline void AddNoise(cv::Mat& img, double sd, cv::RNG& rng) {
  if (sd <= 0) return;
  cv::Mat f;
  img.convertTo(f, CV_32FC3);
  cv::Mat n(img.size(), CV_32FC3);
  rng.fill(n, cv::RNG::NORMAL, 0.0, sd);
  f += n;
  f.convertTo(img, CV_8UC3);
}

// An orange polygon (not a ball), anti-aliased.
inline void DrawOrangePolygon(cv::Mat& img, const std::vector<cv::Point2d>& corners) {
  std::vector<cv::Point> pts;
  for (const auto& c : corners) pts.emplace_back(cvRound(c.x * 16), cvRound(c.y * 16));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(20, 110, 240), cv::LINE_AA, 4);
}

// A frame: the table background plus balls, then noise.
inline cv::Mat Frame(const cv::Mat& background, const std::vector<Ball>& balls, double noise_sd, cv::RNG& rng) {
  cv::Mat img = background.clone();
  for (const Ball& b : balls) DrawBall(img, b);
  AddNoise(img, noise_sd, rng);
  return img;
}

}  // namespace spinstrike::synthetic

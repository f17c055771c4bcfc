// The ball detector on footage it was not made for (issue "The ball detector on footage it
// was not made for"): balls composited onto the bundled real camera backgrounds
// (data/real/lfg-launcher/backgrounds: a lab with desks, cables, a red table edge; real
// sensor noise; JPEG), a CLI that prints the figures per kind of ball.
//
//   build/bench/detector_footage_study [--frames N] [--detector detector.yml] [--seed S] [--quality Q]
//
// Each frame: one of the three backgrounds, a ball of radius 4-12 px (orange or white, both
// legal), Lambertian-shaded under a light from above, swept along a motion-blur streak of
// 0-3 radii at a random angle, composited at a random place (8 px supersampling), light
// sensor noise (sd 2 grey levels), then JPEG at quality 85 (OpenCV's encoder: 4:2:0 chroma
// subsampling). As many ball-free frames (noise and JPEG only) count false detections. The
// true centre is the middle of the streak (the detector's mid-exposure centre). Full-frame
// search only (no tracking window): the hardest case, the first frame of a throw.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "spinstrike/vision.hpp"

namespace spinstrike {
namespace {

struct Ball {
  double u = 0, v = 0, r = 0, streak = 0, angle = 0;
  bool white = false;
};

// Composites a shaded ball swept along its streak onto bgr (CV_8UC3), in place.
void DrawBall(cv::Mat& bgr, const Ball& b) {
  const cv::Vec3d colour = b.white ? cv::Vec3d(228, 232, 235) : cv::Vec3d(20, 110, 250);
  const double ca = std::cos(b.angle), sa = std::sin(b.angle);
  const int ss = 8, sweep = 9;
  const double reach = b.r + 0.5 * b.streak + 2;
  for (int y = std::max(0, static_cast<int>(b.v - reach)); y <= std::min(bgr.rows - 1, static_cast<int>(b.v + reach)); ++y)
    for (int x = std::max(0, static_cast<int>(b.u - reach)); x <= std::min(bgr.cols - 1, static_cast<int>(b.u + reach));
         ++x) {
      double cover = 0;
      cv::Vec3d lit(0, 0, 0);
      for (int k = 0; k < sweep; ++k) {
        const double s = b.streak * ((k + 0.5) / sweep - 0.5);
        const double cu = b.u + s * ca, cv_ = b.v + s * sa;
        for (int i = 0; i < ss; ++i)
          for (int j = 0; j < ss; ++j) {
            const double px = x + (i + 0.5) / ss - 0.5, py = y + (j + 0.5) / ss - 0.5;
            const double dx = (px - cu) / b.r, dy = (py - cv_) / b.r, d2 = dx * dx + dy * dy;
            if (d2 > 1) continue;
            // Normal (dx, dy, sqrt(1 - d2)); light from above and in front: (0, -0.6, 0.8).
            const double shade = std::max(0.0, -0.6 * dy + 0.8 * std::sqrt(1 - d2));
            lit += colour * (0.35 + 0.65 * shade);
            cover += 1;
          }
      }
      if (cover == 0) continue;
      const double n = static_cast<double>(ss * ss * sweep), a = cover / n;
      cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c)
        p[c] = cv::saturate_cast<uchar>((1 - a) * p[c] + lit[c] / n);
    }
}

cv::Mat Jpeg(const cv::Mat& bgr, int quality) {
  std::vector<uchar> buf;
  cv::imencode(".jpg", bgr, buf, {cv::IMWRITE_JPEG_QUALITY, quality});
  return cv::imdecode(buf, cv::IMREAD_COLOR);
}

struct Cell {
  int frames = 0, found = 0, within_1px = 0;
  std::vector<double> err;
};

int Run(int argc, char** argv) {
  int frames = 600, quality = 85;
  unsigned seed = 1;
  std::string detector_path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") frames = std::atoi(argv[i + 1]);
    else if (a == "--detector") detector_path = argv[i + 1];
    else if (a == "--seed") seed = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (a == "--quality") quality = std::atoi(argv[i + 1]);
    else {
      std::cerr << "usage: detector_footage_study [--frames N] [--detector detector.yml] [--seed S] [--quality Q]\n";
      return 2;
    }
  }
  DetectorOptions options;
  if (!detector_path.empty()) {
    auto o = LoadDetectorOptions(detector_path);
    if (!o) {
      std::cerr << o.error().message << "\n";
      return 1;
    }
    options = *o;
  }
  std::vector<cv::Mat> backgrounds;
  for (const char* serial : {"22276209", "22276213", "22276216"}) {
    const std::string path = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/lfg-launcher/backgrounds/" + serial + ".jpg";
    cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
    if (m.empty()) {
      std::cerr << path << ": cannot read\n";
      return 1;
    }
    backgrounds.push_back(m);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> noise(0, 2);
  auto noisy_jpeg = [&](cv::Mat img) {
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
        const double n = noise(rng);
        for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(p[c] + n);
      }
    return Jpeg(img, quality);
  };
  // With a background model: each camera's background learned as the extraction does, the
  // median of frames of the footage (here ball-free frames with their own noise and JPEG).
  std::vector<Background> learned;
  if (options.background_model != BackgroundModel::kNone) {
    for (const cv::Mat& bg : backgrounds) {
      std::vector<cv::Mat> frames_bg;
      for (int i = 0; i < options.background_frames; ++i) frames_bg.push_back(noisy_jpeg(bg.clone()));
      learned.push_back(MedianBackground(frames_bg).value());
    }
  }
  std::vector<BallDetector> detectors(backgrounds.size(), BallDetector(options));
  for (size_t i = 0; i < learned.size(); ++i) detectors[i].SetBackground(learned[i]);
  std::map<std::string, Cell> cells;
  int false_detections = 0;
  for (int f = 0; f < frames; ++f) {
    const cv::Mat& bg = backgrounds[static_cast<size_t>(f) % backgrounds.size()];
    BallDetector& detector = detectors[static_cast<size_t>(f) % backgrounds.size()];
    Ball b;
    b.r = 4 + 8 * U(rng);
    b.white = U(rng) < 0.5;
    b.streak = 3 * b.r * U(rng);
    b.angle = 2 * M_PI * U(rng);
    b.u = 40 + (bg.cols - 80) * U(rng);
    b.v = 40 + (bg.rows - 80) * U(rng);
    for (bool with_ball : {true, false}) {
      cv::Mat img = bg.clone();
      if (with_ball) DrawBall(img, b);
      const Detection d = detector.DetectFullFrame(noisy_jpeg(img));
      if (!with_ball) {
        false_detections += d.found;
        continue;
      }
      const std::string key = std::string(b.white ? "white" : "orange") + (b.r < 6 ? " 4-6 px" : b.r < 9 ? " 6-9 px" : " 9-12 px");
      for (const std::string& k : {key, std::string(b.white ? "white" : "orange") + " all", std::string("all")}) {
        Cell& c = cells[k];
        ++c.frames;
        if (!d.found) continue;
        ++c.found;
        const double e = std::hypot(d.u_px - b.u, d.v_px - b.v);
        c.err.push_back(e);
        c.within_1px += e <= 1.0;
      }
    }
  }
  std::printf("detector_footage_study: %d frames with a ball, %d without, JPEG quality %d, detector %s\n\n", frames,
              frames, quality, detector_path.empty() ? "built-in defaults" : detector_path.c_str());
  std::printf("| ball | frames | found | within 1 px | median error (px) | p90 error (px) |\n|---|---|---|---|---|---|\n");
  for (auto& [k, c] : cells) {
    std::sort(c.err.begin(), c.err.end());
    auto q = [&c](double p) { return c.err.empty() ? NAN : c.err[static_cast<size_t>(p * (c.err.size() - 1))]; };
    std::printf("| %s | %d | %.1f %% | %.1f %% | %.2f | %.2f |\n", k.c_str(), c.frames, 100.0 * c.found / c.frames,
                100.0 * c.within_1px / c.frames, q(0.5), q(0.9));
  }
  std::printf("\nfalse detections in ball-free frames: %d of %d (%.2f %%)\n", false_detections, frames,
              100.0 * false_detections / frames);
  return 0;
}

}  // namespace
}  // namespace spinstrike

int main(int argc, char** argv) { return spinstrike::Run(argc, argv); }

// Synthetic stereo chessboard views with known truth, shared by the calib tests and the
// benchmark: a rig, random board poses that keep every corner inside both images, corners
// projected with cv::projectPoints plus Gaussian pixel noise.
#pragma once

#include <opencv2/calib3d.hpp>
#include <random>
#include <string>
#include <vector>

#include "spinstrike/calib.hpp"

namespace spinstrike::calib::synth {

struct SyntheticRig {
  cv::Size size{1280, 800};
  cv::Matx33d K1{1000.0, 0, 640.0, 0, 1002.0, 400.0, 0, 0, 1};
  cv::Matx33d K2{990.0, 0, 630.0, 0, 991.0, 405.0, 0, 0, 1};
  std::vector<double> D1{-0.25, 0.08, 0.0005, -0.0003, -0.01};
  std::vector<double> D2{-0.22, 0.06, -0.0004, 0.0002, 0.005};
  cv::Matx33d R;  // right_from_left
  cv::Vec3d T;    // cm
  SyntheticRig() {
    cv::Rodrigues(cv::Vec3d(0.004, -0.05, 0.008), R);  // ~3 deg toe-in
    const cv::Vec3d centre(20.0, 0.3, -0.5);             // right camera centre in the left frame
    T = -(R * centre);
  }
};

struct SyntheticSet {
  std::vector<StereoView> views;
  std::vector<cv::Vec3d> rvecs, tvecs;  // cam_left_from_board truth
};

inline cv::Mat ToMat(const std::vector<double>& d) { return cv::Mat(d, true).reshape(1, 1); }

// `count` views of `board` (cm), noise sigma `noise_px`, seeded.
inline SyntheticSet MakeViews(const SyntheticRig& rig, const Board& board, int count, double noise_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_px);
  const auto object = board.ObjectPoints();
  const cv::Point3d centre(0.5 * (board.cols - 1) * board.square_cm, 0.5 * (board.rows - 1) * board.square_cm, 0.0);
  SyntheticSet set;
  int attempts = 0;
  while (static_cast<int>(set.views.size()) < count && attempts++ < 100000) {
    const double dist = 70.0 + 40.0 * (0.5 + 0.5 * uni(rng));
    const cv::Vec3d tilt(0.8 * uni(rng), 0.8 * uni(rng), 0.3 * uni(rng));
    cv::Matx33d Rb;
    cv::Rodrigues(tilt, Rb);
    // Board centre somewhere in front of the rig midpoint.
    const cv::Vec3d where(10.0 + 0.45 * dist * uni(rng), 0.3 * dist * uni(rng), dist);
    const cv::Vec3d t = where - Rb * cv::Vec3d(centre.x, centre.y, 0.0);
    cv::Vec3d rvec;
    cv::Rodrigues(Rb, rvec);
    cv::Matx33d Rr = rig.R * Rb;
    cv::Vec3d tr = rig.R * t + rig.T, rvec_r;
    cv::Rodrigues(Rr, rvec_r);
    std::vector<cv::Point2f> l, r;
    cv::projectPoints(object, rvec, t, rig.K1, ToMat(rig.D1), l);
    cv::projectPoints(object, rvec_r, tr, rig.K2, ToMat(rig.D2), r);
    bool inside = true;
    for (const auto* pts : {&l, &r})
      for (const auto& p : *pts)
        inside = inside && p.x > 10 && p.y > 10 && p.x < rig.size.width - 10 && p.y < rig.size.height - 10;
    if (!inside) continue;
    for (auto* pts : {&l, &r})
      for (auto& p : *pts) p += cv::Point2f(static_cast<float>(noise(rng)), static_cast<float>(noise(rng)));
    set.views.push_back({"view" + std::to_string(set.views.size() + 1), l, r});
    set.rvecs.push_back(rvec);
    set.tvecs.push_back(t);
  }
  return set;
}

}  // namespace spinstrike::calib::synth

// stereo.yml's OpenCV matrices as the triangulation's Eigen geometry (spinstrike_params).
#include <cmath>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

// A single-channel matrix of rows x cols (or of `total` values in any vector shape when
// rows < 0), as CV_64F; empty on a shape mismatch. The values (finite, positive focal
// lengths, ...) are StereoTriangulator::Create's to check.
cv::Mat Doubles(const cv::Mat& m, int rows, int cols) {
  if (m.empty() || m.channels() != 1) return {};
  cv::Mat d;
  m.convertTo(d, CV_64F);
  if (rows < 0) {
    if (d.rows != 1 && d.cols != 1) return {};
    if (static_cast<int>(d.total()) != cols) return {};
    d = d.reshape(1, cols);
  } else if (d.rows != rows || d.cols != cols) {
    return {};
  }
  return d;
}

Eigen::Matrix3d ToMatrix3(const cv::Mat& d) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = d.at<double>(i, j);
  return m;
}

Eigen::Vector3d ToVector3(const cv::Mat& d) { return {d.at<double>(0), d.at<double>(1), d.at<double>(2)}; }

// A distortion vector: empty, or a row/column of any length (LensModel checks the count).
Result<std::vector<double>> Distortion(const cv::Mat& D, const std::string& name) {
  if (D.empty()) return std::vector<double>{};
  if (D.channels() != 1 || (D.rows != 1 && D.cols != 1))
    return Error{"stereo calibration: " + name + ": expected a row of 4, 5, 8, 12 or 14 distortion coefficients, got " +
                 std::to_string(D.rows) + "x" + std::to_string(D.cols) + "x" + std::to_string(D.channels())};
  cv::Mat d;
  D.convertTo(d, CV_64F);
  std::vector<double> out(d.total());
  for (size_t i = 0; i < out.size(); ++i) out[i] = d.at<double>(static_cast<int>(i));
  return out;
}

}  // namespace

Result<StereoGeometry> ToStereoGeometry(const StereoCalibration& c) {
  if (c.K1.empty() || c.K2.empty() || c.R.empty() || c.T.empty() || c.R_world.empty() || c.t_world_cm.empty())
    return Error{"stereo calibration: K1, K2, R, T, R_world and t_world_cm are required"};
  const cv::Mat K1 = Doubles(c.K1, 3, 3), K2 = Doubles(c.K2, 3, 3);
  if (K1.empty()) return Error{"stereo calibration: K1: expected a 3x3 camera matrix"};
  if (K2.empty()) return Error{"stereo calibration: K2: expected a 3x3 camera matrix"};
  const cv::Mat R = Doubles(c.R, 3, 3), T = Doubles(c.T, -1, 3), Rw = Doubles(c.R_world, 3, 3),
                tw = Doubles(c.t_world_cm, -1, 3);
  if (R.empty()) return Error{"stereo calibration: R: expected a 3x3 matrix"};
  if (T.empty()) return Error{"stereo calibration: T: expected 3 values"};
  if (Rw.empty()) return Error{"stereo calibration: R_world: expected a 3x3 matrix"};
  if (tw.empty()) return Error{"stereo calibration: t_world_cm: expected 3 values"};
  auto d1 = Distortion(c.D1, "D1");
  if (!d1) return d1.error();
  auto d2 = Distortion(c.D2, "D2");
  if (!d2) return d2.error();
  StereoGeometry g;
  g.K1 = ToMatrix3(K1);
  g.K2 = ToMatrix3(K2);
  g.D1 = *d1;
  g.D2 = *d2;
  g.right_from_left.linear() = ToMatrix3(R);
  g.right_from_left.translation() = ToVector3(T);
  g.world_from_left.linear() = ToMatrix3(Rw);
  g.world_from_left.translation() = ToVector3(tw);
  g.image_width = c.image_width;
  g.image_height = c.image_height;
  return g;
}

Result<StereoTriangulator> MakeStereoTriangulator(const StereoCalibration& calib, const TriangulationOptions& options) {
  auto g = ToStereoGeometry(calib);
  if (!g) return g.error();
  return StereoTriangulator::Create(*g, options);
}

}  // namespace spinstrike

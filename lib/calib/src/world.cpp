// The world (table) frame from a board lying face up on the table.
#include <opencv2/calib3d.hpp>

#include "model.hpp"
#include "refine.hpp"
#include "spinstrike/calib.hpp"

namespace spinstrike::calib {
namespace {

cv::Matx33d Rot(const double* aa) {
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(aa[0], aa[1], aa[2]), R);
  return R;
}

// Corner order maps of the four orderings of a cols x rows grid that keep rows as rows:
// identity, mirrored columns, mirrored rows, both (= 180 deg).
std::vector<std::vector<int>> Orderings(int cols, int rows) {
  std::vector<std::vector<int>> maps(4, std::vector<int>(static_cast<size_t>(cols * rows)));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const size_t k = static_cast<size_t>(r * cols + c);
      maps[0][k] = r * cols + c;
      maps[1][k] = r * cols + (cols - 1 - c);
      maps[2][k] = (rows - 1 - r) * cols + c;
      maps[3][k] = (rows - 1 - r) * cols + (cols - 1 - c);
    }
  return maps;
}

std::vector<cv::Point2f> Apply(const std::vector<cv::Point2f>& c, const std::vector<int>& map) {
  std::vector<cv::Point2f> out(c.size());
  for (size_t k = 0; k < c.size(); ++k) out[k] = c[static_cast<size_t>(map[k])];
  return out;
}

}  // namespace

Status SetWorldFrame(StereoCalibration& calib, const Board& board, std::vector<cv::Point2f> left,
                     std::vector<cv::Point2f> right, const WorldBoard& placement, double* residual_rms_px) {
  const auto object = board.ObjectPoints();
  if (left.size() != object.size() || right.size() != object.size())
    return Error{"world board: expected " + std::to_string(object.size()) + " corners in each image"};
  const cv::Matx33d K1(calib.K1), K2(calib.K2), R(calib.R);
  const cv::Vec3d T(calib.T.reshape(1, 3));
  const cv::Mat D1 = calib.D1.reshape(1, 1), D2 = calib.D2.reshape(1, 1);
  const auto maps = Orderings(board.cols, board.rows);

  // 1. Left order: board z toward the camera, board +x rightward in the left image.
  int chosen = -1;
  cv::Vec3d rl, tl;
  for (size_t m = 0; m < maps.size() && chosen < 0; ++m) {
    cv::Vec3d r, t;
    const auto l = Apply(left, maps[m]);
    cv::solvePnP(object, l, K1, D1, r, t);
    const cv::Matx33d Rb = Rot(r.val);
    const cv::Vec3d z(Rb(0, 2), Rb(1, 2), Rb(2, 2));
    const bool toward_camera = z.dot(t) < 0.0;
    const bool rightward = l[1].x > l[0].x;
    if (toward_camera && rightward) chosen = static_cast<int>(m), rl = r, tl = t;
  }
  if (chosen < 0) return Error{"world board: no corner order has the board facing the left camera"};
  left = Apply(left, maps[static_cast<size_t>(chosen)]);
  if (tl[2] <= 0.0) return Error{"world board: the board is behind the left camera"};

  // 2. Right order: the one whose pose agrees with the left pose through R, T.
  const cv::Matx33d Rr_pred = R * Rot(rl.val);
  double best = 1e9;
  std::vector<cv::Point2f> right_best;
  for (const auto& map : maps) {
    cv::Vec3d r, t;
    const auto rr = Apply(right, map);
    cv::solvePnP(object, rr, K2, D2, r, t);
    cv::Vec3d d;
    cv::Rodrigues(Rot(r.val) * Rr_pred.t(), d);
    if (cv::norm(d) < best) best = cv::norm(d), right_best = rr;
  }
  if (RadToDeg(best) > 10.0) return Error{"world board: the right image's board pose disagrees with the left's"};

  // 3. One pose from both images with the calibration fixed.
  internal::RigParams p;
  const cv::Mat K[2] = {calib.K1, calib.K2};
  const cv::Mat D[2] = {D1, D2};
  for (int c = 0; c < 2; ++c) {
    p.intr[c] = {K[c].at<double>(0, 0), K[c].at<double>(1, 1), K[c].at<double>(0, 2), K[c].at<double>(1, 2)};
    p.dist[c].assign(D[c].ptr<double>(), D[c].ptr<double>() + D[c].cols);
  }
  if (p.dist[0].size() != p.dist[1].size() || (p.dist[0].size() != 5 && p.dist[0].size() != 8))
    return Error{"world board: expected the same 5- or 8-coefficient model in both cameras"};
  cv::Vec3d rig_r;
  cv::Rodrigues(R, rig_r);
  p.right_from_left = {rig_r[0], rig_r[1], rig_r[2], T[0], T[1], T[2]};
  p.left_from_board = {{rl[0], rl[1], rl[2], tl[0], tl[1], tl[2]}};
  const std::vector<StereoView> view = {{"world", left, right_best}};
  internal::RefineSettings s;
  s.fix_cameras = true;
  internal::RefineRig(view, object, p, s, nullptr);
  if (residual_rms_px) {
    std::vector<cv::Point2d> l, r;
    internal::ViewResiduals(view[0], object, p, 0, &l, &r);
    double sum = 0.0;
    for (const auto& e : l) sum += e.dot(e);
    for (const auto& e : r) sum += e.dot(e);
    *residual_rms_px = std::sqrt(sum / static_cast<double>(l.size() + r.size()));
  }

  // 4. world_from_cam_left = world_from_board * (cam_left_from_board)^-1.
  const cv::Matx33d R_cb = Rot(p.left_from_board[0].data());
  const cv::Vec3d t_cb(p.left_from_board[0][3], p.left_from_board[0][4], p.left_from_board[0][5]);
  const double a = DegToRad(placement.yaw_deg);
  const cv::Matx33d R_wb(std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1);
  const cv::Vec3d t_wb(placement.origin_x_cm, placement.origin_y_cm, 0.0);
  const cv::Matx33d R_wc = R_wb * R_cb.t();
  const cv::Vec3d t_wc = t_wb - R_wc * t_cb;
  calib.R_world = cv::Mat(R_wc).clone();
  calib.t_world_cm = cv::Mat(t_wc).clone();
  return {};
}

}  // namespace spinstrike::calib

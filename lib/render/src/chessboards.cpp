// Chessboard stereo pairs at random plausible poses, with their true calibration and corners.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>

#include "spinstrike/render.hpp"

namespace spinstrike {
namespace {

cv::Mat ToMat(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

cv::Mat CornersMat(const std::vector<cv::Point2d>& pts) {
  cv::Mat m(static_cast<int>(pts.size()), 2, CV_64F);
  for (int i = 0; i < m.rows; ++i) {
    m.at<double>(i, 0) = pts[static_cast<size_t>(i)].x;
    m.at<double>(i, 1) = pts[static_cast<size_t>(i)].y;
  }
  return m;
}

std::string Numbered(const char* stem, int i) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%02d.png", stem, i);
  return buf;
}

Status WritePng(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3})) return Error{path + ": PNG encoding failed"};
  return WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

// The board's outline (with its white border) sampled along its edges, board frame cm.
std::vector<Eigen::Vector3d> Outline(const ChessboardSpec& b) {
  const double x0 = -b.square_cm - b.border(), x1 = b.cols * b.square_cm + b.border();
  const double y0 = -b.square_cm - b.border(), y1 = b.rows * b.square_cm + b.border();
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= 8; ++k) {
    const double f = k / 8.0;
    pts.emplace_back(x0 + f * (x1 - x0), y0, 0);
    pts.emplace_back(x0 + f * (x1 - x0), y1, 0);
    pts.emplace_back(x0, y0 + f * (y1 - y0), 0);
    pts.emplace_back(x1, y0 + f * (y1 - y0), 0);
  }
  return pts;
}

// Whole board inside the image with a margin, its printed side toward the camera at less
// than 75 deg; returns the bounding-box width fraction or a negative number.
double SeenWhole(const PinholeCamera& cam, const ChessboardSpec& b, const Eigen::Isometry3d& world_from_board) {
  const Eigen::Isometry3d cam_from_board =
      Eigen::Translation3d(cam.t_cam_from_world_cm) * Eigen::Isometry3d(cam.R_cam_from_world) * world_from_board;
  const Eigen::Vector3d normal = cam_from_board.linear().col(2);          // into the board
  const Eigen::Vector3d to_board = cam_from_board.translation().normalized();
  if (normal.dot(to_board) < std::cos(DegToRad(75.0))) return -1;
  const double margin = 8.0;
  double u_min = 1e300, u_max = -1e300;
  for (const Eigen::Vector3d& p : Outline(b)) {
    const Eigen::Vector3d pc = cam_from_board * p;
    if (pc.z() < 10.0 || std::hypot(pc.x(), pc.y()) > 1.2 * pc.z()) return -1;
    const Eigen::Vector2d uv = cam.ProjectCamera(pc);
    if (uv.x() < margin || uv.y() < margin || uv.x() > cam.width - 1 - margin || uv.y() > cam.height - 1 - margin)
      return -1;
    u_min = std::min(u_min, uv.x());
    u_max = std::max(u_max, uv.x());
  }
  return (u_max - u_min) / cam.width;
}

Eigen::Vector3d CameraCentre(const PinholeCamera& c) { return -c.R_cam_from_world.transpose() * c.t_cam_from_world_cm; }

void WritePose(cv::FileStorage& fs, const std::string& prefix, const Eigen::Isometry3d& T) {
  fs << "R_" + prefix << ToMat(T.linear());
  fs << "t_" + prefix + "_cm" << ToMat(T.translation());
}

}  // namespace

std::vector<Eigen::Vector3d> ChessboardSpec::Corners() const {
  std::vector<Eigen::Vector3d> c;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) c.emplace_back(i * square_cm, j * square_cm, 0.0);
  return c;
}

Violations ChessboardSpec::Validate() const {
  Violations p;
  if (cols < 2 || cols > 50) p.push_back("--board-cols: expected 2..50 inner corners");
  if (rows < 2 || rows > 50) p.push_back("--board-rows: expected 2..50 inner corners");
  if (cols == rows) p.push_back("--board-cols/--board-rows: a square board is ambiguous; use different counts");
  if (!(square_cm > 0.2 && square_cm <= 50)) p.push_back("--square-cm: expected 0.2..50 cm");
  if (!(border_cm < 0 || border_cm <= 50)) p.push_back("border_cm: expected <= 50 cm");
  return p;
}

Violations ChessboardOptions::Validate() const {
  Violations p = board.Validate();
  if (pairs < 0 || pairs > 999) p.push_back("--chessboards: expected 0..999 pairs");
  if (!(max_tilt_deg >= 0 && max_tilt_deg <= 60)) p.push_back("max_tilt_deg: expected 0..60");
  if (!(max_roll_deg >= 0 && max_roll_deg <= 45)) p.push_back("max_roll_deg: expected 0..45");
  if (!(min_fill > 0 && min_fill <= max_fill && max_fill <= 1)) p.push_back("fill: expected 0 < min <= max <= 1");
  if (supersample < 1 || supersample > 16) p.push_back("supersample: expected 1..16");
  if (!(blur_sd_px >= 0 && blur_sd_px <= 5)) p.push_back("--board-blur: expected 0..5 px");
  if (!(noise_sd >= 0 && noise_sd <= 50)) p.push_back("--render-noise: expected 0..50 grey levels");
  if (!(world_square_cm < 0 || (world_square_cm > 0.2 && world_square_cm <= 50)))
    p.push_back("--world-square-cm: expected 0.2..50 cm");
  return p;
}

std::string ChessboardSetSummary::BriefReport() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "rendered %d chessboard pairs (board width %.0f..%.0f%% of the image, tilt <= %.0f deg)",
                pairs, 100 * min_fill, 100 * max_fill, max_tilt_deg);
  return buf;
}

Result<Eigen::Isometry3d> DrawBoardPose(const StereoRig& rig, const ChessboardOptions& o, Rng& rng, double* tilt_deg) {
  const ChessboardSpec& b = o.board;
  const PinholeCamera& L = rig.left;
  const Eigen::Vector3d mid = 0.5 * (CameraCentre(rig.left) + CameraCentre(rig.right));
  const Eigen::Vector3d centre_b(0.5 * (b.cols - 1) * b.square_cm, 0.5 * (b.rows - 1) * b.square_cm, 0.0);
  const Eigen::Matrix3d world_from_left = L.R_cam_from_world.transpose();
  for (int attempt = 0; attempt < 20000; ++attempt) {
    const double fill = rng.Uniform(o.min_fill, o.max_fill);
    const double u = rng.Uniform(0.1, 0.9) * L.width, v = rng.Uniform(0.1, 0.9) * L.height;
    const double phi = rng.Uniform(0, 2 * kPi), tilt = o.max_tilt_deg * std::sqrt(rng.Uniform());
    const double roll = rng.Uniform(-o.max_roll_deg, o.max_roll_deg);
    // Distance giving that fill for a board facing the camera.
    const double dist = L.K(0, 0) * b.width_cm() / (fill * L.width);
    const Eigen::Vector3d ray =
        world_from_left * Eigen::Vector3d((u - L.K(0, 2)) / L.K(0, 0), (v - L.K(1, 2)) / L.K(1, 1), 1.0).normalized();
    const Eigen::Vector3d centre = CameraCentre(L) + dist * ray;
    const Eigen::Vector3d z = (centre - mid).normalized();
    Eigen::Vector3d x = world_from_left.col(0) - world_from_left.col(0).dot(z) * z;
    x.normalize();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d facing;
    facing << x, y, z;
    const Eigen::Vector3d axis = std::cos(phi) * x + std::sin(phi) * y;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(DegToRad(tilt), axis).toRotationMatrix() *
                              Eigen::AngleAxisd(DegToRad(roll), z).toRotationMatrix() * facing;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = centre - R * centre_b;
    const double fill_l = SeenWhole(rig.left, b, T), fill_r = SeenWhole(rig.right, b, T);
    if (fill_l < 0 || fill_r < 0) continue;
    if (std::max(fill_l, fill_r) < o.min_fill || std::min(fill_l, fill_r) > o.max_fill) continue;
    *tilt_deg = tilt;
    return T;
  }
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "chessboards: cannot place a %.0f x %.0f cm board filling %.0f..%.0f%% of the image so that both "
                "cameras see it whole; change --square-cm",
                b.width_cm(), b.height_cm(), 100 * o.min_fill, 100 * o.max_fill);
  return Error{buf};
}

Eigen::Isometry3d WorldBoardPose(const ChessboardSpec& b) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R << Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(-0.5 * (b.cols - 1) * b.square_cm, 70.0 + 0.5 * (b.rows - 1) * b.square_cm,
                                   kWorldBoardThicknessCm);
  return T;
}

ChessboardPair RenderChessboardPair(const CameraRenderer& left, const CameraRenderer& right, const StereoRig& rig,
                                    const ChessboardOptions& o, const Eigen::Isometry3d& world_from_board,
                                    std::uint64_t noise_seed) {
  ChessboardPair pair;
  pair.world_from_board = world_from_board;
  auto cam_from = [&](const PinholeCamera& c) {
    return Eigen::Translation3d(c.t_cam_from_world_cm) * Eigen::Isometry3d(c.R_cam_from_world) * world_from_board;
  };
  const Eigen::Isometry3d lb = cam_from(rig.left), rb = cam_from(rig.right);
  pair.left_from_board = lb;
  for (const Eigen::Vector3d& p : o.board.Corners()) {
    const Eigen::Vector2d ul = rig.left.ProjectCamera(lb * p), ur = rig.right.ProjectCamera(rb * p);
    pair.left_corners.emplace_back(ul.x(), ul.y());
    pair.right_corners.emplace_back(ur.x(), ur.y());
  }
  pair.fill = SeenWhole(rig.left, o.board, world_from_board);
  pair.left = left.RenderBoard(o.board, lb, o, noise_seed * 2 + 0);
  pair.right = right.RenderBoard(o.board, rb, o, noise_seed * 2 + 1);
  return pair;
}

Result<ChessboardSetSummary> WriteChessboardSet(const std::string& out_dir, const Scenario& scenario,
                                                const ChessboardOptions& o, const Provenance& provenance) {
  if (Violations v = o.Validate(); !v.empty()) return ViolationError("chessboard settings", v);
  const StereoRig rig = MakeRig(scenario.rig);
  RenderOptions ro;
  ro.frame_period_ms = 1e9;  // only the static scene is used
  auto left = CameraRenderer::Create(rig.left, scenario.geometry, ro);
  if (!left) return left.error();
  auto right = CameraRenderer::Create(rig.right, scenario.geometry, ro);
  if (!right) return right.error();
  Rng rng(o.seed ^ 0xC4E55B0A2D5ULL);
  std::vector<ChessboardPair> pairs;
  std::vector<double> tilts;
  for (int i = 1; i <= o.pairs; ++i) {
    double tilt = 0;
    auto pose = DrawBoardPose(rig, o, rng, &tilt);
    if (!pose) return pose.error();
    pairs.push_back(RenderChessboardPair(*left, *right, rig, o, *pose, o.seed * 1000 + static_cast<std::uint64_t>(i)));
    pairs.back().tilt_deg = tilt;
  }
  std::optional<ChessboardPair> world;
  ChessboardOptions world_options = o;
  if (o.world_square_cm > 0) world_options.board.square_cm = o.world_square_cm;
  if (o.world_board) {
    const Eigen::Isometry3d T = WorldBoardPose(world_options.board);
    if (SeenWhole(rig.left, world_options.board, T) < 0 || SeenWhole(rig.right, world_options.board, T) < 0)
      return Error{"chessboards: the world board (flat on the table, centred at x = 0, y = 70 cm) is not seen whole "
                   "by both cameras; change --world-square-cm or the rig"};
    world = RenderChessboardPair(*left, *right, rig, world_options, T, o.seed * 1000 + 999);
  }

  if (Status st = EnsureDirectory(out_dir); !st) return st.error();
  ChessboardSetSummary summary;
  std::string list = "<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\n";
  for (size_t i = 0; i < pairs.size(); ++i) {
    const int k = static_cast<int>(i) + 1;
    if (Status s = WritePng(JoinPath(out_dir, Numbered("left", k)), pairs[i].left); !s) return s.error();
    if (Status s = WritePng(JoinPath(out_dir, Numbered("right", k)), pairs[i].right); !s) return s.error();
    list += "\"" + Numbered("left", k) + "\"\n\"" + Numbered("right", k) + "\"\n";
    summary.min_fill = std::min(summary.min_fill, pairs[i].fill);
    summary.max_fill = std::max(summary.max_fill, pairs[i].fill);
    summary.max_tilt_deg = std::max(summary.max_tilt_deg, pairs[i].tilt_deg);
  }
  list += "</imagelist>\n</opencv_storage>\n";
  summary.pairs = static_cast<int>(pairs.size());
  if (world) {
    if (Status s = WritePng(JoinPath(out_dir, "world_left.png"), world->left); !s) return s.error();
    if (Status s = WritePng(JoinPath(out_dir, "world_right.png"), world->right); !s) return s.error();
  }
  if (Status s = WriteFileAtomically(JoinPath(out_dir, "stereo_calib.xml"), list); !s) return s.error();
  StereoCalibration calib = rig.ToCalibration();
  calib.provenance = provenance;
  if (Status s = SaveStereoCalibration(JoinPath(out_dir, "stereo.yml"), calib); !s) return s.error();

  auto write_pair = [&](cv::FileStorage& fs, const ChessboardPair& p, const std::string& l, const std::string& r) {
    fs << "{" << "left" << l << "right" << r;
    WritePose(fs, "left_from_board", p.left_from_board);
    cv::Mat rvec;
    cv::Rodrigues(ToMat(p.left_from_board.linear()), rvec);
    fs << "rvec_left_from_board" << rvec;
    WritePose(fs, "world_from_board", p.world_from_board);
    fs << "tilt_deg" << p.tilt_deg << "fill" << p.fill;
    fs << "left_corners" << CornersMat(p.left_corners) << "right_corners" << CornersMat(p.right_corners);
    fs << "}";
  };
  Status st = WriteParamFile(JoinPath(out_dir, "truth.yml"), kChessboardTruthFormat, kChessboardTruthVersion,
                             [&](cv::FileStorage& fs) {
    fs << "units" << "lengths cm, pixels (OpenCV convention, distorted), angles deg";
    fs << "board" << "{" << "cols" << o.board.cols << "rows" << o.board.rows << "square_cm" << o.board.square_cm
       << "border_cm" << o.board.border() << "}";
    fs << "calibration_file" << "stereo.yml";
    fs << "image_width" << calib.image_width << "image_height" << calib.image_height;
    fs << "K1" << calib.K1 << "D1" << calib.D1 << "K2" << calib.K2 << "D2" << calib.D2;
    fs << "R" << calib.R << "T" << calib.T << "R_world" << calib.R_world << "t_world_cm" << calib.t_world_cm;
    fs << "pairs" << "[";
    for (size_t i = 0; i < pairs.size(); ++i) {
      const int k = static_cast<int>(i) + 1;
      write_pair(fs, pairs[i], Numbered("left", k), Numbered("right", k));
    }
    fs << "]";
    if (world) {
      fs << "world_board_convention"
         << "board flat on the table, board x = world +X, board y = world -Y, board z = world -Z; "
            "board centre at world (0, 70, 0.2) cm (a 2 mm board on the table)";
      fs << "world_board_square_cm" << world_options.board.square_cm;
      fs << "world_board";
      write_pair(fs, *world, "world_left.png", "world_right.png");
    }
    WriteProvenance(fs, provenance);
  });
  if (!st) return st.error();
  summary.files = {JoinPath(out_dir, "stereo_calib.xml"), JoinPath(out_dir, "truth.yml"),
                   JoinPath(out_dir, "stereo.yml")};
  return summary;
}

}  // namespace spinstrike

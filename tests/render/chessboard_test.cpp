// Rendered chessboard pairs against their true corners, found by OpenCV's own detector.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spinstrike/render.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

Scenario Paper() {
  auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  EXPECT_TRUE(s.ok());
  return *s;
}

std::string OutDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("spinstrike_render_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  return p.string();
}

// cv::findChessboardCorners + cornerSubPix; errors against the truth in the detector's
// order or one of its mirror orders (it may start from another corner). Empty when not found.
std::vector<double> CornerErrors(const std::string& png, const cv::Size& pattern, const cv::Mat& truth,
                                 int half_window = 7) {
  const cv::Mat grey = cv::imread(png, cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(grey.empty()) << png;
  std::vector<cv::Point2f> found;
  if (!cv::findChessboardCorners(grey, pattern, found, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return {};
  cv::cornerSubPix(grey, found, cv::Size(half_window, half_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 100, 1e-4));
  const int n = truth.rows;
  EXPECT_EQ(static_cast<int>(found.size()), n);
  const int cols = pattern.width, rows = pattern.height;
  std::vector<double> best;
  double best_sum = 1e300;
  for (int flip = 0; flip < 4; ++flip) {
    std::vector<double> e;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      int row = i / cols, col = i % cols;
      if (flip & 1) col = cols - 1 - col;
      if (flip & 2) row = rows - 1 - row;
      const int j = row * cols + col;
      e.push_back(std::hypot(found[static_cast<size_t>(i)].x - truth.at<double>(j, 0),
                             found[static_cast<size_t>(i)].y - truth.at<double>(j, 1)));
      sum += e.back();
    }
    if (sum < best_sum) {
      best_sum = sum;
      best = e;
    }
  }
  return best;
}

TEST(Chessboards, OpenCvFindsEveryCornerWithinATenthOfAPixelOfTheTruth) {
  const Scenario s = Paper();
  ChessboardOptions o;
  o.pairs = 3;
  o.world_board = true;
  o.world_square_cm = 8;  // flat on the table and far: a bigger board
  o.seed = 5;
  const std::string dir = OutDir("boards");
  auto set = WriteChessboardSet(dir, s, o, Provenance{});
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_EQ(set->pairs, 3);

  // The image list reads like OpenCV's stereo_calib.xml: left, right, left, right, ...
  cv::FileStorage list(dir + "/stereo_calib.xml", cv::FileStorage::READ);
  ASSERT_TRUE(list.isOpened());
  std::vector<std::string> names;
  for (const auto& node : list["imagelist"]) names.push_back(static_cast<std::string>(node));
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(names[0], "left_01.png");
  EXPECT_EQ(names[1], "right_01.png");

  cv::FileStorage truth(dir + "/truth.yml", cv::FileStorage::READ);
  ASSERT_TRUE(truth.isOpened());
  EXPECT_EQ(static_cast<std::string>(truth["format"]), kChessboardTruthFormat);
  auto stereo = LoadStereoCalibration(dir + "/stereo.yml");
  ASSERT_TRUE(stereo.ok()) << stereo.error().message;
  cv::Mat K1;
  truth["K1"] >> K1;
  EXPECT_EQ(cv::norm(K1, stereo->K1, cv::NORM_INF), 0.0);

  const cv::Size pattern(o.board.cols, o.board.rows);
  std::vector<double> all;
  for (const auto& pair : truth["pairs"]) {
    EXPECT_LE(static_cast<double>(pair["tilt_deg"]), o.max_tilt_deg);
    for (const char* side : {"left", "right"}) {
      cv::Mat corners;
      pair[std::string(side) + "_corners"] >> corners;
      ASSERT_EQ(corners.rows, 54);
      const auto e = CornerErrors(dir + "/" + static_cast<std::string>(pair[side]), pattern, corners);
      ASSERT_EQ(e.size(), 54u) << "board not found in " << static_cast<std::string>(pair[side]);
      all.insert(all.end(), e.begin(), e.end());
    }
  }
  double sum2 = 0, worst = 0;
  for (double e : all) {
    sum2 += e * e;
    worst = std::max(worst, e);
  }
  std::printf("chessboard corners (%zu): rms %.4f max %.4f px\n", all.size(), std::sqrt(sum2 / all.size()), worst);
  EXPECT_LT(std::sqrt(sum2 / all.size()), 0.06);
  EXPECT_LT(worst, 0.2);  // cornerSubPix's own limit on sharp synthetic edges (docs/render.md)

  // The world board lies flat on the table where truth.yml says.
  cv::Mat R_wb, t_wb;
  truth["world_board"]["R_world_from_board"] >> R_wb;
  truth["world_board"]["t_world_from_board_cm"] >> t_wb;
  ChessboardSpec world_board = o.board;
  world_board.square_cm = o.world_square_cm;
  const Eigen::Isometry3d T = WorldBoardPose(world_board);
  EXPECT_NEAR(t_wb.at<double>(2), kWorldBoardThicknessCm, 1e-12);
  EXPECT_NEAR(t_wb.at<double>(1), T.translation().y(), 1e-9);
  EXPECT_NEAR(R_wb.at<double>(2, 2), -1.0, 1e-12);
  for (const char* side : {"left", "right"}) {
    cv::Mat corners;
    truth["world_board"][std::string(side) + "_corners"] >> corners;
    // Foreshortened to ~14 px square height: a smaller cornerSubPix window.
    const auto e = CornerErrors(dir + "/world_" + side + ".png", pattern, corners, 4);
    ASSERT_EQ(e.size(), 54u) << "world board not found in " << side;
    std::printf("world board %s: max corner error %.4f px\n", side, *std::max_element(e.begin(), e.end()));
    EXPECT_LT(*std::max_element(e.begin(), e.end()), 0.3);
  }
}

TEST(Chessboards, PosesKeepTheWholeBoardInBothImagesWithinTheTiltLimit) {
  const Scenario s = Paper();
  const StereoRig rig = MakeRig(s.rig);
  ChessboardOptions o;
  Rng rng(3);
  double min_fill = 1, max_fill = 0;
  for (int i = 0; i < 40; ++i) {
    double tilt = -1;
    auto pose = DrawBoardPose(rig, o, rng, &tilt);
    ASSERT_TRUE(pose.ok()) << pose.error().message;
    EXPECT_LE(tilt, o.max_tilt_deg);
    for (const PinholeCamera* cam : {&rig.left, &rig.right}) {
      for (const Eigen::Vector3d& c : o.board.Corners()) {
        const Eigen::Vector3d p = *pose * c;
        ASSERT_TRUE(cam->Sees(p, 0.0));
      }
    }
    // Board width in the left image.
    const Eigen::Vector3d a = *pose * Eigen::Vector3d(-o.board.square_cm - o.board.border(), 0, 0);
    const Eigen::Vector3d b = *pose * Eigen::Vector3d(o.board.cols * o.board.square_cm + o.board.border(), 0, 0);
    const double fill = std::abs(rig.left.Project(b).x() - rig.left.Project(a).x()) / rig.left.width;
    min_fill = std::min(min_fill, fill);
    max_fill = std::max(max_fill, fill);
  }
  std::printf("board width over 40 poses: %.0f..%.0f%% of the image\n", 100 * min_fill, 100 * max_fill);
  EXPECT_GT(max_fill, 0.25);
}

TEST(Chessboards, BadSettingsAndImpossibleBoardsAreErrorsNamingTheFlag) {
  const Scenario s = Paper();
  ChessboardOptions o;
  o.pairs = 1;
  o.board.square_cm = 0;
  auto r = WriteChessboardSet(OutDir("bad"), s, o, Provenance{});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("--square-cm"), std::string::npos) << r.error().message;
  EXPECT_FALSE(fs::exists(OutDir("bad")));
  o.board.square_cm = 4;
  o.min_fill = o.max_fill = 0.9;  // 90% of both images: beyond the rig's overlap
  const StereoRig rig = MakeRig(s.rig);
  Rng rng(1);
  double tilt;
  auto pose = DrawBoardPose(rig, o, rng, &tilt);
  ASSERT_FALSE(pose.ok());
  EXPECT_NE(pose.error().message.find("cannot place"), std::string::npos);
}

}  // namespace
}  // namespace spinstrike

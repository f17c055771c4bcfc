// ImportCameraCalibration on the bundled ROS camera_info files (as published: PyYAML block
// lists that OpenCV's parser rejects) and on OpenCV files written here with cv::FileStorage
// as OpenCV programs write them (K/D with a pose, stereo_calib's intrinsics.yml and
// extrinsics.yml), a stereo.yml, and each kind of bad file naming the file and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>

#include "spinstrike/params.hpp"
#include "spinstrike/rig_import.hpp"

namespace spinstrike {
namespace {

const std::string kCameras = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/lfg-launcher/cameras/";

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_import_rig_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

Eigen::Matrix3d ToEigen(const cv::Mat& m) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m.at<double>(i, j);
  return out;
}

std::string ImportError(const std::string& spec, double unit_cm = 100.0) {
  auto c = ImportCameraCalibration(spec, "cam", unit_cm);
  EXPECT_FALSE(c.ok()) << spec;
  return c.ok() ? std::string() : c.error().message;
}

TEST(ImportCamera, BundledRosCalibrationReadsAsPublished) {
  auto c = ImportCameraCalibration(kCameras + "22276209_calibration.yaml", "22276209", 100.0);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->source_kind, "ros");
  EXPECT_EQ(c->camera.name, "22276209");
  EXPECT_EQ(c->camera.image_width, 1280);
  EXPECT_EQ(c->camera.image_height, 1024);
  EXPECT_EQ(c->camera.K(0, 0), 1284.01914);
  EXPECT_EQ(c->camera.K(1, 2), 553.627986);
  EXPECT_EQ(c->camera.D, (std::vector<double>{-0.20069138, -0.04660679, 0.0043649, -0.00115257, 0.8032512}));
  // x_cam = R x_src + t, metres -> cm.
  Eigen::Matrix3d R;
  R << 0.6162297233352378, 0.7762767832749244, -0.13287318701119671, 0.3570588583624388, -0.42575331961917073,
      -0.8314102973250741, -0.7019757116475529, 0.46489618903750146, -0.5395383523673914;
  const Eigen::Vector3d t(1.1963014227548274, -1.0469589846540293, 4.948068651914085);
  EXPECT_LT((c->camera.cam_from_world.linear() - R).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c->camera.cam_from_world.translation() - 100.0 * t).norm(), 1e-9);
  EXPECT_EQ(c->camera.time_offset_ms, 0.0);
  // Every bundled file reads.
  for (const char* serial : {"22276213", "22276216"})
    EXPECT_TRUE(ImportCameraCalibration(kCameras + serial + "_calibration.yaml", serial, 100.0).ok()) << serial;
}

TEST(ImportCamera, OpenCvKDWithRvecTvecInTheSourceUnit) {
  const std::string path = TempPath("cam.yml");
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 900, 0, 320, 0, 905, 240, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 4) << -0.3, 0.1, 0.001, 0.002);
  const cv::Mat rvec = (cv::Mat_<double>(3, 1) << 0.1, -2.0, 0.3), tvec = (cv::Mat_<double>(3, 1) << 150, -20, 3000);
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480 << "K" << K << "D" << D << "rvec" << rvec << "tvec" << tvec;
  }
  auto c = ImportCameraCalibration(path, "a", 0.1);  // mm
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->source_kind, "opencv");
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  EXPECT_LT((c->camera.cam_from_world.linear() - ToEigen(R)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c->camera.cam_from_world.translation() - Eigen::Vector3d(15, -2, 300)).norm(), 1e-9);
  EXPECT_EQ(c->camera.D.size(), 4u);
  EXPECT_EQ(c->camera.image_width, 640);
}

TEST(ImportCamera, OpenCvXmlWithoutPoseIsAtTheSourceOrigin) {
  const std::string path = TempPath("cam.xml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "K" << (cv::Mat_<double>(3, 3) << 900, 0, 320, 0, 905, 240, 0, 0, 1) << "D" << cv::Mat::zeros(5, 1, CV_64F);
  }
  auto c = ImportCameraCalibration(path, "a", 100.0);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_TRUE(c->camera.cam_from_world.matrix().isIdentity(0.0));
  EXPECT_NE(c->detail.find("no pose in the file"), std::string::npos) << c->detail;
  EXPECT_EQ(c->camera.D.size(), 5u);  // a column reads as the row
}

// What OpenCV's stereo_calib sample writes (intrinsics.yml, extrinsics.yml), plus the
// image size it leaves out.
struct StereoCalibFiles {
  std::string intrinsics, extrinsics;
  cv::Mat M1, D1, M2, D2, R, T;
};

StereoCalibFiles WriteStereoCalib(bool with_size = true) {
  StereoCalibFiles f;
  f.intrinsics = TempPath(with_size ? "intrinsics.yml" : "intrinsics-nosize.yml");
  f.extrinsics = TempPath("extrinsics.yml");
  f.M1 = (cv::Mat_<double>(3, 3) << 530, 0, 320, 0, 531, 240, 0, 0, 1);
  f.M2 = (cv::Mat_<double>(3, 3) << 528, 0, 318, 0, 529, 242, 0, 0, 1);
  f.D1 = (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0, 0, 0);
  f.D2 = (cv::Mat_<double>(1, 5) << -0.27, 0.08, 0, 0, 0);
  cv::Rodrigues(cv::Vec3d(0.01, 0.05, -0.002), f.R);
  f.T = (cv::Mat_<double>(3, 1) << -3.33, 0.04, -0.1);  // in squares of the board
  cv::FileStorage in(f.intrinsics, cv::FileStorage::WRITE);
  in << "M1" << f.M1 << "D1" << f.D1 << "M2" << f.M2 << "D2" << f.D2;
  if (with_size) in << "image_width" << 640 << "image_height" << 480;
  in.release();
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(f.M1, f.D1, f.M2, f.D2, cv::Size(640, 480), f.R, f.T, R1, R2, P1, P2, Q);
  cv::FileStorage ex(f.extrinsics, cv::FileStorage::WRITE);
  ex << "R" << f.R << "T" << f.T << "R1" << R1 << "R2" << R2 << "P1" << P1 << "P2" << P2 << "Q" << Q;
  return f;
}

TEST(ImportCamera, StereoCalibSecondCameraSitsAtMinusRTransposeT) {
  const StereoCalibFiles f = WriteStereoCalib();
  const double square_cm = 2.5;
  auto one = ImportCameraCalibration(f.intrinsics + "," + f.extrinsics, "c1", square_cm);
  auto two = ImportCameraCalibration(f.intrinsics + "," + f.extrinsics + "#2", "c2", square_cm);
  ASSERT_TRUE(one.ok()) << one.error().message;
  ASSERT_TRUE(two.ok()) << two.error().message;
  EXPECT_EQ(one->source_kind, "opencv-stereo_calib");
  EXPECT_TRUE(one->camera.cam_from_world.matrix().isIdentity(0.0));
  EXPECT_EQ(one->camera.K(0, 0), 530.0);
  EXPECT_EQ(two->camera.K(0, 0), 528.0);
  EXPECT_EQ(two->camera.D[0], -0.27);
  const Eigen::Matrix3d R = ToEigen(f.R);
  const Eigen::Vector3d T(f.T.at<double>(0), f.T.at<double>(1), f.T.at<double>(2));
  const Eigen::Vector3d centre = two->camera.cam_from_world.inverse().translation();
  EXPECT_LT((centre - (-R.transpose() * T) * square_cm).norm(), 1e-9) << centre.transpose();
  EXPECT_TRUE(ImportCameraCalibration(f.intrinsics + "," + f.extrinsics + "#1", "c1", square_cm).ok());
}

TEST(ImportCamera, StereoCalibWithoutImageSizeAsksForIt) {
  const StereoCalibFiles f = WriteStereoCalib(false);
  const std::string m = ImportError(f.intrinsics + "," + f.extrinsics + "#2");
  EXPECT_NE(m.find("image_width: missing"), std::string::npos) << m;
  EXPECT_NE(m.find("stereo_calib does not write the image size"), std::string::npos) << m;
  EXPECT_NE(m.find("image_height: missing"), std::string::npos) << m;
}

TEST(ImportCamera, StereoCalibSecondCameraNeedsTheExtrinsics) {
  const StereoCalibFiles f = WriteStereoCalib();
  const std::string m = ImportError(f.intrinsics + "#2");
  EXPECT_NE(m.find(f.intrinsics + ": R: missing"), std::string::npos) << m;
  EXPECT_NE(m.find(f.intrinsics + ": T: missing"), std::string::npos) << m;
  EXPECT_NE(ImportError(f.intrinsics + "#3").find("#1 and #2"), std::string::npos);
}

TEST(ImportCamera, JoinedFilesNameTheFileHoldingTheBadKey) {
  const StereoCalibFiles f = WriteStereoCalib();
  const std::string bad_ex = TempPath("extrinsics-bad.yml");
  {
    cv::FileStorage ex(bad_ex, cv::FileStorage::WRITE);
    ex << "R" << 2.0 * cv::Mat::eye(3, 3, CV_64F) << "T" << cv::Mat::zeros(4, 1, CV_64F);
  }
  const std::string m = ImportError(f.intrinsics + "," + bad_ex + "#2");
  EXPECT_NE(m.find(bad_ex + ": R: expected a rotation matrix"), std::string::npos) << m;
  EXPECT_NE(m.find(bad_ex + ": T: expected 3 values, got 4"), std::string::npos) << m;
}

TEST(ImportCamera, StereoYmlCamerasAreTheRigsLeftAndRight) {
  StereoCalibration c;
  c.image_width = 1280;
  c.image_height = 1024;
  c.K1 = (cv::Mat_<double>(3, 3) << 1100, 0, 640, 0, 1100, 512, 0, 0, 1);
  c.K2 = (cv::Mat_<double>(3, 3) << 1090, 0, 630, 0, 1091, 515, 0, 0, 1);
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = cv::Mat::zeros(1, 5, CV_64F);
  cv::Rodrigues(cv::Vec3d(0.0, -0.3, 0.0), c.R);
  c.T = (cv::Mat_<double>(3, 1) << -120.0, 0.0, 10.0);
  cv::Rodrigues(cv::Vec3d(-2.0, 0.0, 0.0), c.R_world);
  c.t_world_cm = (cv::Mat_<double>(3, 1) << 50, -250, 140);
  CompleteStereoCalibration(c);
  const std::string path = TempPath("stereo.yml");
  ASSERT_TRUE(SaveStereoCalibration(path, c).ok());
  auto rig = LoadRig(path);
  ASSERT_TRUE(rig.ok());
  auto left = ImportCameraCalibration(path, "L", 100.0);  // the unit does not apply: cm
  auto right = ImportCameraCalibration(path + "#right", "R", 100.0);
  ASSERT_TRUE(left.ok() && right.ok());
  EXPECT_EQ(left->source_kind, "spinstrike-stereo");
  EXPECT_EQ(right->camera.name, "R");
  EXPECT_EQ(left->camera.cam_from_world.matrix(), rig->rig.cameras[0].cam_from_world.matrix());
  EXPECT_EQ(right->camera.cam_from_world.matrix(), rig->rig.cameras[1].cam_from_world.matrix());
  EXPECT_NE(ImportError(path + "#middle").find("#left and #right"), std::string::npos);
}

TEST(ImportCamera, MissingFileAndNoCalibrationNameTheFile) {
  EXPECT_EQ(ImportError("/nonexistent/cam.yaml"), "/nonexistent/cam.yaml: file not found");
  const std::string none = WriteText("none.yaml", "image_width: 640\nimage_height: 480\n");
  const std::string m = ImportError(none);
  EXPECT_EQ(m.rfind(none + ": camera_matrix: missing", 0), 0u) << m;
  const std::string rig = TempPath("a-rig.yml");
  ASSERT_TRUE(WriteParamFile(rig, "spinstrike-rig", 1, [](cv::FileStorage&) {}).ok());
  EXPECT_NE(ImportError(rig).find("is not a camera calibration"), std::string::npos);
}

TEST(ImportCamera, BadRosFilesNameFileAndKey) {
  const std::string head = "image_width: 1280\nimage_height: 1024\n";
  const std::string lens =
      "camera_matrix:\n  rows: 3\n  cols: 3\n  data:\n  - 1000\n  - 0\n  - 640\n  - 0\n  - 1000\n  - 512\n  - 0\n  - 0\n  - 1\n"
      "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0.1, 0, 0, 0, 0]\n";
  // camera_matrix with 8 values for 3x3
  const std::string short_k = WriteText(
      "short-k.yaml", head + "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [1000, 0, 640, 0, 1000, 512, 0, 0]\n"
                             "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0.1, 0, 0, 0, 0]\n");
  EXPECT_NE(ImportError(short_k).find(short_k + ": camera_matrix: expected rows x cols = the number of data values"),
            std::string::npos);
  const std::string fisheye = WriteText("fisheye.yaml", head + lens + "distortion_model: equidistant\n");
  EXPECT_NE(ImportError(fisheye).find(fisheye + ": distortion_model: 'equidistant' is not OpenCV's lens model"),
            std::string::npos);
  const std::string half_pose = WriteText("half-pose.yaml", head + lens + "translation:\n- 1\n- 2\n- 3\n");
  EXPECT_NE(ImportError(half_pose).find("rotation_matrix: missing"), std::string::npos) << ImportError(half_pose);
  const std::string not_rot = WriteText(
      "not-rot.yaml", head + lens + "rotation_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 2]\n"
                                    "translation: [1, 2, 3]\n");
  EXPECT_NE(ImportError(not_rot).find(not_rot + ": rotation_matrix: expected a rotation matrix"), std::string::npos);
  const std::string nan = WriteText("nan.yaml", "image_width: 1280\nimage_height: 1024\n"
                                                "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [1000, 0, 640, 0, .nan, 512, 0, 0, 1]\n"
                                                "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0.1, 0, 0, 0, 0]\n");
  EXPECT_NE(ImportError(nan).find(nan + ": camera_matrix.data: expected finite numbers"), std::string::npos)
      << ImportError(nan);
  const std::string no_size = WriteText("no-size.yaml", lens);
  EXPECT_NE(ImportError(no_size).find(no_size + ": image_width: missing"), std::string::npos);
  // A selector on a single-camera file is a mistake.
  EXPECT_NE(ImportError(WriteText("sel.yaml", head + lens) + "#2").find("selectors are for"), std::string::npos);
}

TEST(ImportCamera, AliasBombIsRefusedNotExpanded) {
  // 10^9 scalars once aliases are expanded; the unindented list sends it to yaml-cpp.
  std::string text = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'i'; ++c) {
    const std::string prev(1, static_cast<char>(c - 1));
    text += std::string(1, c) + ": &" + c + " [";
    for (int i = 0; i < 10; ++i) text += (i ? ", *" : "*") + prev;
    text += "]\n";
  }
  text += "z:\n- 1\n";
  const std::string path = WriteText("bomb.yaml", text);
  EXPECT_NE(ImportError(path).find(path + ": more than 100000 YAML nodes"), std::string::npos) << ImportError(path);
}

TEST(ImportCamera, BrokenYamlNamesTheLine) {
  const std::string broken = WriteText("broken.yaml", "camera_matrix:\n  rows: 3\n  data: [1, 2\nimage_width: 3\n");
  const std::string m = ImportError(broken);
  EXPECT_EQ(m.rfind(broken + ": not valid YAML: line ", 0), 0u) << m;
}

// OpenCV's own sample outputs (Debian opencv-doc): files a real OpenCV program wrote.
const std::string kOpenCvData = "/usr/share/doc/opencv-doc/examples/data/";

TEST(ImportCamera, OpenCvCalibrationSampleOutputReads) {
  const std::string path = kOpenCvData + "left_intrinsics.yml";  // samples/cpp/calibration.cpp
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent (install opencv-doc)";
  auto c = ImportCameraCalibration(path, "left", 100.0);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->camera.image_width, 640);
  EXPECT_EQ(c->camera.image_height, 480);
  EXPECT_EQ(c->camera.K(0, 0), 5.3591573396163199e+02);
  EXPECT_EQ(c->camera.K(1, 2), 2.3557082909788173e+02);
  ASSERT_EQ(c->camera.D.size(), 5u);  // written as a 5x1 column
  EXPECT_EQ(c->camera.D[4], 2.3839153080878486e-01);
  EXPECT_TRUE(c->camera.cam_from_world.matrix().isIdentity(0.0));  // no pose: per-view extrinsics only
}

TEST(ImportCamera, OpenCvStereoCalibSampleIntrinsicsNeedTheImageSize) {
  const std::string path = kOpenCvData + "intrinsics.yml";  // samples/cpp/stereo_calib.cpp
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent (install opencv-doc)";
  const std::string m = ImportError(path + "#2");
  EXPECT_NE(m.find(path + ": image_width: missing"), std::string::npos) << m;
  // Joined with a file holding the size, camera 1 imports (camera 2 would need extrinsics.yml).
  const std::string size = WriteText("size.yml", "%YAML:1.0\nimage_width: 640\nimage_height: 480\n");
  auto c = ImportCameraCalibration(path + "," + size, "c1", 2.5);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->camera.K(0, 2), 3.3568643204394891e+02);
  EXPECT_EQ(c->camera.D[1], -1.0354662043042675e+00);
  EXPECT_NE(ImportError(path + "," + size + "#2").find(path + "," + size + ": R: missing"), std::string::npos);
}

}  // namespace
}  // namespace spinstrike

// rig.yml: round trip, a stereo.yml read as the two-camera rig, TransformRig, and each kind
// of bad file one Error naming the file and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <limits>
#include <opencv2/calib3d.hpp>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_rig_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& axis_angle, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (axis_angle.norm() > 0) T.linear() = Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

RigFile Example() {
  RigFile f;
  const std::vector<std::vector<double>> lenses = {{-0.2, 0.1, 0.001, -0.002, 0.03},
                                                   {-0.1, 0.02, 0, 0, 0.001, 0.01, 0.002, 0.0003},
                                                   {}};
  for (int i = 0; i < 3; ++i) {
    RigCamera c;
    c.name = i == 0 ? "22276213" : i == 1 ? "left" : "cam 3";
    c.image_width = 1280;
    c.image_height = 1024 - 100 * i;
    c.K << 1270.0 + i, 0.5 * i, 640.25, 0, 1274.5 - i, 507.8, 0, 0, 1;
    c.D = lenses[static_cast<size_t>(i)];
    c.cam_from_world = Pose({0.3 * i - 2.0, 0.1, -0.7 + 0.2 * i}, {100.0 * i - 110, -65.1, 500.0 - 30 * i});
    c.time_offset_ms = 1.25 * i;
    f.rig.cameras.push_back(c);
  }
  f.notes = {"a note: with a colon", "second"};
  f.provenance = MakeProvenance("spinstrike import-rig --camera ...", {});
  return f;
}

// A rig.yml written key by key: camera i's keys by camera_keys(fs, i).
std::string Written(const std::string& name, const std::function<void(cv::FileStorage&, int)>& camera_keys,
                    int cameras = 3, int version = 1) {
  const std::string path = TempPath(name);
  EXPECT_TRUE(WriteParamFile(path, "spinstrike-rig", version, [&](cv::FileStorage& fs) {
                fs << "cameras" << "[";
                for (int i = 0; i < cameras; ++i) {
                  fs << "{";
                  camera_keys(fs, i);
                  fs << "}";
                }
                fs << "]";
              }).ok());
  return path;
}

void GoodCamera(cv::FileStorage& fs, int i, const std::string& skip = "") {
  const RigCamera c = Example().rig.cameras[static_cast<size_t>(i)];
  cv::Mat K(3, 3, CV_64F), R(3, 3, CV_64F), t(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    t.at<double>(r) = c.cam_from_world.translation()(r);
    for (int k = 0; k < 3; ++k) K.at<double>(r, k) = c.K(r, k), R.at<double>(r, k) = c.cam_from_world.linear()(r, k);
  }
  if (skip != "name") fs << "name" << c.name;
  if (skip != "image_width") fs << "image_width" << c.image_width;
  if (skip != "image_height") fs << "image_height" << c.image_height;
  if (skip != "K") fs << "K" << K;
  if (skip != "D") fs << "D" << cv::Mat(std::vector<double>{-0.1, 0.01, 0, 0, 0}, true).reshape(1, 1);
  if (skip != "R_cam_from_world") fs << "R_cam_from_world" << R;
  if (skip != "t_cam_from_world_cm") fs << "t_cam_from_world_cm" << t;
}

Error LoadError(const std::string& path) {
  auto r = LoadRig(path);
  EXPECT_FALSE(r.ok()) << path;
  return r.ok() ? Error{""} : r.error();
}

TEST(RigFile, RoundTripsEveryCameraExactly) {
  const std::string path = TempPath("rig.yml");
  const RigFile f = Example();
  ASSERT_TRUE(SaveRig(path, f).ok());
  auto g = LoadRig(path);
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->rig.cameras.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const RigCamera &a = f.rig.cameras[i], &b = g->rig.cameras[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.image_width, b.image_width);
    EXPECT_EQ(a.image_height, b.image_height);
    EXPECT_EQ(a.K, b.K);
    EXPECT_EQ(a.D, b.D);
    EXPECT_EQ(a.cam_from_world.matrix(), b.cam_from_world.matrix());
    EXPECT_EQ(a.time_offset_ms, b.time_offset_ms);
  }
  EXPECT_EQ(g->notes, f.notes);
  EXPECT_EQ(g->provenance.command, f.provenance.command);
  EXPECT_EQ(g->provenance.created_utc, f.provenance.created_utc);
  // Any OpenCV program reads it.
  cv::FileStorage fs(path, cv::FileStorage::READ);
  EXPECT_EQ(static_cast<std::string>(fs["format"]), "spinstrike-rig");
  EXPECT_EQ(static_cast<int>(fs["version"]), 1);
  cv::Mat K;
  fs["cameras"][2]["K"] >> K;
  EXPECT_EQ(K.at<double>(0, 0), 1272.0);
  EXPECT_EQ(static_cast<std::string>(fs["cameras"][0]["name"]), "22276213");  // quoted: text, not a number
}

TEST(RigFile, StereoYmlIsTheTwoCameraRigLeftRight) {
  StereoCalibration c;
  c.image_width = 1280;
  c.image_height = 1024;
  c.K1 = (cv::Mat_<double>(3, 3) << 1100, 0, 640, 0, 1100, 512, 0, 0, 1);
  c.K2 = (cv::Mat_<double>(3, 3) << 1090, 0, 630, 0, 1091, 515, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 5) << -0.1, 0.05, 0, 0, 0);
  c.D2 = (cv::Mat_<double>(1, 5) << -0.12, 0.06, 0, 0, 0);
  cv::Rodrigues(cv::Vec3d(0.01, -0.2, 0.02), c.R);
  c.T = (cv::Mat_<double>(3, 1) << -95.0, 1.0, 20.0);
  cv::Rodrigues(cv::Vec3d(-1.9, 0.1, 0.05), c.R_world);
  c.t_world_cm = (cv::Mat_<double>(3, 1) << 10, -200, 150);
  c.rms_px = 0.2;
  CompleteStereoCalibration(c);
  const std::string path = TempPath("stereo.yml");
  ASSERT_TRUE(SaveStereoCalibration(path, c).ok());
  auto rig = LoadRig(path);
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  ASSERT_EQ(rig->rig.cameras.size(), 2u);
  EXPECT_EQ(rig->rig.cameras[0].name, "left");
  EXPECT_EQ(rig->rig.cameras[1].name, "right");
  // The left camera's centre is t_world_cm; the right one's is R_world (-R^T T) + t_world_cm.
  Eigen::Matrix3d R, Rw;
  Eigen::Vector3d T, tw;
  for (int i = 0; i < 3; ++i) {
    T(i) = c.T.at<double>(i);
    tw(i) = c.t_world_cm.at<double>(i);
    for (int j = 0; j < 3; ++j) R(i, j) = c.R.at<double>(i, j), Rw(i, j) = c.R_world.at<double>(i, j);
  }
  const Eigen::Vector3d left = rig->rig.cameras[0].cam_from_world.inverse().translation();
  const Eigen::Vector3d right = rig->rig.cameras[1].cam_from_world.inverse().translation();
  EXPECT_LT((left - tw).norm(), 1e-9);
  EXPECT_LT((right - (Rw * (-R.transpose() * T) + tw)).norm(), 1e-9);
  EXPECT_EQ(rig->rig.cameras[1].K(0, 0), 1090.0);
}

TEST(RigFile, TransformRigMovesTheFrameNotTheImages) {
  RigFile f = Example();
  const RigGeometry source = f.rig;
  const Eigen::Isometry3d world_from_source = Pose({0, 0, M_PI}, {39.6, 36.6, 0});
  TransformRig(f.rig, world_from_source);
  const Eigen::Vector3d x_source(12.0, -80.0, 30.0);
  for (size_t i = 0; i < 3; ++i) {
    auto lens = LensModel::Create(f.rig.cameras[i].K, f.rig.cameras[i].D, "K", "D");
    ASSERT_TRUE(lens.ok());
    Eigen::Vector2d a, b;
    ASSERT_TRUE(ProjectWorld(source.cameras[i], *lens, x_source, &a));
    ASSERT_TRUE(ProjectWorld(f.rig.cameras[i], *lens, world_from_source * x_source, &b));
    EXPECT_LT((a - b).norm(), 1e-9);
    const Eigen::Vector3d c_src = source.cameras[i].cam_from_world.inverse().translation();
    const Eigen::Vector3d c_world = f.rig.cameras[i].cam_from_world.inverse().translation();
    EXPECT_LT((c_world - world_from_source * c_src).norm(), 1e-9);
  }
}

TEST(RigFile, SaveRefusesAnInvalidRigAndWritesNothing) {
  RigFile f = Example();
  f.rig.cameras.resize(1);
  const std::string path = TempPath("one-camera.yml");
  std::filesystem::remove(path);
  Status s = SaveRig(path, f);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find(path + ": not written: cameras: expected at least 2 cameras"), std::string::npos)
      << s.error().message;
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(RigFile, MissingKeyNamesFileAndCamera) {
  const std::string path = Written("missing-k.yml", [](cv::FileStorage& fs, int i) { GoodCamera(fs, i, i == 1 ? "K" : ""); });
  const std::string m = LoadError(path).message;
  EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << m;
  EXPECT_NE(m.find("cameras[1].K: missing"), std::string::npos) << m;
}

TEST(RigFile, WrongMatrixSizeNamesTheKey) {
  const std::string path = Written("k2x2.yml", [](cv::FileStorage& fs, int i) {
    GoodCamera(fs, i, i == 2 ? "K" : "");
    if (i == 2) fs << "K" << cv::Mat::eye(2, 2, CV_64F);
  });
  const std::string m = LoadError(path).message;
  EXPECT_NE(m.find(path + ": cameras[2].K: expected a 3x3 matrix, got 2x2"), std::string::npos) << m;
}

TEST(RigFile, NonFiniteNumberNamesTheKey) {
  const std::string path = Written("nan.yml", [](cv::FileStorage& fs, int i) {
    GoodCamera(fs, i, i == 0 ? "t_cam_from_world_cm" : "");
    if (i == 0) fs << "t_cam_from_world_cm" << (cv::Mat_<double>(3, 1) << 1, std::nan(""), 3);
    if (i == 1) fs << "time_offset_ms" << std::numeric_limits<double>::infinity();
  });
  const std::string m = LoadError(path).message;
  EXPECT_NE(m.find("cameras[0].t_cam_from_world_cm: contains a non-finite number"), std::string::npos) << m;
  EXPECT_NE(m.find("cameras[1].time_offset_ms: expected a finite number"), std::string::npos) << m;
}

TEST(RigFile, RepeatedNameIsAnError) {
  const std::string path = Written("repeated.yml", [](cv::FileStorage& fs, int i) {
    GoodCamera(fs, i, i == 2 ? "name" : "");
    if (i == 2) fs << "name" << "22276213";
  });
  const std::string m = LoadError(path).message;
  EXPECT_NE(m.find(path + ": cameras[2].name: '22276213' repeated"), std::string::npos) << m;
}

TEST(RigFile, OneCameraIsNotARig) {
  const std::string path = Written("one.yml", [](cv::FileStorage& fs, int i) { GoodCamera(fs, i); }, 1);
  const std::string m = LoadError(path).message;
  EXPECT_NE(m.find(path + ": cameras: expected at least 2 cameras, got 1"), std::string::npos) << m;
}

TEST(RigFile, UnknownVersionOrFormatIsRejected) {
  const std::string v2 = Written("v2.yml", [](cv::FileStorage& fs, int i) { GoodCamera(fs, i); }, 3, 2);
  const std::string m = LoadError(v2).message;
  EXPECT_NE(m.find(v2 + ": key 'version': unsupported version 2"), std::string::npos) << m;
  const std::string other = TempPath("robot.yml");
  ASSERT_TRUE(WriteParamFile(other, "spinstrike-robot", 1, [](cv::FileStorage&) {}).ok());
  const std::string f = LoadError(other).message;
  EXPECT_NE(f.find(other + ": key 'format': expected 'spinstrike-rig', got 'spinstrike-robot'"), std::string::npos) << f;
  EXPECT_NE(LoadError(TempPath("absent.yml")).message.find("absent.yml: file not found"), std::string::npos);
}

TEST(RigFile, EveryProblemIsListedInOneError) {
  const std::string path = Written("many.yml", [](cv::FileStorage& fs, int i) {
    GoodCamera(fs, i, i == 0 ? "R_cam_from_world" : i == 1 ? "D" : "image_width");
    if (i == 0) fs << "R_cam_from_world" << 2.0 * cv::Mat::eye(3, 3, CV_64F);
    if (i == 1) fs << "D" << cv::Mat::zeros(1, 6, CV_64F) << "focal_px" << 1200;
  });
  const std::string m = LoadError(path).message;
  EXPECT_NE(m.find("cameras[0].R_cam_from_world: expected a rotation matrix"), std::string::npos) << m;
  EXPECT_NE(m.find("cameras[1].focal_px: unknown key"), std::string::npos) << m;
  EXPECT_NE(m.find("cameras[2].image_width: missing"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(RigFile, BadDistortionCountNamesTheKey) {
  const std::string path = Written("d6.yml", [](cv::FileStorage& fs, int i) {
    GoodCamera(fs, i, i == 1 ? "D" : "");
    if (i == 1) fs << "D" << cv::Mat::zeros(1, 6, CV_64F);
  });
  const std::string m = LoadError(path).message;
  EXPECT_NE(m.find("cameras[1].D: expected 4, 5, 8, 12 or 14 distortion coefficients, got 6"), std::string::npos) << m;
}

}  // namespace
}  // namespace spinstrike

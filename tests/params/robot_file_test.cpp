// robot.yml loading: the shipped file loads; bad files are one error naming file and key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

const std::string kRobot = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/robot.yml";

std::string Variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = *ReadFile(kRobot);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_robot_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& path) {
  auto r = LoadRobotParams(path);
  EXPECT_FALSE(r.ok());
  if (r.ok()) return "";
  EXPECT_EQ(r.error().message.rfind(path + ": ", 0), 0u) << r.error().message;
  return r.error().message;
}

TEST(RobotFile, ShippedFileLoadsWithThePapersValues) {
  auto r = LoadRobotParams(kRobot);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->hitting_plane_y_cm, -42.0);
  EXPECT_EQ(r->swing_radius_min_cm, 40.0);
  EXPECT_EQ(r->swing_radius_max_cm, 50.0);
  EXPECT_EQ(r->swing_start_behind_deg, 30.0);
  EXPECT_EQ(r->swing_total_deg, 120.0);
  EXPECT_EQ(r->swing_latency_ms, 20.0);
  EXPECT_EQ(r->rail_speed_cm_s, 200.0);
  EXPECT_EQ(r->arm_speed_deg_s, 360.0);
  EXPECT_EQ(r->tilt_speed_deg_s, 600.0);
  EXPECT_EQ(r->home_rail_x_cm, -40.0);
  EXPECT_TRUE(r->Validate().empty());
}

// The joints section is optional (without it the posture is reached at once); inside it
// every key is checked.
TEST(RobotFile, TheJointsSectionIsOptionalAndCheckedWhenGiven) {
  std::string text = *ReadFile(kRobot);
  const size_t at = text.find("joints:");
  ASSERT_NE(at, std::string::npos);
  const std::string path = Variant("no-joints.yml", text.substr(at), "");
  auto r = LoadRobotParams(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->rail_speed_cm_s, 0.0);
  const std::string m = LoadError(Variant("neg.yml", "rail_speed_cm_s: 200", "rail_speed_cm_s: -5"));
  EXPECT_NE(m.find("joints.rail_speed_cm_s: must not be negative"), std::string::npos) << m;
  const std::string m2 = LoadError(Variant("home.yml", "rail_x_cm: -40", "rail_x_cm: 400"));
  EXPECT_NE(m2.find("joints.home.rail_x_cm: must lie on the rail"), std::string::npos) << m2;
  const std::string m3 = LoadError(Variant("unknown.yml", "arm_speed_deg_s: 360", "arm_speed: 360"));
  EXPECT_NE(m3.find("joints"), std::string::npos) << m3;
  EXPECT_NE(m3.find("arm_speed"), std::string::npos) << m3;
  const std::string m4 = LoadError(Variant("nan-tilt.yml", "tilt_speed_deg_s: 600", "tilt_speed_deg_s: .nan"));
  EXPECT_NE(m4.find("joints.tilt_speed_deg_s: expected a finite number"), std::string::npos) << m4;
}

TEST(RobotFile, UnknownVersionIsRejected) {
  EXPECT_NE(LoadError(Variant("v3.yml", "version: 1", "version: 3")).find("unsupported version 3"), std::string::npos);
}

TEST(RobotFile, NonFiniteAndMissingValuesAreNamed) {
  const std::string m = LoadError(Variant("nan.yml", "l3_cm: 25", "l3_cm: .nan"));
  EXPECT_NE(m.find("arm.l3_cm: expected a finite number"), std::string::npos) << m;
  const std::string m2 = LoadError(Variant("missing.yml", "  total_deg: 120", ""));
  EXPECT_NE(m2.find("swing.total_deg: missing"), std::string::npos) << m2;
}

TEST(RobotFile, InconsistentValuesAreAllListed) {
  std::string path = Variant("bad.yml", "range_cm: [ 40, 50 ]", "range_cm: [ 50, 40 ]");
  const std::string m = LoadError(path);
  EXPECT_NE(m.find("swing_radius: expected [min, max] with min < max"), std::string::npos) << m;
  EXPECT_NE(m.find("swing_radius.preferred_cm: must lie inside"), std::string::npos) << m;
  const std::string m2 = LoadError(Variant("elbow.yml", "elbow: up", "elbow: sideways"));
  EXPECT_NE(m2.find("arm.elbow: expected 'up' or 'down'"), std::string::npos) << m2;
  const std::string m3 = LoadError(Variant("behind.yml", "start_behind_deg: 30", "start_behind_deg: 130"));
  EXPECT_NE(m3.find("swing.start_behind_deg"), std::string::npos) << m3;
}

}  // namespace
}  // namespace spinstrike

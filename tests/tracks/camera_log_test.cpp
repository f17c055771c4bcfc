// The camera detections log: anomalies are counted by kind and dropped, never fatal; what
// means the wrong input (most pixels outside the image, no rig camera, structure) is an
// Error naming the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "synthetic_rig.hpp"

namespace spinstrike {
namespace {

std::string WriteText(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("spinstrike_camlog_" + std::to_string(::getpid()) + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(CameraLog, CountsEachKindOfAnomalyAndKeepsTheRest) {
  const RigGeometry rig = test::LfgLikeRig(2);
  const std::string path = WriteText("anomalies.csv",
                                     "camera,t_ms,u,v\n"
                                     "c1,0.0,100,200\n"
                                     "c2,1.0,300,400\n"
                                     "c2,1.0,300,400\n"       // duplicate
                                     "c2,1.0,310,400\n"       // a second candidate: kept
                                     "c1,5.9,1280.19,500\n"   // 0.69 px outside: dropped
                                     "c1,6.0,nan,500\n"       // non-finite
                                     "c9,6.5,10,10\n"         // not a rig camera
                                     "c1,11.8,-40,10\n"       // far outside
                                     "c1,12.0,110,210\n"
                                     "c2,7.0,320,400\n");     // out of order: kept, re-sorted
  auto log = ReadCameraLog(path, rig);
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->rows, 10);
  EXPECT_EQ(log->detections.size(), 5u);
  EXPECT_EQ(log->anomalies.at("duplicate"), 1);
  EXPECT_EQ(log->anomalies.at("outside_image"), 1);
  EXPECT_EQ(log->anomalies.at("non_finite"), 1);
  EXPECT_EQ(log->anomalies.at("unknown_camera"), 1);
  EXPECT_EQ(log->anomalies.at("far_outside_image"), 1);
  EXPECT_EQ(log->anomalies.at("out_of_order"), 1);
  for (size_t i = 1; i < log->detections.size(); ++i) EXPECT_LE(log->detections[i - 1].t_ms, log->detections[i].t_ms);
  EXPECT_EQ(log->per_camera[0], 2);
  EXPECT_EQ(log->per_camera[1], 3);
  EXPECT_NE(log->BriefReport().find("1 duplicate"), std::string::npos);
}

TEST(CameraLog, MostPixelsOutsideTheImageMeanTheWrongRig) {
  RigGeometry rig = test::LfgLikeRig(2);
  std::string text = "camera,t_ms,u,v\n";
  for (int i = 0; i < 40; ++i) text += "c1," + std::to_string(i * 6.0) + "," + std::to_string(i < 30 ? 1500 : 600) + ",500\n";
  auto log = ReadCameraLog(WriteText("outside.csv", text), rig);
  ASSERT_FALSE(log);
  EXPECT_NE(log.error().message.find("outside.csv"), std::string::npos);
  EXPECT_NE(log.error().message.find("c1"), std::string::npos);
  EXPECT_NE(log.error().message.find("30 of 40"), std::string::npos);
}

TEST(CameraLog, WrongStructureIsAnErrorNamingTheFile) {
  const RigGeometry rig = test::LfgLikeRig(2);
  auto missing = ReadCameraLog("/nonexistent/cams.csv", rig);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/cams.csv"), std::string::npos);
  auto no_column = ReadCameraLog(WriteText("nocol.csv", "camera,t_ms,u\nc1,0,1\n"), rig);
  ASSERT_FALSE(no_column);
  EXPECT_NE(no_column.error().message.find("v"), std::string::npos);
  auto text = ReadCameraLog(WriteText("text.csv", "camera,t_ms,u,v\nc1,0,abc,1\n"), rig);
  ASSERT_FALSE(text);
  EXPECT_NE(text.error().message.find("text.csv:2"), std::string::npos);
  auto none = ReadCameraLog(WriteText("none.csv", "camera,t_ms,u,v\nx,0,1,1\n"), rig);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("no detection of a rig camera"), std::string::npos);
  EXPECT_NE(none.error().message.find("x"), std::string::npos);
}

}  // namespace
}  // namespace spinstrike

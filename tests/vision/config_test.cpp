#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "spinstrike/io.hpp"
#include "spinstrike/vision.hpp"

namespace spinstrike {
namespace {

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_vision_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string Write(const std::string& name, const std::string& body) {
  const std::string path = TempPath(name);
  EXPECT_TRUE(WriteFileAtomically(path, "%YAML:1.0\n---\nformat: spinstrike-detector\nversion: 1\n" + body).ok());
  return path;
}

TEST(DetectorOptions, ShippedConfigLoadsAndEqualsTheDefaults) {
  auto c = LoadDetectorOptions(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/detector.yml");
  ASSERT_TRUE(c.ok()) << c.error().message;
  const DetectorOptions d;
  EXPECT_EQ(c->hue_min_deg, d.hue_min_deg);
  EXPECT_EQ(c->hue_max_deg, d.hue_max_deg);
  EXPECT_EQ(c->sat_min, d.sat_min);
  EXPECT_EQ(c->val_min, d.val_min);
  EXPECT_EQ(c->min_radius_px, d.min_radius_px);
  EXPECT_EQ(c->max_radius_px, d.max_radius_px);
  EXPECT_EQ(c->min_fill, d.min_fill);
  EXPECT_EQ(c->centre_method, d.centre_method);
  EXPECT_EQ(c->roi_radius_factor, d.roi_radius_factor);
  EXPECT_EQ(c->max_missed_frames, d.max_missed_frames);
}

TEST(DetectorOptions, RoundTripsThroughSave) {
  DetectorOptions c;
  c.hue_min_deg = 350;
  c.hue_max_deg = 20;
  c.centre_method = CentreMethod::kEnclosingCircle;
  c.max_radius_px = 25.5;
  c.full_frame_fallback = false;
  const std::string path = TempPath("saved.yml");
  ASSERT_TRUE(SaveDetectorConfig(path, c).ok());
  auto back = LoadDetectorOptions(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->hue_min_deg, 350);
  EXPECT_EQ(back->hue_max_deg, 20);
  EXPECT_EQ(back->centre_method, CentreMethod::kEnclosingCircle);
  EXPECT_EQ(back->max_radius_px, 25.5);
  EXPECT_FALSE(back->full_frame_fallback);
}

TEST(DetectorOptions, BackgroundKeysRoundTripAndBadOnesAreNamed) {
  DetectorOptions c;
  c.background_model = BackgroundModel::kMedian;
  c.background_frames = 31;
  c.background_span_frames = 900;
  c.background_threshold = 13.5;
  c.background_spread_factor = 1.5;
  const std::string path = TempPath("background.yml");
  ASSERT_TRUE(SaveDetectorConfig(path, c).ok());
  auto back = LoadDetectorOptions(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->background_model, BackgroundModel::kMedian);
  EXPECT_EQ(back->background_frames, 31);
  EXPECT_EQ(back->background_span_frames, 900);
  EXPECT_EQ(back->background_threshold, 13.5);
  EXPECT_EQ(back->background_spread_factor, 1.5);
  EXPECT_EQ(LoadDetectorOptions(Write("nobg.yml", "hsv:\n  hue_min_deg: 0\n"))->background_model, BackgroundModel::kNone);

  auto model = LoadDetectorOptions(Write("badmodel.yml", "background:\n  model: mog2\n"));
  ASSERT_FALSE(model.ok());
  EXPECT_NE(model.error().message.find("background.model"), std::string::npos) << model.error().message;
  EXPECT_NE(model.error().message.find("badmodel.yml"), std::string::npos) << model.error().message;
  auto frames = LoadDetectorOptions(Write("badframes.yml", "background:\n  frames: 0\n"));
  ASSERT_FALSE(frames.ok());
  EXPECT_NE(frames.error().message.find("background.frames"), std::string::npos) << frames.error().message;
  auto nan = LoadDetectorOptions(Write("nan.yml", "background:\n  threshold: .nan\n"));
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().message.find("background.threshold"), std::string::npos) << nan.error().message;
  auto key = LoadDetectorOptions(Write("badkey.yml", "background:\n  treshold: 10\n"));
  ASSERT_FALSE(key.ok());
  EXPECT_NE(key.error().message.find("treshold"), std::string::npos) << key.error().message;
}

TEST(DetectorOptions, UnknownKeyIsNamedWithItsFile) {
  const std::string path = Write("typo.yml", "hsv:\n  hue_mni_deg: 10\n");
  auto c = LoadDetectorOptions(path);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().message.rfind(path + ": hsv.hue_mni_deg: unknown key", 0), 0u) << c.error().message;
  const std::string top = Write("top.yml", "colour: orange\n");
  EXPECT_NE(LoadDetectorOptions(top).error().message.find(top + ": colour: unknown key"), std::string::npos);
}

TEST(DetectorOptions, MinRadiusAboveMaxIsAnError) {
  const std::string path = Write("radius.yml", "size:\n  min_radius_px: 30\n  max_radius_px: 10\n");
  auto c = LoadDetectorOptions(path);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().message, path + ": size.min_radius_px: greater than size.max_radius_px");
}

TEST(DetectorOptions, HueOutOfRangeAndOtherViolationsAreAllListed) {
  const std::string path =
      Write("hue.yml", "hsv:\n  hue_max_deg: 400\n  sat_min: 300\nshape:\n  min_fill: 1.5\ncentre_method: guess\n");
  auto c = LoadDetectorOptions(path);
  ASSERT_FALSE(c.ok());
  const std::string& m = c.error().message;
  EXPECT_NE(m.find(path + ": "), std::string::npos) << m;
  EXPECT_NE(m.find("centre_method: unknown method 'guess'"), std::string::npos) << m;
  // Ranges are checked once the types are right.
  const std::string ranges = Write("ranges.yml", "hsv:\n  hue_max_deg: 400\n  sat_min: 300\nshape:\n  min_fill: 1.5\n");
  const std::string m2 = LoadDetectorOptions(ranges).error().message;
  EXPECT_NE(m2.find("hsv.hue_max_deg: expected a value in [0, 360], got 400"), std::string::npos) << m2;
  EXPECT_NE(m2.find("hsv.sat_min: expected a value in [0, 255], got 300"), std::string::npos) << m2;
  EXPECT_NE(m2.find("shape.min_fill: expected a value in [0, 1], got 1.5"), std::string::npos) << m2;
}

TEST(DetectorOptions, WrongTypesAndWrongFormatAreErrors) {
  const std::string path = Write("types.yml", "size:\n  min_radius_px: small\n");
  EXPECT_NE(LoadDetectorOptions(path).error().message.find(path + ": size.min_radius_px: expected a number"),
            std::string::npos);
  const std::string other = TempPath("other.yml");
  ASSERT_TRUE(WriteFileAtomically(other, "%YAML:1.0\n---\nformat: spinstrike-fuzzy\nversion: 1\n").ok());
  EXPECT_EQ(LoadDetectorOptions(other).error().message,
            other + ": key 'format': expected 'spinstrike-detector', got 'spinstrike-fuzzy'");
  EXPECT_EQ(LoadDetectorOptions(TempPath("missing.yml")).error().message, TempPath("missing.yml") + ": file not found");
}

TEST(DetectorOptions, ValidateNamesTheViolatedConstraint) {
  DetectorOptions c;
  EXPECT_TRUE(c.Validate().empty());
  c.val_min = 200;
  c.val_max = 100;
  ASSERT_FALSE(c.Validate().empty());
  EXPECT_NE(ViolationError("detector", c.Validate()).message.find("hsv.val_min: greater than hsv.val_max"),
            std::string::npos);
}

}  // namespace
}  // namespace spinstrike

// practice.yml: a round trip, the folder holds it, and every bad input is a clear error.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_practice_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

TEST(PracticePlan, WrittenAndReadBackIsTheSamePlan) {
  PracticePlan plan;
  plan.top_offsets_deg = {0, 3.25, 0, -3.25};
  plan.back_offsets_deg = {};
  const std::string path = TempPath("practice.yml");
  ASSERT_TRUE(SavePracticePlan(path, plan, "test", "a command", {}).ok());
  auto back = LoadPracticePlan(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->top_offsets_deg, plan.top_offsets_deg);
  EXPECT_TRUE(back->back_offsets_deg.empty());
  EXPECT_EQ(back->Offset(SpinClass::kTop, 5), 3.25);  // cycles
  EXPECT_EQ(back->Offset(SpinClass::kBack, 5), 0.0);  // empty: play
  EXPECT_EQ(back->Offset(SpinClass::kNone, 1), 0.0);
}

TEST(PracticePlan, BadFilesAreOneErrorNamingTheFileAndKey) {
  const std::string head = "%YAML:1.0\n---\nformat: spinstrike-practice\n";
  struct Case {
    std::string text, expect;
  } cases[] = {
      {head + "version: 2\n", "version"},
      {head + "version: 1\ntopspin_offsets_deg: [ 0, 90 ]\n", "topspin_offsets_deg[1]: expected a finite offset"},
      {head + "version: 1\nbackspin_offsets_deg: [ 0, .nan ]\n", "backspin_offsets_deg"},
      {head + "version: 1\ntopspin_offset_deg: [ 1 ]\n", "topspin_offset_deg"},
      {"%YAML:1.0\n---\nformat: spinstrike-fuzzy\nversion: 1\n", "format"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = WriteText(TempPath("bad" + std::to_string(i++) + ".yml"), c.text);
    auto p = LoadPracticePlan(path);
    ASSERT_FALSE(p.ok()) << c.text;
    EXPECT_NE(p.error().message.find(path), std::string::npos) << p.error().message;
    EXPECT_NE(p.error().message.find(c.expect), std::string::npos) << p.error().message;
  }
  EXPECT_FALSE(LoadPracticePlan(TempPath("missing.yml")).ok());
  PracticePlan bad;
  bad.top_offsets_deg = {std::nan("")};
  const std::string never = TempPath("never.yml");
  EXPECT_FALSE(SavePracticePlan(never, bad, "", "", {}).ok());
  EXPECT_FALSE(std::filesystem::exists(never));
}

}  // namespace
}  // namespace spinstrike

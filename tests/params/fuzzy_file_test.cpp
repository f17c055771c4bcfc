// fuzzy.yml loading: every kind of bad file is one clear error naming the file and key.
#include <gtest/gtest.h>

#include <regex>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {
namespace test {

const std::string kDefaultFuzzy = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/fuzzy-default.yml";

std::string WriteText(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_fuzzy_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace test

// The default file with one text substitution applied.
std::string Variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = *ReadFile(test::kDefaultFuzzy);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return test::WriteText(name, text);
}

std::string LoadError(const std::string& path) {
  auto p = LoadFuzzyParams(path);
  EXPECT_FALSE(p.ok());
  if (p.ok()) return "";
  EXPECT_EQ(p.error().message.rfind(path + ": ", 0), 0u) << p.error().message;
  EXPECT_EQ(p.error().message.find('\n'), std::string::npos) << "one line: " << p.error().message;
  return p.error().message;
}

TEST(FuzzyFile, DefaultFileLoadsAndValidates) {
  auto p = LoadFuzzyParams(test::kDefaultFuzzy);
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_TRUE(p->Validate().empty());
}

TEST(FuzzyFile, MissingFileIsAnError) {
  EXPECT_NE(LoadError("/nonexistent/no-such.yml").find("file not found"), std::string::npos);
}

TEST(FuzzyFile, UnknownVersionIsRejected) {
  const std::string m = LoadError(Variant("v2.yml", "version: 1", "version: 2"));
  EXPECT_NE(m.find("version"), std::string::npos) << m;
  EXPECT_NE(m.find("unsupported version 2"), std::string::npos) << m;
}

TEST(FuzzyFile, WrongFormatIsRejected) {
  const std::string m = LoadError(Variant("fmt.yml", "spinstrike-fuzzy", "spinstrike-robot"));
  EXPECT_NE(m.find("'format'"), std::string::npos) << m;
}

TEST(FuzzyFile, UnorderedSetsAreRejected) {
  const std::string m = LoadError(Variant("order.yml", "Z_ML: [ 15, 20, 20, 25 ]", "Z_ML: [ 22, 26, 26, 29 ]"));
  EXPECT_NE(m.find("z_hp_cm.sets: must be ordered"), std::string::npos) << m;
}

TEST(FuzzyFile, BreakPointsOutOfOrderInsideASetAreRejected) {
  const std::string m = LoadError(Variant("abcd.yml", "B_M:  [ 12, 20, 20, 28 ]", "B_M:  [ 12, 20, 18, 28 ]"));
  EXPECT_NE(m.find("backspin.tilt_deg.sets.B_M: break points must satisfy a <= b <= c <= d"), std::string::npos) << m;
}

TEST(FuzzyFile, GapBetweenSetsIsRejected) {
  const std::string m = LoadError(Variant("gap.yml", "Z_M:  [ 20, 25, 25, 30 ]", "Z_M:  [ 25, 25.5, 25.5, 30 ]"));
  EXPECT_NE(m.find("Z_ML and Z_M do not overlap"), std::string::npos) << m;
}

TEST(FuzzyFile, MissingShoulderIsRejected) {
  const std::string m = LoadError(Variant("shoulder.yml", "Z_L:  [ 10, 10, 15, 20 ]", "Z_L:  [ 10, 12, 15, 20 ]"));
  EXPECT_NE(m.find("z_hp_cm.sets.Z_L: the set at the low end must be a shoulder"), std::string::npos) << m;
}

TEST(FuzzyFile, WrongRuleTableSizeIsRejected) {
  const std::string m = LoadError(
      Variant("rows.yml", "- [ T_MS, T_M,  T_M,  T_M,  T_MB ]", "- [ T_MS, T_M,  T_M,  T_M ]"));
  EXPECT_NE(m.find("topspin.rules[2] (Z_M): expected 5 labels (W_S..W_B), got 4"), std::string::npos) << m;
  const std::string m2 = LoadError(Variant("rows4.yml", "    - [ B_M,  B_MS, B_MS, B_S,  B_S  ]     # Z_H\n", ""));
  EXPECT_NE(m2.find("backspin.rules: expected 5 rows"), std::string::npos) << m2;
  EXPECT_NE(m2.find("got 4 rows"), std::string::npos) << m2;
}

TEST(FuzzyFile, UnknownOrForeignLabelInRulesIsRejected) {
  const std::string m = LoadError(Variant("label.yml", "- [ T_M,  T_MB, T_MB, T_MB, T_B  ]", "- [ T_M,  T_MB, B_MB, T_MB, T_XL ]"));
  EXPECT_NE(m.find("topspin.rules[4] (Z_H)[2] (W_M): unknown label 'B_MB'"), std::string::npos) << m;
  EXPECT_NE(m.find("[4] (W_B): unknown label 'T_XL'"), std::string::npos) << m;
}

TEST(FuzzyFile, NonFiniteNumberIsRejected) {
  const std::string m = LoadError(Variant("nan.yml", "W_M:  [ 0.375, 0.5, 0.5, 0.625 ]", "W_M:  [ 0.375, .nan, 0.5, 0.625 ]"));
  EXPECT_NE(m.find("topspin.spin_per_s.sets.W_M: expected finite numbers"), std::string::npos) << m;
}

TEST(FuzzyFile, WrongNumberOfBreakPointsAndUnknownKeysAreAllListed) {
  std::string text = *ReadFile(test::kDefaultFuzzy);
  text = std::regex_replace(text, std::regex("T_MB: \\[ -27, -21, -21, -15 \\]"), "T_MB: [ -27, -21, -15 ]");
  text += "gain: 3\n";
  const std::string m = LoadError(test::WriteText("many.yml", text));
  EXPECT_NE(m.find("topspin.tilt_deg.sets.T_MB: expected 4 break points"), std::string::npos) << m;
  EXPECT_NE(m.find("gain: unknown key"), std::string::npos) << m;
}

}  // namespace
}  // namespace spinstrike

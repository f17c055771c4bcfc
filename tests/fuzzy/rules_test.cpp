// The rule bases must be the paper's Tables 1 and 2 as printed; the tables below are
// typed from the paper (rows z_hp Z_L..Z_H, columns a_z/v_y W_S..W_B).
#include <gtest/gtest.h>

#include <sstream>

#include "spinstrike/io.hpp"
#include "test_util.hpp"

namespace spinstrike {
namespace {

const char* kTable1 =
    "T_S T_S T_MS T_MS T_M\n"
    "T_S T_MS T_MS T_M T_MB\n"
    "T_MS T_M T_M T_M T_MB\n"
    "T_M T_M T_M T_MB T_MB\n"
    "T_M T_MB T_MB T_MB T_B\n";
const char* kTable2 =
    "B_B B_MB B_MB B_MB B_M\n"
    "B_MB B_MB B_M B_M B_M\n"
    "B_MB B_MB B_M B_M B_MS\n"
    "B_MB B_M B_M B_MS B_S\n"
    "B_M B_MS B_MS B_S B_S\n";

std::string Print(const RuleTable& rules, SpinClass spin) {
  std::ostringstream s;
  for (const auto& row : rules) {
    for (size_t j = 0; j < row.size(); ++j)
      s << (j ? " " : "") << OutputLabels(spin)[static_cast<size_t>(row[j])];
    s << "\n";
  }
  return s.str();
}

TEST(FuzzyRules, BuiltInTablesAreThePapersTables) {
  EXPECT_EQ(Print(PaperRuleTable(SpinClass::kTop), SpinClass::kTop), kTable1);
  EXPECT_EQ(Print(PaperRuleTable(SpinClass::kBack), SpinClass::kBack), kTable2);
}

TEST(FuzzyRules, DefaultParameterFileHoldsThePapersTablesVerbatim) {
  const FuzzyParams p = test::DefaultParams();
  EXPECT_EQ(Print(p.top.rules, SpinClass::kTop), kTable1);
  EXPECT_EQ(Print(p.back.rules, SpinClass::kBack), kTable2);
}

TEST(FuzzyRules, SaveAndLoadKeepTablesAndSetsExactly) {
  const FuzzyParams p = test::DefaultParams();
  const std::string path = test::TempPath("roundtrip.yml");
  ASSERT_TRUE(SaveFuzzyParams(path, p, "fuzzy_test", {test::kDefaultFuzzy}).ok());
  auto q = LoadFuzzyParams(path);
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_EQ(Print(q->top.rules, SpinClass::kTop), kTable1);
  EXPECT_EQ(Print(q->back.rules, SpinClass::kBack), kTable2);
  for (int k = 0; k < kFuzzySets; ++k) {
    const auto i = static_cast<size_t>(k);
    EXPECT_EQ(q->z_hp_cm.sets[i].c, p.z_hp_cm.sets[i].c);
    EXPECT_EQ(q->back.spin_per_s.sets[i].a, p.back.spin_per_s.sets[i].a);
    EXPECT_EQ(q->top.tilt_deg.sets[i].d, p.top.tilt_deg.sets[i].d);
  }
  auto text = ReadFile(path);
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find("provenance"), std::string::npos);
  EXPECT_NE(text->find("command: fuzzy_test"), std::string::npos) << *text;
}

}  // namespace
}  // namespace spinstrike

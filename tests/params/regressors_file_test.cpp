// regressors.yml / physics.yml: the paper's Eq. 9-12 file, round trips and bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

const std::string kPaperFile = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-regressors.yml";

std::string Temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("spinstrike_fit_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string PaperText() { return *ReadFile(kPaperFile); }

FeatureVector Features(double z11, double y11, double vz11, double vy11, double az_vy11) {
  PlaneFeatures f;
  f.x2 = 1.0;
  f.y2 = 290.0;
  f.x11 = 4.0;
  f.y11 = y11;
  f.z11 = z11;
  f.vz11 = vz11;
  f.vy11 = vy11;
  f.az_vy11 = az_vy11;
  f.az11 = az_vy11 * vy11;
  return MakeFeatures(f, -42.0, nullptr);
}

TEST(PaperRegressors, ReproduceHandComputedValuesOfEquationsNineToTwelve) {
  auto file = LoadRegressors(kPaperFile);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->regs.primary, PredictorKind::kPaper);
  EXPECT_DOUBLE_EQ(file->regs.y_hp_cm, -42.0);
  // Hand-computed from the paper's printed coefficients.
  const Prediction top = PredictPaper(file->regs, SpinClass::kTop, Features(45, 195, -60, -560, 0.8));
  ASSERT_TRUE(top.ok);
  EXPECT_NEAR(top.z_hp_cm, 44.6451, 1e-9);   // Eq. 9
  EXPECT_NEAR(top.t_h_ms, 654.7768, 1e-9);   // Eq. 11
  EXPECT_NEAR(top.x_hp_cm, 4.0 + 3.0 / (195.0 - 290.0) * (-42.0 - 195.0), 1e-12);  // Eq. 6
  const Prediction back = PredictPaper(file->regs, SpinClass::kBack, Features(45, 195, -60, -560, -0.4));
  EXPECT_NEAR(back.z_hp_cm, 26.422, 1e-9);   // Eq. 10
  EXPECT_NEAR(back.t_h_ms, 881.1734, 1e-9);  // Eq. 12
  // Spin "none" uses the topspin models (documented choice).
  const Prediction none = PredictPaper(file->regs, SpinClass::kNone, Features(45, 195, -60, -560, 0.8));
  EXPECT_DOUBLE_EQ(none.z_hp_cm, top.z_hp_cm);
}

TEST(RegressorsFile, RoundTripsThroughSaveAndLoad) {
  auto file = LoadRegressors(kPaperFile);
  ASSERT_TRUE(file.ok());
  file->split["top_test"] = {3, 5, 8};
  file->scores["top.paper.z_hp"].test = {3, 1.5, 2.0};
  file->regs.estimator.kw_prior_along_sd_per_s = 0.03;
  file->regs.estimator.kw_prior_vertical_sd_per_s = 0.02;
  const std::string path = Temp("roundtrip.yml");
  ASSERT_TRUE(SaveRegressors(path, *file).ok());
  auto back = LoadRegressors(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->regs.models[0].paper_t_h.coef, file->regs.models[0].paper_t_h.coef);
  EXPECT_EQ(back->split["top_test"], (std::vector<int>{3, 5, 8}));
  EXPECT_DOUBLE_EQ(back->scores["top.paper.z_hp"].test.mae, 1.5);
  EXPECT_DOUBLE_EQ(back->regs.estimator.kw_prior_along_sd_per_s, 0.03);
  EXPECT_DOUBLE_EQ(back->regs.estimator.kw_prior_vertical_sd_per_s, 0.02);
}

// The learned bounce: coefficients, activity and scores round trip; an inactive half keeps
// no coefficients.
TEST(RegressorsFile, RoundTripsTheLearnedBounce) {
  auto file = LoadRegressors(kPaperFile);
  ASSERT_TRUE(file.ok());
  BounceCorrection& c = file->regs.learned_bounce[static_cast<size_t>(TableHalf::kRobot)];
  c.active = true;
  c.bounces = 40;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 7; ++j) c.coef(i, j) = 0.01 * (7 * i + j) - 0.1;
  file->bounce_source = "learned";
  file->bounce_scores[0].test_learned_cm_s = 12.5;
  file->bounce_scores[1].test_nakashima_cm_s = std::nan("");
  const std::string path = Temp("bounce.yml");
  ASSERT_TRUE(SaveRegressors(path, *file).ok());
  auto back = LoadRegressors(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  const BounceCorrection& b = back->regs.learned_bounce[0];
  EXPECT_TRUE(b.active);
  EXPECT_EQ(b.bounces, 40);
  EXPECT_TRUE(b.coef.isApprox(c.coef, 1e-15));
  EXPECT_FALSE(back->regs.learned_bounce[1].active);
  EXPECT_EQ(back->bounce_source, "learned");
  EXPECT_DOUBLE_EQ(back->bounce_scores[0].test_learned_cm_s, 12.5);
  EXPECT_TRUE(std::isnan(back->bounce_scores[1].test_nakashima_cm_s));
  // The point-11 physics is untouched: the refinement alone applies the learned bounce.
  EXPECT_FALSE(back->regs.physics.bounce[0].active);
}

void ExpectLoadError(const std::string& text, const std::string& name, const std::string& expected) {
  const std::string path = Temp(name);
  ASSERT_TRUE(WriteFileAtomically(path, text).ok());
  auto f = LoadRegressors(path);
  ASSERT_FALSE(f.ok()) << name;
  EXPECT_NE(f.error().message.find(path), std::string::npos) << f.error().message;
  EXPECT_NE(f.error().message.find(expected), std::string::npos) << f.error().message;
}

TEST(RegressorsFile, RejectsAnotherVersionOrFormatNamingTheKey) {
  std::string t = PaperText();
  t.replace(t.find("version: 1"), 10, "version: 2");
  ExpectLoadError(t, "v2.yml", "key 'version': unsupported version 2");
  t = PaperText();
  t.replace(t.find("format: spinstrike-regressors"), 29, "format: spinstrike-fuzzy");
  ExpectLoadError(t, "fuzzy.yml", "key 'format': expected 'spinstrike-regressors'");
}

TEST(RegressorsFile, RejectsUnknownFeaturesWrongCoefficientCountsAndMissingClasses) {
  std::string t = PaperText();
  t.replace(t.find("az_vy11 ]"), 9, "az_vz11 ]");
  ExpectLoadError(t, "feature.yml", "models.top.paper.z_hp.features: unknown feature 'az_vz11'");
  t = PaperText();
  t.replace(t.find(", -0.379 ]"), 10, " ]");
  ExpectLoadError(t, "coef.yml", "models.top.paper.z_hp.coef: expected 6 numbers");
  t = PaperText();
  t = t.substr(0, t.find("  back:"));
  ExpectLoadError(t, "noback.yml", "models.back: missing");
  t = PaperText() + "typo_key: 1\n";
  ExpectLoadError(t, "typo.yml", "typo_key: unknown key");
}

TEST(RegressorsFile, RoundTripsTheSpinPriorAndRejectsABadOne) {
  auto file = LoadRegressors(kPaperFile);
  ASSERT_TRUE(file.ok());
  LearnedSpinPrior& p = file->regs.spin_prior;
  p.active = true;
  p.throws = 150;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) p.coef(i, j) = 0.01 * (4 * i + j) - 0.05;
  p.sd_per_s = {0.13, 0.2, 0.12};
  file->spin_prior_r2 = {0.7, 0.6, 0.5};
  const std::string path = Temp("spin_prior.yml");
  ASSERT_TRUE(SaveRegressors(path, *file).ok());
  auto back = LoadRegressors(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->regs.spin_prior.active);
  EXPECT_EQ(back->regs.spin_prior.throws, 150);
  EXPECT_TRUE(back->regs.spin_prior.coef.isApprox(p.coef, 1e-15));
  EXPECT_TRUE(back->regs.spin_prior.sd_per_s.isApprox(p.sd_per_s, 1e-15));
  EXPECT_DOUBLE_EQ(back->spin_prior_r2[1], 0.6);
  // Bad files name the key.
  std::string t = *ReadFile(path);
  std::string bad = t;
  bad.replace(bad.find("sd_per_s: ["), 11, "sd_per_s: [ -1.0, ");
  ExpectLoadError(bad, "sp_sd.yml", "spin_prior.sd_per_s");
  ExpectLoadError(PaperText() + "spin_prior:\n   active: 1\n   throws: 5\n   coef: [ 1.0 ]\n   sd_per_s: [ 0.1, 0.1, 0.1 ]\n",
                  "sp_coef.yml", "spin_prior.coef: expected 12 numbers");
  ExpectLoadError(PaperText() + "spin_prior:\n   active: 2\n", "sp_active.yml", "spin_prior.active: expected 0 or 1");
  ExpectLoadError(PaperText() + "spin_prior:\n   active: 1\n", "sp_missing.yml", "spin_prior.coef");
  ExpectLoadError(PaperText() + "spin_prior:\n   activ: 1\n", "sp_typo.yml", "spin_prior.activ: unknown key");
}

TEST(RegressorsFile, RejectsABadLearnedBounceNamingTheKey) {
  const std::string ok = "bounce:\n   robot:\n      active: 1\n      bounces: 20\n      coef: [ " +
                         [] {
                           std::string c;
                           for (int i = 0; i < 21; ++i) c += std::string(i ? ", " : "") + "0.01";
                           return c;
                         }() + " ]\n";
  {
    const std::string path = Temp("bounce_ok.yml");
    ASSERT_TRUE(WriteFileAtomically(path, PaperText() + ok).ok());
    auto f = LoadRegressors(path);
    ASSERT_TRUE(f.ok()) << f.error().message;
    EXPECT_TRUE(f->regs.learned_bounce[0].active);
    EXPECT_DOUBLE_EQ(f->regs.learned_bounce[0].coef(2, 6), 0.01);
  }
  std::string t = ok;
  t.replace(t.find("0.01, "), 6, "");
  ExpectLoadError(PaperText() + t, "bounce_count.yml", "bounce.robot.coef: expected 21 numbers");
  t = ok;
  t.replace(t.find("0.01"), 4, "99.0");
  ExpectLoadError(PaperText() + t, "bounce_big.yml", "bounce.robot.coef: expected |values| <= 20");
  t = ok;
  t.replace(t.find("0.01"), 4, ".nan");
  ExpectLoadError(PaperText() + t, "bounce_nan.yml", "bounce.robot.coef");
  t = ok;
  t.replace(t.find("active: 1"), 9, "active: 3");
  ExpectLoadError(PaperText() + t, "bounce_active.yml", "bounce.robot.active: expected 0 or 1");
  ExpectLoadError(PaperText() + "bounce:\n   middle:\n      active: 0\n", "bounce_half.yml",
                  "bounce.middle: unknown key");
  ExpectLoadError(PaperText() + "bounce: 3\n", "bounce_scalar.yml", "bounce: expected a map");
}

TEST(PhysicsFile, RoundTripsAndRejectsOutOfRangeConstants) {
  PhysicsFile f;
  f.physics.ball.k_drag_per_m = 0.13;
  f.physics.table.restitution = 0.91;
  f.flights = 12;
  const std::string path = Temp("physics.yml");
  ASSERT_TRUE(SavePhysics(path, f).ok());
  auto back = LoadPhysics(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_DOUBLE_EQ(back->physics.ball.k_drag_per_m, 0.13);
  EXPECT_EQ(back->flights, 12);
  std::string t = *ReadFile(path);
  t.replace(t.find("restitution: "), 13, "restitution: 1.5 #");
  ASSERT_TRUE(WriteFileAtomically(path, t).ok());
  auto bad = LoadPhysics(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("physics.restitution: expected (0, 1]"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace spinstrike

// The controller's inference: exact centroid against analytic values and a brute-force
// integral, the paper's trends at the input sets' centres, clamping and bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.hpp"

namespace spinstrike {
namespace {

// Brute force: midpoint rule with n cells of the aggregate over the output universe.
double SampledCentroid(const FuzzyVariable& out, const std::array<double, kFuzzySets>& strength, int n) {
  const double h = (out.max - out.min) / n;
  long double area = 0, moment = 0;
  for (int i = 0; i < n; ++i) {
    const double y = out.min + (i + 0.5) * h;
    const double mu = AggregateMembership(out, strength, y);
    area += mu;
    moment += mu * y;
  }
  return static_cast<double>(moment / area);
}

TEST(FuzzyCentroid, SingleFullTriangleHasItsGeometricCentroid) {
  const FuzzyParams p = test::DefaultParams();
  const FuzzyVariable& out = p.back.tilt_deg;  // B_M = [12, 20, 20, 28]
  std::array<double, kFuzzySets> w{};
  w[2] = 1.0;
  const MembershipSet& t = out.sets[2];
  EXPECT_NEAR(ExactCentroid(out, w), (t.a + t.b + t.d) / 3.0, 1e-12);
}

TEST(FuzzyCentroid, ClippedShoulderMatchesHandIntegral) {
  // B_S = [0, 0, 4, 12] clipped at 0.5: plateau 0.5 on [0, 8], ramp down to 0 at 12.
  const FuzzyParams p = test::DefaultParams();
  std::array<double, kFuzzySets> w{};
  w[0] = 0.5;
  const double area = 0.5 * 8 + 0.5 * 0.5 * 4;
  // mu(y) = (12 - y) / 8 on [8, 12]: moment = int y (12 - y)/8 = [6y^2 - y^3/3]/8.
  const double ramp = ((6 * 144 - 1728 / 3.0) - (6 * 64 - 512 / 3.0)) / 8.0;
  EXPECT_NEAR(ExactCentroid(p.back.tilt_deg, w), (0.5 * 32 + ramp) / area, 1e-12);
}

TEST(FuzzyCentroid, ExactCentroidEqualsBruteForceIntegralWithin1e9) {
  const FuzzyParams p = test::DefaultParams();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    std::array<double, kFuzzySets> w{};
    for (auto& x : w) {
      const double r = u(rng);
      x = r < 0.3 ? 0.0 : (r > 0.9 ? 1.0 : u(rng));  // zeros, ones and clipped levels
    }
    if (trial == 0) w = {0, 0.4, 0, 0.4, 0};  // disjoint plateaus with a dip between them
    bool any = false;
    for (double x : w) any = any || x > 0;
    if (!any) w[2] = 0.7;
    for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
      const FuzzyVariable& out = p.For(spin).tilt_deg;
      EXPECT_NEAR(ExactCentroid(out, w), SampledCentroid(out, w, 1'000'000), 1e-9) << "trial " << trial;
    }
  }
}

TEST(FuzzyCentroid, NoActiveSetGivesNaN) {
  const FuzzyParams p = test::DefaultParams();
  EXPECT_TRUE(std::isnan(ExactCentroid(p.top.tilt_deg, {})));
}

// Core centres of the five sets of a variable, in label order.
std::array<double, kFuzzySets> Centres(const FuzzyVariable& v) {
  std::array<double, kFuzzySets> c{};
  for (size_t i = 0; i < c.size(); ++i) c[i] = 0.5 * (v.sets[i].b + v.sets[i].c);
  return c;
}

// Tilt magnitude (both classes tilt away from 0: topspin closes, backspin opens).
double Magnitude(const TiltController& ctl, SpinClass spin, double z, double s) {
  const TiltResult r = ctl.Evaluate(spin, z, s);
  EXPECT_EQ(r.status, TiltStatus::kOk);
  return std::fabs(r.tilt_deg);
}

TEST(FuzzyTilt, TopspinClosesAndBackspinOpensTheFace) {
  auto ctl = TiltController::Create(test::DefaultParams());
  ASSERT_TRUE(ctl.ok()) << ctl.error().message;
  EXPECT_LT(ctl->Evaluate(SpinClass::kTop, 30, 0.5).tilt_deg, 0.0);
  EXPECT_GT(ctl->Evaluate(SpinClass::kBack, 20, 0.4).tilt_deg, 0.0);
}

TEST(FuzzyTilt, TopspinHigherContactNeedsMoreTilt) {
  auto ctl = TiltController::Create(test::DefaultParams());
  ASSERT_TRUE(ctl.ok());
  const auto z = Centres(ctl->params().z_hp_cm);
  for (double s : Centres(ctl->params().top.spin_per_s)) {
    for (size_t i = 0; i + 1 < z.size(); ++i)
      EXPECT_LE(Magnitude(*ctl, SpinClass::kTop, z[i], s), Magnitude(*ctl, SpinClass::kTop, z[i + 1], s) + 1e-12);
    EXPECT_LT(Magnitude(*ctl, SpinClass::kTop, z.front(), s), Magnitude(*ctl, SpinClass::kTop, z.back(), s));
  }
}

TEST(FuzzyTilt, BackspinHigherContactNeedsLessTilt) {
  auto ctl = TiltController::Create(test::DefaultParams());
  ASSERT_TRUE(ctl.ok());
  const auto z = Centres(ctl->params().z_hp_cm);
  for (double s : Centres(ctl->params().back.spin_per_s)) {
    for (size_t i = 0; i + 1 < z.size(); ++i)
      EXPECT_GE(Magnitude(*ctl, SpinClass::kBack, z[i], s) + 1e-12, Magnitude(*ctl, SpinClass::kBack, z[i + 1], s));
    EXPECT_GT(Magnitude(*ctl, SpinClass::kBack, z.front(), s), Magnitude(*ctl, SpinClass::kBack, z.back(), s));
  }
}

TEST(FuzzyTilt, StrongerSpinNeedsMoreTiltForBothClasses) {
  auto ctl = TiltController::Create(test::DefaultParams());
  ASSERT_TRUE(ctl.ok());
  for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
    auto s = Centres(ctl->params().For(spin).spin_per_s);
    std::sort(s.begin(), s.end());  // by strength |a_z/v_y|, whatever the label order
    for (double z : Centres(ctl->params().z_hp_cm)) {
      for (size_t j = 0; j + 1 < s.size(); ++j)
        EXPECT_LE(Magnitude(*ctl, spin, z, s[j]), Magnitude(*ctl, spin, z, s[j + 1]) + 1e-12)
            << ToString(spin) << " z " << z << " s " << s[j];
      EXPECT_LT(Magnitude(*ctl, spin, z, s.front()), Magnitude(*ctl, spin, z, s.back())) << ToString(spin);
    }
  }
}

TEST(FuzzyTilt, OutOfRangeInputsAreClampedToTheUniverse) {
  auto ctl = TiltController::Create(test::DefaultParams());
  ASSERT_TRUE(ctl.ok());
  const auto& p = ctl->params();
  const TiltResult low = ctl->Evaluate(SpinClass::kTop, p.z_hp_cm.min - 25, p.top.spin_per_s.max + 3);
  const TiltResult edge = ctl->Evaluate(SpinClass::kTop, p.z_hp_cm.min, p.top.spin_per_s.max);
  EXPECT_TRUE(low.z_clamped && low.spin_clamped);
  EXPECT_FALSE(edge.z_clamped || edge.spin_clamped);
  EXPECT_EQ(low.tilt_deg, edge.tilt_deg);
  // The sign of a_z/v_y is dropped: backspin's negative a_z/v_y reads as its strength.
  EXPECT_EQ(ctl->Evaluate(SpinClass::kBack, 22, -0.45).tilt_deg, ctl->Evaluate(SpinClass::kBack, 22, 0.45).tilt_deg);
}

TEST(FuzzyTilt, NonFiniteInputsReturnAStatusNotANumber) {
  auto ctl = TiltController::Create(test::DefaultParams());
  ASSERT_TRUE(ctl.ok());
  EXPECT_EQ(ctl->Evaluate(SpinClass::kTop, std::nan(""), 0.5).status, TiltStatus::kNonFiniteInput);
  EXPECT_EQ(ctl->Evaluate(SpinClass::kBack, 20, INFINITY).status, TiltStatus::kNonFiniteInput);
}

TEST(FuzzyTilt, CreateRejectsInvalidParameters) {
  FuzzyParams p = test::DefaultParams();
  p.top.rules[1][2] = 7;
  std::swap(p.z_hp_cm.sets[1], p.z_hp_cm.sets[2]);
  auto ctl = TiltController::Create(p);
  ASSERT_FALSE(ctl.ok());
  EXPECT_NE(ctl.error().message.find("z_hp_cm.sets"), std::string::npos) << ctl.error().message;
  EXPECT_NE(ctl.error().message.find("topspin.rules[1][2]"), std::string::npos) << ctl.error().message;
}

}  // namespace
}  // namespace spinstrike

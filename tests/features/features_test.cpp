// Point-11 features and the spin classifier against flights integrated by lib/physics
// (drag + Magnus, the simulator's own model) with known spin, sampled at 60 and 180 Hz.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "spinstrike/features.hpp"
#include "spinstrike/physics.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

struct Flight {
  std::vector<WorldPoint> points;      // measured (noisy)
  std::vector<BallState> truth;        // true state at each sample
};

// A serve from the launcher end (y = 300 cm, z = 40 cm) toward -Y with spin w (rad/s),
// sampled at fps with Gaussian position noise.
Flight Serve(double fps, double elevation_deg, double speed_cm_s, const Eigen::Vector3d& w_radps, double noise_cm,
             Rng& rng, int samples = 40) {
  BallModel ball;  // k_D 0.14, k_M 0.002
  BallState s;
  s.p_m = {0.0, 3.0, 0.4};
  const double e = DegToRad(elevation_deg);
  s.v_mps = CmToM(speed_cm_s) * Eigen::Vector3d(0.0, -std::cos(e), std::sin(e));
  s.w_radps = w_radps;
  Flight f;
  const double period = 1.0 / fps;
  const int sub = 20;
  double t = 0.0;
  for (int i = 0; i < samples; ++i) {
    f.truth.push_back(s);
    f.points.push_back({SToMs(t), MToCm(s.p_m.x()) + noise_cm * rng.Normal(), MToCm(s.p_m.y()) + noise_cm * rng.Normal(),
                        MToCm(s.p_m.z()) + noise_cm * rng.Normal()});
    for (int k = 0; k < sub; ++k) s = Rk4Step(ball, s, period / sub);
    t += period;
  }
  return f;
}

// The Magnus part of a_z at a true state, cm/s^2 (what az11 estimates).
double TrueAz(const BallState& s) { return MToCm(BallModel{}.k_magnus_per_rad * s.w_radps.cross(s.v_mps).z()); }

const Eigen::Vector3d kTopspin(250.0, 0.0, 0.0);  // w x v with v ~ -Y gives a_z < 0
const Eigen::Vector3d kBackspin(-250.0, 0.0, 0.0);

TEST(Features, NoiseFreeDragOnlyFlightHasNoUnexplainedAcceleration) {
  Rng rng(1);
  const Flight f = Serve(60, 12, 700, Eigen::Vector3d::Zero(), 0.0, rng);
  PointFeatures out;
  ASSERT_EQ(ComputeFeatures(f.points.data(), 11, FeatureOptions{}, &out), FitStatus::kOk);
  EXPECT_NEAR(out.az11, 0.0, 0.5);
  EXPECT_NEAR(out.vy11, MToCm(f.truth[10].v_mps.y()), 0.05);
  EXPECT_NEAR(out.vz11, MToCm(f.truth[10].v_mps.z()), 0.05);
  EXPECT_NEAR(out.z11, MToCm(f.truth[10].p_m.z()), 1e-3);
  EXPECT_DOUBLE_EQ(out.t11_ms, f.points[10].t_ms);
}

TEST(Features, NoiseFreeTopspinRecoversTheMagnusAccelerationAtPoint11) {
  Rng rng(1);
  const Flight f = Serve(60, 14, 720, kTopspin, 0.0, rng);
  PointFeatures out;
  ASSERT_EQ(ComputeFeatures(f.points.data(), 11, FeatureOptions{}, &out), FitStatus::kOk);
  const double truth = TrueAz(f.truth[10]);
  EXPECT_LT(truth, -200.0);
  // a_extra is constant in the model while Magnus varies slowly with v: a few percent.
  EXPECT_NEAR(out.az11, truth, 0.03 * std::abs(truth));
  EXPECT_LT(out.az11, 0.0);
  EXPECT_GT(out.az_vy11, 0.0);  // INTERFACES.md: topspin gives az_vy11 > 0
  EXPECT_NEAR(out.az_vy11, out.az11 / out.vy11, 1e-12);
}

TEST(Features, DragModelFitIsLessBiasedThanARawQuadratic) {
  Rng rng(1);
  const Flight f = Serve(60, 9, 650, kBackspin, 0.0, rng);
  const double truth = TrueAz(f.truth[10]);
  FeatureOptions drag, poly;
  poly.method = AccelerationFit::kPolynomial;
  PointFeatures a, b;
  ASSERT_EQ(ComputeFeatures(f.points.data(), 11, drag, &a), FitStatus::kOk);
  ASSERT_EQ(ComputeFeatures(f.points.data(), 11, poly, &b), FitStatus::kOk);
  EXPECT_LT(std::abs(a.az11 - truth), std::abs(b.az11 - truth));
  EXPECT_LT(std::abs(a.vy11 - MToCm(f.truth[10].v_mps.y())), std::abs(b.vy11 - MToCm(f.truth[10].v_mps.y())));
}

// mrcal-style: on noisy synthetic data the error spread matches the fit's own standard error.
TEST(Features, NoisyAz11IsUnbiasedAndItsStandardErrorMatchesTheSpread) {
  Rng rng(7);
  const int trials = 300;
  double sum = 0, sum2 = 0, sd_sum = 0;
  for (int i = 0; i < trials; ++i) {
    const Flight f = Serve(60, 14, 720, kTopspin, 0.3, rng);
    PointFeatures out;
    ASSERT_EQ(ComputeFeatures(f.points.data(), 11, FeatureOptions{}, &out), FitStatus::kOk);
    const double err = out.az11 - TrueAz(f.truth[10]);
    sum += err;
    sum2 += err * err;
    sd_sum += out.az11_sd;
  }
  const double mean = sum / trials, sd = std::sqrt(sum2 / trials - mean * mean), reported = sd_sum / trials;
  EXPECT_LT(std::abs(mean), 4.0 * sd / std::sqrt(trials) + 10.0);
  EXPECT_GT(reported / sd, 0.7);
  EXPECT_LT(reported / sd, 1.4);
  // PHYSICS.md: ~246 x position noise (per m) for a quadratic over 11 samples at 60 Hz;
  // 0.3 cm -> ~74 cm/s^2 (ballpark, our fit ends at point 11).
  EXPECT_LT(sd, 400.0);
  EXPECT_GT(sd, 30.0);
}

TEST(Features, WindowAndOrderAreValidated) {
  FeatureOptions o;
  EXPECT_TRUE(o.Validate().empty());
  o.window = 12;
  EXPECT_EQ(o.Validate().at(0).rfind("window:", 0), 0u);
  o.window = 4;
  EXPECT_EQ(o.Validate().at(0).rfind("window:", 0), 0u);
  o = FeatureOptions{};
  o.method = AccelerationFit::kPolynomial;
  o.order = 6;
  o.model.gravity_m_s2 = -1;
  // Every violation, not the first: the order and the gravity.
  const Violations v = o.Validate();
  ASSERT_EQ(v.size(), 2u) << ViolationError("features", v).message;
  EXPECT_EQ(v[0].rfind("order:", 0), 0u);
  EXPECT_EQ(v[1].rfind("gravity_m_s2:", 0), 0u);
  AccelerationFit m;
  EXPECT_TRUE(FromString("polynomial", &m));
  EXPECT_FALSE(FromString("spline", &m));
}

TEST(Features, BadPointsGiveAStatusNotACrash) {
  Rng rng(1);
  Flight f = Serve(60, 12, 700, kTopspin, 0.0, rng);
  PointFeatures out;
  EXPECT_EQ(ComputeFeatures(f.points.data(), 10, FeatureOptions{}, &out), FitStatus::kTooFewPoints);
  std::vector<WorldPoint> bad = f.points;
  bad[5].z_cm = std::nan("");
  EXPECT_EQ(ComputeFeatures(bad.data(), 11, FeatureOptions{}, &out), FitStatus::kNotFinite);
  bad = f.points;
  bad[6].t_ms = bad[5].t_ms;
  EXPECT_EQ(ComputeFeatures(bad.data(), 11, FeatureOptions{}, &out), FitStatus::kBadTimes);
  bad = f.points;
  for (auto& p : bad) p.t_ms = 0;  // all at one time
  EXPECT_NE(ComputeFeatures(bad.data(), 11, FeatureOptions{}, &out), FitStatus::kOk);
  EXPECT_EQ(ClassifySpin(f.points.data(), 3, SpinOptions{}).status, FitStatus::kTooFewPoints);
  // A fit over fewer than min_points points does not classify either.
  SpinOptions eight;
  eight.min_points = 8;
  const DragFit six = FitDragModel(DragModel{}, f.points.data(), 6, f.points[5].t_ms);
  ASSERT_TRUE(six.ok());
  EXPECT_EQ(ClassifySpin(six, eight).status, FitStatus::kTooFewPoints);
  EXPECT_EQ(ClassifySpin(six, eight).spin, SpinClass::kNone);
}

TEST(Features, PropagateForwardThenBackwardReturnsToTheStart) {
  ModelState s;
  s.p_cm = {0, 300, 40};
  s.v_cm_s = {10, -700, 150};
  const Eigen::Vector3d a(0, 0, -300);
  const ModelState there = Propagate(DragModel{}, s, 250.0, a);
  const ModelState back = Propagate(DragModel{}, there, 0.0, a);
  EXPECT_LT((back.p_cm - s.p_cm).norm(), 1e-6);
  EXPECT_LT((back.v_cm_s - s.v_cm_s).norm(), 1e-6);
}

// The classifier over the pre-bounce flight (~0.3 s) at the paper's and the MPI rates.
void ExpectClassified(double fps, int samples) {
  Rng rng(11);
  int wrong = 0;
  for (int i = 0; i < 50; ++i) {
    const double noise = 0.3;  // PHYSICS.md: ~3 mm per frame
    const Flight top = Serve(fps, 14, 720, kTopspin * rng.Uniform(0.6, 1.2), noise, rng, samples);
    const Flight back = Serve(fps, 9, 640, kBackspin * rng.Uniform(0.6, 1.2), noise, rng, samples);
    const Flight none = Serve(fps, 12, 700, Eigen::Vector3d::Zero(), noise, rng, samples);
    const SpinResult t = ClassifySpin(top.points.data(), samples, SpinOptions{});
    const SpinResult b = ClassifySpin(back.points.data(), samples, SpinOptions{});
    const SpinResult n = ClassifySpin(none.points.data(), samples, SpinOptions{});
    wrong += t.spin != SpinClass::kTop;
    wrong += b.spin != SpinClass::kBack;
    wrong += n.spin != SpinClass::kNone;
    if (t.spin != SpinClass::kTop || b.spin != SpinClass::kBack || n.spin != SpinClass::kNone)
      std::printf("%g Hz: top %.0f/%.0f back %.0f/%.0f none %.0f/%.0f\n", fps, t.az_cm_s2, t.az_sd_cm_s2, b.az_cm_s2,
                  b.az_sd_cm_s2, n.az_cm_s2, n.az_sd_cm_s2);
  }
  EXPECT_EQ(wrong, 0) << fps << " Hz";
}

TEST(SpinClassifier, SeparatesTopBackAndNoSpinAt60Hz) { ExpectClassified(60, 18); }
TEST(SpinClassifier, SeparatesTopBackAndNoSpinAt180Hz) { ExpectClassified(180, 54); }

TEST(SpinClassifier, ClassNamesAreTheDatasetsSpellings) {
  EXPECT_STREQ(ToString(SpinClass::kTop), "top");
  EXPECT_STREQ(ToString(SpinClass::kBack), "back");
  EXPECT_STREQ(ToString(SpinClass::kNone), "none");
}

}  // namespace
}  // namespace spinstrike

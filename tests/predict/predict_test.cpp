// Runtime predictors against hand computations and the simulator's own integrator.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "spinstrike/physics.hpp"
#include "spinstrike/predict.hpp"

namespace spinstrike {
namespace {

PhysicsParams Physics() {
  PhysicsParams p;
  p.ball.k_drag_per_m = 0.14;
  p.ball.k_magnus_per_rad = 0.002;
  p.table.restitution = 0.9;
  p.table.friction = 0.25;
  return p;
}

// A topspin serve from the launcher end (SI).
BallState Serve(double spin_rad_s = 250.0) {
  BallState s;
  s.p_m = {0.02, 3.0, 0.40};
  s.v_mps = {0.05, -6.9, 1.8};
  s.w_radps = {spin_rad_s, 0.0, 0.0};
  return s;
}

FlightPath Truth(const PhysicsParams& p, const BallState& s) {
  FlightOptions o;
  o.step_s = 0.25e-3;
  o.hitting_plane_y_m = -0.42;
  return FlightPath::Integrate(p.ball, p.table, p.geometry, s, 0.0, o);
}

TEST(PaperXhp, IsTheStraightLineThroughPointsTwoAndElevenAtTheHittingPlane) {
  PlaneFeatures f;
  f.x2 = 1.0;
  f.y2 = 290.0;
  f.x11 = 4.0;
  f.y11 = 200.0;
  // slope (4 - 1) / (200 - 290) = -1/30; x = 4 + (-1/30)(-42 - 200) = 4 + 242/30
  EXPECT_NEAR(PaperXhp(f, -42.0), 4.0 + 242.0 / 30.0, 1e-12);
  f.y2 = f.y11;
  EXPECT_TRUE(std::isnan(PaperXhp(f, -42.0)));
}

TEST(LinearModel, EvaluatesBiasPlusWeightedFeaturesAndPropagatesNaN) {
  LinearModel m;
  m.features = {Feature::kZ11, Feature::kVy11};
  m.coef = {1.5, 2.0, -0.5};
  ASSERT_TRUE(m.Valid());
  FeatureVector x;
  x.fill(std::nan(""));
  x[static_cast<size_t>(Feature::kZ11)] = 3.0;
  x[static_cast<size_t>(Feature::kVy11)] = -600.0;
  EXPECT_DOUBLE_EQ(m.Evaluate(x), 1.5 + 6.0 + 300.0);
  x[static_cast<size_t>(Feature::kVy11)] = std::nan("");
  EXPECT_TRUE(std::isnan(m.Evaluate(x)));
  m.coef.pop_back();
  EXPECT_FALSE(m.Valid());
}

TEST(FeatureNames, RoundTripAndRejectUnknownNames) {
  for (int i = 0; i < kFeatureCount; ++i) {
    Feature f;
    ASSERT_TRUE(FeatureFromString(ToString(static_cast<Feature>(i)), &f));
    EXPECT_EQ(static_cast<int>(f), i);
  }
  Feature f;
  EXPECT_FALSE(FeatureFromString("z12", &f));
}

TEST(PropagateToPlane, AgreesWithTheSimulatorsFlightPathThroughTheBounce) {
  const PhysicsParams p = Physics();
  for (double spin : {250.0, -220.0, 0.0}) {
    BallState s = Serve(spin);
    if (spin < 0) s.v_mps = {0.0, -6.3, 1.2};
    const FlightPath truth = Truth(p, s);
    const FlightEvent* plane = truth.Find(FlightEventType::kHittingPlane);
    ASSERT_NE(plane, nullptr);
    ASSERT_EQ(truth.Count(FlightEventType::kTableBounce), 1);
    const PlaneCrossing c = PropagateToPlane(p, s, 0.0, -42.0, 1.0);
    ASSERT_TRUE(c.ok);
    EXPECT_EQ(c.bounces, 1);
    EXPECT_NEAR(c.x_cm, MToCm(plane->before.p_m.x()), 0.01) << spin;
    EXPECT_NEAR(c.z_cm, MToCm(plane->before.p_m.z()), 0.01) << spin;
    EXPECT_NEAR(c.t_ms, SToMs(plane->t_s), 0.01) << spin;
    EXPECT_NEAR(c.t_bounce_ms, SToMs(truth.Find(FlightEventType::kTableBounce)->t_s), 0.01);
  }
}

TEST(PropagateToPlane, FailsForABallMovingAwayFromTheRobot) {
  BallState s = Serve();
  s.v_mps.y() = 3.0;
  EXPECT_FALSE(PropagateToPlane(Physics(), s, 0.0, -42.0).ok);
}

// A topspin serve whose first contact with the table's plane is just past the robot's end
// line (y in [-12, -3] cm): found by speeding up Serve() until the bounce moves past y = 0.
BallState ServeLandingPastTheEndLine() {
  const PhysicsParams p = Physics();
  for (double vy = -6.9; vy > -12.0; vy -= 0.01) {
    BallState s = Serve(250.0);
    s.v_mps.y() = vy;
    const PlaneCrossing c = PropagateToPlane(p, s, 0.0, -42.0, 1.0, 2000.0, BounceMode::kInfinitePlane);
    if (c.ok && c.bounces == 1 && c.after_bounce.p_m.y() < -0.03 && c.after_bounce.p_m.y() > -0.12) return s;
  }
  ADD_FAILURE() << "no serve lands past the end line";
  return Serve(250.0);
}

TEST(PropagateToPlane, FirstBounceOutsideTheTableOnlyWhenAsked) {
  const PhysicsParams p = Physics();
  const BallState s = ServeLandingPastTheEndLine();
  const PlaneCrossing table = PropagateToPlane(p, s, 0.0, -42.0, 1.0);
  const PlaneCrossing plane = PropagateToPlane(p, s, 0.0, -42.0, 1.0, 2000.0, BounceMode::kInfinitePlane);
  // Inside the outline only: the ball passes the end line and falls (crossing below the table).
  EXPECT_EQ(table.bounces, 0);
  EXPECT_TRUE(!table.ok || table.z_cm < 0.0);
  // On the plane: it bounces past the end line and rises to the hitting plane.
  ASSERT_TRUE(plane.ok);
  EXPECT_EQ(plane.bounces, 1);
  EXPECT_LT(plane.after_bounce.p_m.y(), 0.0);
  EXPECT_GT(plane.z_cm, 5.0);
  // A serve that bounces on the table is the same either way.
  const PlaneCrossing a = PropagateToPlane(p, Serve(250.0), 0.0, -42.0, 1.0);
  const PlaneCrossing b = PropagateToPlane(p, Serve(250.0), 0.0, -42.0, 1.0, 2000.0, BounceMode::kInfinitePlane);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(a.z_cm, b.z_cm);
  EXPECT_EQ(a.t_ms, b.t_ms);
}

// A ball whose centre meets the table's plane within one radius of the side edge touches the
// table and bounces; one further out falls past it.
TEST(PropagateToPlane, AnEdgeBallBouncesAndABallPastTheEdgeFalls) {
  const PhysicsParams p = Physics();
  auto landing_at = [&](double past_edge_m) {
    BallState s;
    s.p_m = {0.5 * p.geometry.width_m + past_edge_m, 1.0, 0.10};
    s.v_mps = {0.0, -3.0, -1.0};
    return PropagateToPlane(p, s, 0.0, 20.0, 1.0);
  };
  EXPECT_GE(landing_at(0.01).bounces, 1);
  EXPECT_GE(landing_at(-0.01).bounces, 1);
  EXPECT_EQ(landing_at(0.03).bounces, 0);
}

TEST(ApplyTableBounce, IsNakashimaUnlessTheHalfHasACorrection) {
  PhysicsParams p = Physics();
  BallState robot_half;
  robot_half.p_m = {0.1, 0.8, p.ball.radius_m};
  robot_half.v_mps = {0.2, -4.0, -2.5};
  robot_half.w_radps = {150, 10, -20};
  BallState launcher_half = robot_half;
  launcher_half.p_m.y() = 2.0;
  const BallState naka = TableBounce(p.table, p.ball.radius_m, robot_half).state;
  EXPECT_EQ(ApplyTableBounce(p, robot_half).v_mps, naka.v_mps);
  BounceCorrection& c = p.bounce[static_cast<size_t>(TableHalf::kRobot)];
  c.active = true;
  c.coef(0, 0) = 0.1;   // +0.1 m/s sideways
  c.coef(1, 2) = 0.05;  // + 0.05 vy
  const BallState corrected = ApplyTableBounce(p, robot_half);
  EXPECT_NEAR(corrected.v_mps.x() - naka.v_mps.x(), 0.1, 1e-12);
  EXPECT_NEAR(corrected.v_mps.y() - naka.v_mps.y(), 0.05 * robot_half.v_mps.y(), 1e-12);
  EXPECT_EQ(corrected.v_mps.z(), naka.v_mps.z());
  EXPECT_EQ(corrected.w_radps, naka.w_radps);  // the spin stays Nakashima's
  EXPECT_EQ(ApplyTableBounce(p, launcher_half).v_mps, TableBounce(p.table, p.ball.radius_m, launcher_half).state.v_mps);
  // A correction that would keep the ball in the table is not applied.
  c.coef(2, 0) = -10.0;
  EXPECT_EQ(ApplyTableBounce(p, robot_half).v_mps, naka.v_mps);
  EXPECT_EQ(HalfAt(p.geometry, launcher_half.p_m), TableHalf::kLauncher);
  EXPECT_STREQ(ToString(TableHalf::kLauncher), "launcher");
}

std::vector<WorldPoint> Sample(const FlightPath& path, int n, double noise_cm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<WorldPoint> pts;
  for (int i = 0; i < n; ++i) {
    const double t = i / 60.0;
    const Eigen::Vector3d p = MToCm(1.0) * path.StateAt(t).p_m;
    pts.push_back({SToMs(t), p.x() + noise_cm * normal(rng), p.y() + noise_cm * normal(rng),
                   p.z() + noise_cm * normal(rng)});
  }
  return pts;
}

TEST(EstimateFlight, RecoversStateAndSpinFromExactPoints) {
  const PhysicsParams p = Physics();
  const BallState s = Serve(250.0);
  const FlightPath truth = Truth(p, s);
  const auto pts = Sample(truth, 11, 0.0, 1);
  EstimatorOptions o;
  o.kw_prior_sd_per_s = 5.0;  // weak prior: exact data decide
  o.step_ms = 1.0;
  const FlightEstimate e = EstimateFlight(p, pts.data(), 11, o);
  ASSERT_TRUE(e.ok);
  const BallState at = truth.StateAt(MsToS(pts.back().t_ms));
  EXPECT_LT((e.state.p_m - at.p_m).norm(), 1e-4);
  EXPECT_LT((e.state.v_mps - at.v_mps).norm(), 2e-3);
  // Only the spin across the velocity is observable in flight: k_M w_x = 0.5 /s.
  EXPECT_NEAR(e.kw_per_s.x(), 0.002 * 250.0, 0.01);
  EXPECT_LT(e.rms_cm, 0.01);
}

TEST(EstimateFlight, NoisyPointsGiveASpinEstimateWithinItsExpectedSpread) {
  // 0.3 cm noise on 11 points at 60 fps: sigma_a ~ 0.74 m/s^2 per axis (PHYSICS.md), so
  // k_M w_x = a_z / |v| scatters by ~0.1 /s. Check the mean and spread over 100 throws.
  const PhysicsParams p = Physics();
  const FlightPath truth = Truth(p, Serve(250.0));
  double sum = 0, sum2 = 0;
  const int n = 100;
  for (int k = 0; k < n; ++k) {
    const auto pts = Sample(truth, 11, 0.3, 100 + k);
    const FlightEstimate e = EstimateFlight(p, pts.data(), 11, EstimatorOptions{});
    ASSERT_TRUE(e.ok);
    sum += e.kw_per_s.x();
    sum2 += e.kw_per_s.x() * e.kw_per_s.x();
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.5, 0.06);  // the prior (0 +- 0.5) shrinks a little
  EXPECT_GT(sd, 0.03);
  EXPECT_LT(sd, 0.25);
}

TEST(EstimateFlight, AlongFlightAndVerticalPriorsShrinkOnlyTheirComponents) {
  // Noisy points of a serve with no spin along the flight and no sidespin: the isotropic
  // prior lets noise into kw_y and kw_z; the tight along/vertical priors keep them near 0
  // and leave the topspin component as it was.
  const PhysicsParams p = Physics();
  const FlightPath truth = Truth(p, Serve(250.0));
  EstimatorOptions iso, tight = iso;
  tight.kw_prior_along_sd_per_s = 0.01;
  tight.kw_prior_vertical_sd_per_s = 0.01;
  double iso_y = 0, tight_y = 0, iso_z = 0, tight_z = 0, dx = 0;
  const int n = 40;
  for (int k = 0; k < n; ++k) {
    const auto pts = Sample(truth, 11, 0.3, 500 + k);
    const FlightEstimate a = EstimateFlight(p, pts.data(), 11, iso);
    const FlightEstimate b = EstimateFlight(p, pts.data(), 11, tight);
    ASSERT_TRUE(a.ok && b.ok);
    iso_y += std::abs(a.kw_per_s.y()) / n, tight_y += std::abs(b.kw_per_s.y()) / n;
    iso_z += std::abs(a.kw_per_s.z()) / n, tight_z += std::abs(b.kw_per_s.z()) / n;
    dx += std::abs(a.kw_per_s.x() - b.kw_per_s.x()) / n;
  }
  EXPECT_LT(tight_y, 0.3 * iso_y) << iso_y << " " << tight_y;
  EXPECT_LT(tight_z, 0.3 * iso_z) << iso_z << " " << tight_z;
  EXPECT_LT(tight_y, 0.015);
  EXPECT_LT(dx, 0.05);
  EstimatorOptions bad;
  bad.kw_prior_along_sd_per_s = -1;
  ASSERT_EQ(bad.Validate().size(), 1u);
  EXPECT_EQ(bad.Validate()[0].rfind("kw_prior_along_sd_per_s", 0), 0u);
}

TEST(EstimateFlight, RejectsTooFewOrUnorderedPoints) {
  const PhysicsParams p = Physics();
  std::vector<WorldPoint> pts = {{0, 0, 300, 40}, {16, 0, 290, 41}};
  EXPECT_FALSE(EstimateFlight(p, pts.data(), 2, EstimatorOptions{}).ok);
  pts.push_back({10, 0, 280, 42});
  EXPECT_FALSE(EstimateFlight(p, pts.data(), 3, EstimatorOptions{}).ok);
}

TEST(PredictPhysics, ExactPointsReproduceTheExactCrossing) {
  Regressors regs;
  regs.physics = Physics();
  regs.estimator.kw_prior_sd_per_s = 5.0;
  regs.estimator.step_ms = 1.0;
  const BallState s = Serve(250.0);
  const FlightPath truth = Truth(regs.physics, s);
  auto pts = Sample(truth, 11, 0.0, 1);
  const PhysicsPrediction ph = PredictPhysics(regs, pts.data(), 11);
  ASSERT_TRUE(ph.prediction.ok);
  const FlightEvent* plane = truth.Find(FlightEventType::kHittingPlane);
  // w along the velocity is unobservable; with it 0 the prediction is exact here.
  EXPECT_NEAR(ph.prediction.z_hp_cm, MToCm(plane->before.p_m.z()), 0.2);
  EXPECT_NEAR(ph.prediction.x_hp_cm, MToCm(plane->before.p_m.x()), 0.2);
  EXPECT_NEAR(ph.prediction.t_h_ms, SToMs(plane->t_s) - pts[10].t_ms, 0.5);
}

TEST(PredictPhysics, AssumesTheServeBouncesEvenPastTheEndLine) {
  // Near the end line the 11-point estimate's bounce point is uncertain by centimetres; the
  // predictors assume the ball bounces (the robot strikes balls that do) instead of
  // predicting a fall past the table tens of centimetres off.
  Regressors regs;
  regs.physics = Physics();
  regs.estimator.kw_prior_sd_per_s = 5.0;
  regs.estimator.step_ms = 1.0;
  const BallState s = ServeLandingPastTheEndLine();
  auto pts = Sample(Truth(regs.physics, s), 11, 0.0, 1);
  const PhysicsPrediction ph = PredictPhysics(regs, pts.data(), 11);
  ASSERT_TRUE(ph.prediction.ok);
  EXPECT_EQ(ph.crossing.bounces, 1);
  const PlaneCrossing c = PropagateToPlane(regs.physics, s, 0.0, -42.0, 1.0, 2000.0, kPredictionBounce);
  EXPECT_NEAR(ph.prediction.z_hp_cm, c.z_cm, 0.2);
  EXPECT_NEAR(ph.prediction.t_h_ms, c.t_ms - pts[10].t_ms, 0.5);
}

}  // namespace
}  // namespace spinstrike

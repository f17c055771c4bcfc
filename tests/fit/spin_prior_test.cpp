// The spin prior learned from the throws: the regression of kw on the feature-point velocity
// and the estimator options it gives.
#include <gtest/gtest.h>

#include <random>

#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

TEST(FitSpinPrior, RecoversALinearLawAndItsScatter) {
  Eigen::Matrix<double, 3, 4> law;
  law << 0.1, 0.02, -0.05, 0.08,  //
      -0.02, 0.01, 0.0, 0.0,      //
      0.0, -0.03, 0.0, 0.01;
  const Eigen::Vector3d noise(0.03, 0.05, 0.02);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> v, kw;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d vi(0.3 * u(rng), -5.0 + u(rng), 1.0 + 0.5 * u(rng));
    Eigen::Vector4d x;
    x << 1.0, vi;
    v.push_back(vi);
    kw.push_back(law * x + Eigen::Vector3d(noise.x() * n(rng), noise.y() * n(rng), noise.z() * n(rng)));
  }
  LearnedSpinPrior prior;
  const SpinPriorScores sc = FitSpinPrior(v, kw, 20, &prior);
  ASSERT_TRUE(prior.active);
  EXPECT_EQ(sc.throws, 400);
  EXPECT_EQ(prior.throws, 400);
  // The law where the velocities are (its intercept alone trades against v_y's slope).
  for (const Eigen::Vector3d& vq : {Eigen::Vector3d(0, -5, 1), Eigen::Vector3d(0.2, -4.2, 1.4), Eigen::Vector3d(-0.2, -5.8, 0.6)}) {
    Eigen::Vector4d x;
    x << 1.0, vq;
    EXPECT_LT((prior.coef * x - law * x).cwiseAbs().maxCoeff(), 0.01) << vq.transpose();
  }
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(prior.sd_per_s(a), noise(a), 0.15 * noise(a)) << a;
  EXPECT_GT(sc.r2.x(), 0.3);
  EXPECT_LT(sc.r2.y(), 0.3);  // the y law is small next to its noise

  // The estimator options: the prior's mean at this velocity, its sds on the estimator's axes.
  EstimatorOptions base;
  const Eigen::Vector3d vq(0.1, -5.0, 1.2);
  const EstimatorOptions o = prior.Apply(base, vq);
  Eigen::Vector4d x;
  x << 1.0, vq;
  EXPECT_TRUE(o.kw_prior_per_s.isApprox(prior.coef * x));
  EXPECT_DOUBLE_EQ(o.kw_prior_sd_per_s, prior.sd_per_s.x());
  EXPECT_DOUBLE_EQ(o.kw_prior_along_sd_per_s, prior.sd_per_s.y());
  EXPECT_DOUBLE_EQ(o.kw_prior_vertical_sd_per_s, prior.sd_per_s.z());
  EXPECT_TRUE(o.Validate().empty());
  EXPECT_DOUBLE_EQ(o.position_sd_cm, base.position_sd_cm);
  // Inactive, or a velocity that is not finite: the estimator's own options.
  EXPECT_EQ(LearnedSpinPrior{}.Apply(base, vq).kw_prior_per_s, base.kw_prior_per_s);
  EXPECT_EQ(prior.Apply(base, Eigen::Vector3d::Constant(std::nan(""))).kw_prior_sd_per_s, base.kw_prior_sd_per_s);
}

TEST(FitSpinPrior, TooFewThrowsOrOneVelocityLeaveItInactive) {
  LearnedSpinPrior prior;
  prior.active = true;  // overwritten
  std::vector<Eigen::Vector3d> v(5, Eigen::Vector3d(0, -5, 1)), kw(5, Eigen::Vector3d(0.2, 0, 0));
  EXPECT_EQ(FitSpinPrior(v, kw, 20, &prior).throws, 5);
  EXPECT_FALSE(prior.active);
  v.assign(50, Eigen::Vector3d(0, -5, 1));  // every throw the same velocity: singular
  kw.assign(50, Eigen::Vector3d(0.2, 0, 0));
  FitSpinPrior(v, kw, 20, &prior);
  EXPECT_FALSE(prior.active);
  v[3].x() = std::nan("");
  FitSpinPrior(v, kw, 20, &prior);
  EXPECT_FALSE(prior.active);
}

std::vector<WorldPoint> ElevenNoisyPoints(const Regressors& regs, const BallState& s) {
  FlightOptions fo;
  const FlightPath path = FlightPath::Integrate(regs.physics.ball, regs.physics.table, regs.physics.geometry, s, 0.0, fo);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<WorldPoint> pts;
  for (int i = 0; i < 11; ++i) {
    const Eigen::Vector3d q = MToCm(1.0) * path.StateAt(i / 60.0).p_m;
    pts.push_back({i * 1000.0 / 60.0, q.x() + n(rng), q.y() + n(rng), q.z() + n(rng)});
  }
  return pts;
}

// With the prior, PredictPhysics fits twice and the second fit's spin sits nearer the prior's
// mean when 11 points say little; a served ball (first bounce on the launcher's half) keeps
// the estimator's prior.
TEST(PredictPhysics, ALearnedSpinPriorPullsThePointElevenSpinOfBallsBouncingOnTheRobotsHalf) {
  Regressors regs;
  BallState s;
  s.p_m = {0.0, 3.0, 0.3};
  s.v_mps = {0.0, -6.0, 0.8};
  s.w_radps = {150.0, 0.0, 0.0};
  Regressors with_prior = regs;
  with_prior.spin_prior.active = true;
  const double truth = regs.physics.ball.k_magnus_per_rad * 150.0;
  with_prior.spin_prior.coef(0, 0) = truth;  // the true kw_x, whatever v is
  with_prior.spin_prior.sd_per_s = Eigen::Vector3d::Constant(0.02);
  const std::vector<WorldPoint> pts = ElevenNoisyPoints(regs, s);
  const PhysicsPrediction plain = PredictPhysics(regs, pts.data(), 11);
  const PhysicsPrediction with = PredictPhysics(with_prior, pts.data(), 11);
  ASSERT_TRUE(plain.prediction.ok && with.prediction.ok);
  ASSERT_LT(with.crossing.after_bounce.p_m.y(), regs.physics.geometry.net_y_m);
  std::printf("kw_x at point 11: plain %.3f, with the prior %.3f, true %.3f 1/s\n", plain.flight.kw_per_s.x(),
              with.flight.kw_per_s.x(), truth);
  EXPECT_LT(std::abs(with.flight.kw_per_s.x() - truth), 0.5 * std::abs(plain.flight.kw_per_s.x() - truth) + 0.01);

  BallState served = s;
  served.v_mps = {0.0, -4.0, 0.3};
  const std::vector<WorldPoint> sp = ElevenNoisyPoints(regs, served);
  const PhysicsPrediction a = PredictPhysics(regs, sp.data(), 11), b = PredictPhysics(with_prior, sp.data(), 11);
  ASSERT_TRUE(a.prediction.ok && b.prediction.ok);
  ASSERT_GT(a.crossing.after_bounce.p_m.y(), regs.physics.geometry.net_y_m) << "a served ball";
  EXPECT_EQ(a.flight.kw_per_s, b.flight.kw_per_s);
}

}  // namespace
}  // namespace spinstrike

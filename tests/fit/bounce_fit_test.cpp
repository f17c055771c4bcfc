// The rig's own bounce: bounces measured from flight points, the learned correction of the
// Nakashima bounce, and what it does for the refinement when the world bounces differently.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

// One simulated flight from the launcher's side (some bounce on the launcher's half first,
// as a served ball does): the points at 60 fps with noise, the true table bounces and the
// crossing of y = y_hp.
struct Flight {
  std::vector<WorldPoint> points;
  std::vector<FlightEvent> bounces;  // the true ones, in time order
  double x_cm = 0, z_cm = 0, t_ms = 0;
  bool ok = false;
};

Flight Simulate(const PhysicsParams& world, std::mt19937_64& rng, double noise_cm, double y_hp_cm) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BallState s;
  s.p_m = {0.15 * u(rng), 3.0, 0.25 + 0.05 * u(rng)};
  s.v_mps = {0.3 * u(rng), -5.0 + 0.5 * u(rng), 1.1 + 0.3 * u(rng)};
  const double top = u(rng) > 0 ? 1.0 : -1.0;
  s.w_radps = {top * (120 + 80 * u(rng)), 30 * u(rng), 40 * u(rng)};
  FlightOptions o;
  o.step_s = 0.25e-3;
  o.hitting_plane_y_m = CmToM(y_hp_cm);
  const FlightPath path = FlightPath::Integrate(world.ball, world.table, world.geometry, s, 0.0, o);
  Flight f;
  const FlightEvent* plane = path.Find(FlightEventType::kHittingPlane);
  if (plane == nullptr || path.Find(FlightEventType::kTableBounce) == nullptr) return f;
  for (const FlightEvent& e : path.events())
    if (e.type == FlightEventType::kTableBounce) f.bounces.push_back(e);
  f.x_cm = MToCm(plane->before.p_m.x());
  f.z_cm = MToCm(plane->before.p_m.z());
  f.t_ms = SToMs(plane->t_s);
  std::normal_distribution<double> n(0.0, noise_cm);
  for (double t = 0; t < SToMs(path.t_end_s()); t += 1000.0 / 60.0) {
    const Eigen::Vector3d q = MToCm(1.0) * path.StateAt(MsToS(t)).p_m;
    f.points.push_back({t, q.x() + n(rng), q.y() + n(rng), q.z() + n(rng)});
  }
  f.ok = true;
  return f;
}

PhysicsParams Model() {
  PhysicsParams p;
  p.ball.k_drag_per_m = 0.14;
  p.ball.k_magnus_per_rad = 0.002;
  p.table.restitution = 0.93;
  p.table.friction = 0.25;
  return p;
}

std::vector<Flight> Flights(const PhysicsParams& world, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Flight> out;
  while (static_cast<int>(out.size()) < n) {
    Flight f = Simulate(world, rng, 0.3, 20.0);
    if (f.ok) out.push_back(std::move(f));
  }
  return out;
}

std::vector<MeasuredBounce> Measure(const PhysicsParams& model, const std::vector<Flight>& flights) {
  std::vector<MeasuredBounce> out;
  for (size_t i = 0; i < flights.size(); ++i) {
    const auto m = MeasureBounces(model, EstimatorOptions{}, static_cast<int>(i), flights[i].points);
    out.insert(out.end(), m.begin(), m.end());
  }
  return out;
}

TEST(MeasureBounces, FindsTheBouncesAndTheirVelocitiesFromSixtyFpsPoints) {
  const PhysicsParams world = Model();
  const std::vector<Flight> flights = Flights(world, 40, 5);
  int truth = 0, found = 0, served = 0;
  double ev_in = 0, ev_out = 0, ey = 0;
  for (size_t i = 0; i < flights.size(); ++i) {
    truth += static_cast<int>(flights[i].bounces.size());
    for (const MeasuredBounce& m : MeasureBounces(world, EstimatorOptions{}, static_cast<int>(i), flights[i].points)) {
      const FlightEvent* near = nullptr;
      for (const FlightEvent& e : flights[i].bounces)
        if (near == nullptr || std::abs(SToMs(e.t_s) - m.t_ms) < std::abs(SToMs(near->t_s) - m.t_ms)) near = &e;
      ASSERT_NE(near, nullptr);
      ASSERT_LT(std::abs(SToMs(near->t_s) - m.t_ms), 3.0) << "flight " << i << ": a bounce where there is none";
      EXPECT_EQ(m.half, HalfAt(world.geometry, near->before.p_m));
      served += m.half == TableHalf::kLauncher;
      ++found;
      ev_in += MToCm((m.before.v_mps - near->before.v_mps).norm());
      ev_out += MToCm((m.after.v_mps - near->after.v_mps).norm());
      ey += std::abs(MToCm(m.before.p_m.y() - near->before.p_m.y()));
    }
  }
  std::printf("bounces found %d of %d (%d on the launcher's half); mean |v error| before %.1f cm/s, after %.1f cm/s; "
              "bounce y %.2f cm\n", found, truth, served, ev_in / found, ev_out / found, ey / found);
  EXPECT_GE(found, 0.85 * truth);
  EXPECT_GT(served, 0);
  EXPECT_LT(ev_in / found, 8.0);
  EXPECT_LT(ev_out / found, 12.0);
  EXPECT_LT(ey / found, 1.0);
}

TEST(MeasureBounces, IgnoresFlightsWithoutABounceAndTooFewPoints) {
  std::vector<WorldPoint> line;
  for (int i = 0; i < 30; ++i) line.push_back({i * 16.7, 0.0, 300.0 - 7.0 * i, 30.0});
  EXPECT_TRUE(MeasureBounces(Model(), EstimatorOptions{}, 1, line).empty());
  const std::vector<Flight> f = Flights(Model(), 1, 3);
  std::vector<WorldPoint> few(f[0].points.begin(), f[0].points.begin() + 4);
  EXPECT_TRUE(MeasureBounces(Model(), EstimatorOptions{}, 1, few).empty());
}

// The world's table is livelier and grippier than the model's: the learned correction takes
// most of the outgoing-velocity error out on throws it was not fitted on.
TEST(FitBounceCorrections, LearnsAWorldBounceTheModelGetsWrong) {
  const PhysicsParams model = Model();
  PhysicsParams world = model;
  world.table.restitution = 0.80;
  world.table.friction = 0.40;
  const auto train = Measure(model, Flights(world, 150, 11));
  const auto test = Measure(model, Flights(world, 60, 12));
  std::array<BounceCorrection, kTableHalfCount> corr;
  const auto sc = FitBounceCorrections(model, train, test, 12, &corr);
  const BounceScores& r = sc[static_cast<size_t>(TableHalf::kRobot)];
  std::printf("robot half: %d train / %d test bounces; |v after| rms nakashima %.1f -> learned %.1f cm/s (test)\n",
              r.train_n, r.test_n, r.test_nakashima_cm_s, r.test_learned_cm_s);
  ASSERT_TRUE(corr[static_cast<size_t>(TableHalf::kRobot)].active);
  EXPECT_GE(r.train_n, 130);
  EXPECT_LT(r.test_learned_cm_s, 0.5 * r.test_nakashima_cm_s);

  // The refinement with it, committing before the bounce (deadline 350 ms): the crossing from
  // the pre-bounce flight is only as good as the bounce model.
  Regressors regs;
  regs.physics = model;
  regs.y_hp_cm = 20;
  regs.refine.deadline_ms = 350;
  Regressors learned = regs;
  learned.learned_bounce = corr;
  double e_naka = 0, e_learned = 0;
  int n = 0;
  for (const Flight& f : Flights(world, 20, 13)) {
    RefiningPredictor a(regs, SpinClass::kTop), b(learned, SpinClass::kTop);
    for (const WorldPoint& p : f.points) {
      if (!a.committed()) a.AddPoint(p);
      if (!b.committed()) b.AddPoint(p);
    }
    if (!a.latest().ok || !b.latest().ok) continue;
    ++n;
    e_naka += std::hypot(a.latest().prediction.z_hp_cm - f.z_cm, a.latest().prediction.x_hp_cm - f.x_cm);
    e_learned += std::hypot(b.latest().prediction.z_hp_cm - f.z_cm, b.latest().prediction.x_hp_cm - f.x_cm);
  }
  std::printf("refined before the bounce (%d throws): |(x, z) error| nakashima %.2f cm, learned %.2f cm\n", n,
              e_naka / n, e_learned / n);
  ASSERT_GE(n, 18);
  EXPECT_LT(e_learned, 0.5 * e_naka);
}

// When the model already is the world's bounce, the correction does no harm (it even gains:
// Nakashima's outgoing velocity depends on the incoming spin, which the flight before the
// bounce measures poorly; the regression weighs that estimate by what it is worth).
TEST(FitBounceCorrections, DoesNoHarmToARightModel) {
  const PhysicsParams model = Model();
  const auto train = Measure(model, Flights(model, 150, 21));
  const auto test = Measure(model, Flights(model, 60, 22));
  std::array<BounceCorrection, kTableHalfCount> corr;
  const auto sc = FitBounceCorrections(model, train, test, 12, &corr);
  const BounceScores& r = sc[static_cast<size_t>(TableHalf::kRobot)];
  std::printf("right model: |v after| rms nakashima %.1f -> learned %.1f cm/s (test)\n", r.test_nakashima_cm_s,
              r.test_learned_cm_s);
  EXPECT_LE(r.test_learned_cm_s, r.test_nakashima_cm_s);
}

TEST(FitBounceCorrections, TooFewBouncesLeaveNakashima) {
  const PhysicsParams model = Model();
  PhysicsParams world = model;
  world.table.restitution = 0.8;
  const auto train = Measure(model, Flights(world, 3, 31));
  std::array<BounceCorrection, kTableHalfCount> corr;
  corr[0].active = true;  // overwritten
  const auto sc = FitBounceCorrections(model, train, {}, 12, &corr);
  EXPECT_FALSE(corr[0].active);
  EXPECT_FALSE(corr[1].active);
  EXPECT_LE(sc[0].train_n, 6);
  EXPECT_TRUE(std::isnan(sc[0].test_nakashima_cm_s));
}

}  // namespace
}  // namespace spinstrike

// Ceres flight fits against the runtime estimator and against known constants.
#include <gtest/gtest.h>

#include <random>

#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

PhysicsParams Truth() {
  PhysicsParams p;
  p.ball.k_drag_per_m = 0.15;
  p.ball.k_magnus_per_rad = 0.0022;
  p.table.restitution = 0.90;
  p.table.friction = 0.22;
  return p;
}

std::vector<MeasuredPoint> Flight(const PhysicsParams& p, const BallState& s, double hz, double noise_cm,
                                  std::uint64_t seed) {
  FlightOptions o;
  o.step_s = 0.25e-3;
  o.stop_after_plane_s = 0.0;
  const FlightPath path = FlightPath::Integrate(p.ball, p.table, p.geometry, s, 0.0, o);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise_cm);
  std::vector<MeasuredPoint> pts;
  for (double t = 0; t < path.t_end_s(); t += 1.0 / hz) {
    const Eigen::Vector3d q = MToCm(1.0) * path.StateAt(t).p_m;
    pts.push_back({SToMs(t), q.x() + n(rng), q.y() + n(rng), q.z() + n(rng)});
  }
  return pts;
}

BallState Serve(int k) {
  BallState s;
  const double spin = (k % 3 == 0 ? 1 : k % 3 == 1 ? -1 : 0) * (180.0 + 10.0 * k);
  s.p_m = {0.01 * (k % 5 - 2), 2.9, 0.35};
  s.v_mps = {0.02 * (k % 4 - 2), spin < 0 ? -6.0 : -6.8, spin < 0 ? 1.2 : 1.6 - 0.02 * k};
  s.w_radps = {spin, 0.0, 0.0};
  return s;
}

TEST(FitFlightCeres, AgreesWithTheRuntimeEstimatorOnElevenNoisyPoints) {
  const PhysicsParams p = Truth();
  for (int k = 0; k < 3; ++k) {
    auto pts = Flight(p, Serve(k), 60.0, 0.3, 40 + static_cast<std::uint64_t>(k));
    pts.resize(11);
    EstimatorOptions o;
    const FlightEstimate eigen = EstimateFlight(p, pts.data(), 11, o);
    const FlightEstimate ceres = FitFlightCeres(p, pts, o);
    ASSERT_TRUE(eigen.ok && ceres.ok);
    EXPECT_LT((eigen.state.p_m - ceres.state.p_m).norm(), 1e-4) << k;
    EXPECT_LT((eigen.state.v_mps - ceres.state.v_mps).norm(), 5e-3) << k;
    EXPECT_LT((eigen.kw_per_s - ceres.kw_per_s).norm(), 0.01) << k;
  }
}

TEST(FitPhysics, RecoversDragMagnusRestitutionAndFrictionFromNoisyFlights) {
  const PhysicsParams p = Truth();
  std::vector<LoggedFlight> flights;
  for (int k = 0; k < 12; ++k)
    flights.push_back({k + 1, "", Flight(p, Serve(k), 120.0, 0.2, 7 + static_cast<std::uint64_t>(k))});
  PhysicsFitOptions o;
  o.initial.ball.k_drag_per_m = 0.12;
  o.initial.ball.k_magnus_per_rad = 0.0015;
  o.initial.table.restitution = 0.93;
  o.initial.table.friction = 0.3;
  auto fit = FitPhysics(flights, o);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  const PhysicsFile& r = fit->result;
  EXPECT_EQ(fit->flights_used, 12);
  EXPECT_NEAR(r.physics.ball.k_drag_per_m, 0.15, 0.005);
  EXPECT_NEAR(r.physics.ball.k_magnus_per_rad, 0.0022, 0.0002);
  EXPECT_NEAR(r.physics.table.restitution, 0.90, 0.01);
  EXPECT_NEAR(r.physics.table.friction, 0.22, 0.02);
  EXPECT_GT(r.k_drag_sd, 0.0);
  EXPECT_LT(std::abs(r.physics.ball.k_drag_per_m - 0.15), 5 * r.k_drag_sd + 1e-3);
  EXPECT_NEAR(fit->rms_cm, 0.2 * std::sqrt(3.0), 0.1);
}

TEST(FitPhysics, ReportsEachFlightsSpinAxisTilts) {
  // Topspin and backspin serves with known sidespin and gyro tilts (the simulator's
  // convention: sidespin about the heading, gyro about +Z), logged through the bounce.
  const PhysicsParams p = Truth();
  const double side_deg[4] = {4.0, -3.0, 0.0, 6.0}, gyro_deg[4] = {-5.0, 2.0, 7.0, 0.0};
  std::vector<LoggedFlight> flights;
  for (int k = 0; k < 4; ++k) {
    BallState s = Serve(k % 2 == 0 ? 0 : 1);
    const Eigen::Vector3d heading(0, -1, 0);
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(heading);
    axis = Eigen::AngleAxisd(DegToRad(side_deg[k]), heading) * axis;
    axis = Eigen::AngleAxisd(DegToRad(gyro_deg[k]), Eigen::Vector3d::UnitZ()) * axis;
    s.v_mps.x() = 0.0;
    s.w_radps = s.w_radps.x() * axis;  // keeps the sign: back = -axis
    flights.push_back({k + 1, k % 2 == 0 ? "top" : "back", Flight(p, s, 180.0, 0.1, 70 + static_cast<std::uint64_t>(k))});
  }
  PhysicsFitOptions o;
  o.initial = p;
  auto fit = FitPhysics(flights, o);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  ASSERT_EQ(fit->spins.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const FlightSpin& f = fit->spins[static_cast<size_t>(k)];
    EXPECT_TRUE(f.bounce_used) << k;
    EXPECT_NEAR(f.side_deg, side_deg[k], 1.0) << k;
    EXPECT_NEAR(f.gyro_deg, gyro_deg[k], 0.5) << k;
  }
  const auto stats = SpinAxisStatistics(fit->spins);
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0].spin, "top");
  EXPECT_EQ(stats[0].flights, 2);
  EXPECT_NEAR(stats[0].gyro_mean, 1.0, 0.5);
  EXPECT_NEAR(stats[0].gyro_sd, std::sqrt(72.0), 0.7);  // sd of {-5, 7}
}

TEST(FitPhysics, NoUsableFlightIsAnError) {
  std::vector<LoggedFlight> flights = {{1, "", {{0, 0, 300, 40}, {10, 0, 290, 41}}}};
  auto fit = FitPhysics(flights, PhysicsFitOptions{});
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("no usable flight"), std::string::npos);
}

}  // namespace
}  // namespace spinstrike

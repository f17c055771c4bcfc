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

std::vector<WorldPoint> Flight(const PhysicsParams& p, const BallState& s, double hz, double noise_cm,
                                  std::uint64_t seed) {
  FlightOptions o;
  o.step_s = 0.25e-3;
  o.stop_after_plane_s = 0.0;
  const FlightPath path = FlightPath::Integrate(p.ball, p.table, p.geometry, s, 0.0, o);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise_cm);
  std::vector<WorldPoint> pts;
  for (double t = 0; t < path.t_end_s(); t += 1.0 / hz) {
    const Eigen::Vector3d q = MToCm(1.0) * path.StateAt(t).p_m;
    pts.push_back({SToMs(t), q.x() + n(rng), q.y() + n(rng), q.z() + n(rng)});
  }
  return pts;
}

// Fit options whose starting constants are off Truth()'s.
PhysicsFitOptions StartingOffTruth() {
  PhysicsFitOptions o;
  o.initial.ball.k_drag_per_m = 0.12;
  o.initial.ball.k_magnus_per_rad = 0.0015;
  o.initial.table.restitution = 0.93;
  o.initial.table.friction = 0.3;
  return o;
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
  auto fit = FitPhysics(flights, StartingOffTruth());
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

// Topspin serves logged like the real launcher's: 180 Hz, 0.1 cm noise, the log ending 7
// points after the bounce; gyro tilts gyro_deg(k) (sidespin 0).
std::vector<LoggedFlight> ShortTopspinLogs(const PhysicsParams& p, int n, double gyro_amplitude_deg) {
  std::vector<LoggedFlight> flights;
  for (int k = 0; k < n; ++k) {
    BallState s = Serve(0);
    s.v_mps.y() -= 0.03 * k;
    const Eigen::Vector3d heading(0, -1, 0);
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(heading);
    const double gyro = (k % 2 == 0 ? 1.0 : -1.0) * gyro_amplitude_deg;
    axis = Eigen::AngleAxisd(DegToRad(gyro), Eigen::Vector3d::UnitZ()) * axis;
    s.v_mps.x() = 0.0;
    s.w_radps = s.w_radps.norm() * axis;
    std::vector<WorldPoint> pts = Flight(p, s, 180.0, 0.1, 300 + static_cast<std::uint64_t>(k));
    size_t low = 0;
    for (size_t i = 0; i < pts.size(); ++i)
      if (pts[i].y_cm > 0 && pts[i].z_cm < pts[low].z_cm) low = i;
    pts.resize(std::min(pts.size(), low + 8));
    flights.push_back({k + 1, "top", pts});
  }
  return flights;
}

// Those logs fitted as fit-physics fits them (constants starting at the truth).
struct ShortLogFit {
  std::vector<LoggedFlight> flights;
  PhysicsFitOptions options;
  PhysicsFitSummary fit;
};
ShortLogFit FitShortTopspinLogs(int n, double gyro_amplitude_deg) {
  ShortLogFit out;
  out.options.initial = Truth();
  out.flights = ShortTopspinLogs(out.options.initial, n, gyro_amplitude_deg);
  auto fit = FitPhysics(out.flights, out.options);
  EXPECT_TRUE(fit.ok()) << fit.error().message;
  if (fit.ok()) out.fit = *fit;
  return out;
}

TEST(SpinAxisNoise, TheBootstrapMatchesTheSpreadNoiseAloneMakes) {
  // No true tilt: the fitted tilts' sd is estimation error only, and the bootstrap, which
  // knows nothing of the truth, must find about as much (and leave little for the launcher).
  const ShortLogFit f = FitShortTopspinLogs(12, 0.0);
  const auto stats = SpinAxisStatistics(f.fit.spins);
  ASSERT_EQ(stats.size(), 1u);
  ASSERT_EQ(stats[0].bounce_flights, 12);
  for (const auto& s : f.fit.spins) {
    EXPECT_NEAR(s.residual_sd_cm.x(), 0.1, 0.03) << s.id;
    EXPECT_EQ(s.points_after_bounce, 7) << s.id;  // the logs end 7 points after the lowest one
  }
  auto noise = EstimateSpinAxisNoise(f.flights, f.fit, f.options, 10, 7);
  ASSERT_TRUE(noise.ok()) << noise.error().message;
  ASSERT_EQ(noise->size(), 1u);
  const SpinAxisNoise& n = (*noise)[0];
  EXPECT_EQ(n.spin, "top");
  EXPECT_EQ(n.bounce_flights, 12);
  EXPECT_GT(stats[0].gyro_sd, 0.05);  // the noise shows
  EXPECT_GT(n.gyro_rms_deg, 0.6 * stats[0].gyro_sd);
  EXPECT_LT(n.gyro_rms_deg, 1.6 * stats[0].gyro_sd);
  EXPECT_LT(n.gyro_spread_deg, 0.8 * stats[0].gyro_sd);
}

TEST(SpinAxisNoise, RemovingTheNoiseRecoversTheTrueSpread) {
  const ShortLogFit f = FitShortTopspinLogs(12, 4.0);  // sd of +-4 over 12 flights: 4.18
  auto noise = EstimateSpinAxisNoise(f.flights, f.fit, f.options, 10, 7);
  ASSERT_TRUE(noise.ok()) << noise.error().message;
  EXPECT_NEAR((*noise)[0].gyro_spread_deg, 4.0 * std::sqrt(12.0 / 11.0), 0.6);
  EXPECT_LE((*noise)[0].gyro_spread_deg, SpinAxisStatistics(f.fit.spins)[0].gyro_sd);
}

TEST(SpinAxisNoise, NeedsADrawAndASpinningFlight) {
  const ShortLogFit f = FitShortTopspinLogs(2, 0.0);
  auto none = EstimateSpinAxisNoise(f.flights, f.fit, f.options, 0, 1);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("at least one replicate"), std::string::npos);
  PhysicsFitSummary unlabelled = f.fit;
  for (auto& s : unlabelled.spins) s.spin = "none";
  auto no_class = EstimateSpinAxisNoise(f.flights, unlabelled, f.options, 2, 1);
  ASSERT_FALSE(no_class.ok());
  EXPECT_NE(no_class.error().message.find("no topspin or backspin flight"), std::string::npos);
  auto other_log = EstimateSpinAxisNoise({}, f.fit, f.options, 2, 1);
  ASSERT_FALSE(other_log.ok());
  EXPECT_NE(other_log.error().message.find("is not in the log"), std::string::npos);
}

// A served ball: launched from behind the far end line, first bounce on the launcher's half,
// a second on the robot's half.
BallState ServedBall(int k) {
  BallState s;
  s.p_m = {0.02 * (k % 5 - 2), 2.9, 0.30};
  s.v_mps = {0.03 * (k % 3 - 1), -4.4 - 0.05 * k, -0.3};
  s.w_radps = {80.0 + 10.0 * k, 0.0, 0.0};  // topspin: a backspin serve slows to a crawl in its bounces
  return s;
}

// Where the ball touches the table before it crosses the end line (y cm): visits below 6 cm,
// each after the ball was above 8 cm.
std::vector<double> TableContacts(const std::vector<WorldPoint>& pts) {
  std::vector<double> y;
  bool high = true;
  for (const WorldPoint& q : pts) {
    if (q.y_cm < 0) break;
    if (high && q.z_cm < 6.0) y.push_back(q.y_cm), high = false;
    if (q.z_cm > 8.0) high = true;
  }
  return y;
}

TEST(FitPhysics, ServedBallsWithABounceOnEachHalfFitAsWellAsOthers) {
  const PhysicsParams p = Truth();
  std::vector<LoggedFlight> flights;
  for (int k = 0; k < 10; ++k) {
    std::vector<WorldPoint> pts = Flight(p, ServedBall(k), 200.0, 0.2, 40 + static_cast<std::uint64_t>(k));
    const std::vector<double> contacts = TableContacts(pts);
    ASSERT_GE(contacts.size(), 2u) << "flight " << k;
    ASSERT_GT(contacts[0], 137.0) << "flight " << k << " is not served";
    ASSERT_LT(contacts[1], 137.0) << "flight " << k;
    flights.push_back({k + 1, "", std::move(pts)});
  }
  auto fit = FitPhysics(flights, StartingOffTruth());
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  EXPECT_EQ(fit->flights_used, 10);
  const PhysicsFile& r = fit->result;
  EXPECT_NEAR(r.physics.ball.k_drag_per_m, 0.15, 0.005);
  EXPECT_NEAR(r.physics.table.restitution, 0.90, 0.01);
  // (mu is not checked: these topspin bounces barely slip, so they hardly show it.)
  // Both bounces followed: the typical flight's residuals are the noise.
  std::vector<double> sd;
  for (const FlightSpin& f : fit->spins) sd.push_back(f.residual_sd_cm.maxCoeff());
  std::nth_element(sd.begin(), sd.begin() + 5, sd.end());
  EXPECT_LT(sd[5], 0.3);
}

TEST(FitPhysics, EachFlightsOwnConstantsShowTheBallToBallSpread) {
  // Every flight with its own drag (sd 0.01 1/m) and restitution (sd 0.02).
  std::vector<LoggedFlight> flights;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> k_drag, restitution;
  for (int k = 0; k < 40; ++k) {
    PhysicsParams p = Truth();
    p.ball.k_drag_per_m += 0.01 * n(rng);
    p.table.restitution += 0.02 * n(rng);
    k_drag.push_back(p.ball.k_drag_per_m);
    restitution.push_back(p.table.restitution);
    flights.push_back({k + 1, "", Flight(p, Serve(k % 12), 180.0, 0.3, 100 + static_cast<std::uint64_t>(k))});
  }
  auto fit = FitPhysics(flights, PhysicsFitOptions{});
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  ASSERT_EQ(fit->spins.size(), 40u);
  double err_drag = 0, err_e = 0;
  for (size_t k = 0; k < 40; ++k) {
    const FlightConstants& c = fit->spins[k].constants;
    ASSERT_TRUE(c.ok) << k;
    err_drag = std::max(err_drag, std::abs(c.value[0] - k_drag[k]) / c.sd[0]);
    err_e = std::max(err_e, std::abs(c.value[2] - restitution[k]) / c.sd[2]);
  }
  EXPECT_LT(err_drag, 4.5);  // each flight's own value within its standard error
  EXPECT_LT(err_e, 4.5);
  ASSERT_EQ(fit->spreads.size(), 4u);
  EXPECT_EQ(fit->spreads[0].name, "k_D");
  EXPECT_EQ(fit->spreads[0].flights, 40);
  EXPECT_NEAR(fit->spreads[0].median, 0.15, 0.005);
  EXPECT_NEAR(fit->spreads[0].spread, 0.01, 0.004);
  EXPECT_NEAR(fit->spreads[2].spread, 0.02, 0.008);
  // Friction did not vary: what is left of its spread is far below the others'.
  EXPECT_LT(fit->spreads[3].spread, 0.02);
}

TEST(FitPhysics, NoUsableFlightIsAnError) {
  std::vector<LoggedFlight> flights = {{1, "", {{0, 0, 300, 40}, {10, 0, 290, 41}}}};
  auto fit = FitPhysics(flights, PhysicsFitOptions{});
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.error().message.find("no usable flight"), std::string::npos);
}

}  // namespace
}  // namespace spinstrike

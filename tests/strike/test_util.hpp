// Shared helpers of the strike tests: simulated throws of the paper scenario, the shipped
// parameter files, temporary folders.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "spinstrike/kinematics.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/strike.hpp"

namespace spinstrike::test {

inline const std::string kSource = SPINSTRIKE_SOURCE_DIR;
inline const std::string kScenario = kSource + "/configs/paper-scenario.yml";

inline std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_strike_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

inline std::string WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

inline Scenario PaperScenario() {
  auto s = LoadScenario(kScenario);
  if (!s) throw std::runtime_error(s.error().message);
  return *s;
}

inline RobotParams Robot() {
  auto r = LoadRobotParams(kSource + "/configs/robot.yml");
  if (!r) throw std::runtime_error(r.error().message);
  return *r;
}

// The first default swing (600 deg/s, 6000 deg/s^2, r = 45 cm: a 4.7 m/s racket). The
// judge's figures in docs/strike.md and the landing-target tests are measured with it: its
// fast, flat drive reaches y = 235 cm with both spins, which the slower shipped swing
// cannot with backspin.
inline RobotParams FastSwingRobot() {
  RobotParams r = Robot();
  r.swing_max_speed_deg_s = 600.0;
  r.swing_max_accel_deg_s2 = 6000.0;
  r.swing_radius_preferred_cm = 45.0;
  return r;
}

inline StrikeModel ModelFor(const Scenario& s) {
  StrikeModel m;
  m.ball = s.ball;
  m.table = s.table;
  m.geometry = s.geometry;
  return m;
}

// The first kept serve of the given spin from the paper scenario's launcher.
inline SimulatedThrow KeptThrow(const Scenario& scenario, SpinClass spin, std::uint64_t seed = 7) {
  Rng rng(seed);
  for (int i = 0; i < 1000; ++i) {
    SimulatedThrow th = LaunchThrow(scenario, rng, 1000.0 * i);
    if (th.outcome == ServeOutcome::kKept && th.spin == spin) return th;
  }
  throw std::runtime_error("no kept throw");
}

// The plan clock used by the tests: point 11 placed this long before the true crossing.
inline constexpr double kTh = 400.0;
inline double PlanOrigin(const SimulatedThrow& th) { return SToMs(th.plane()->t_s) - kTh; }
inline double TrueX(const SimulatedThrow& th) { return MToCm(th.plane()->before.p_m.x()); }
inline double TrueZ(const SimulatedThrow& th) { return MToCm(th.plane()->before.p_m.z()); }

}  // namespace spinstrike::test

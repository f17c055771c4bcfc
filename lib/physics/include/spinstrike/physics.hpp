// spinstrike/physics.hpp — ball flight (drag + Magnus), impulse impacts with a table or a
// racket (Nakashima et al. 2010), and an event-located flight integrator.
//
// Conventions: SI units inside this header (metres, seconds, radians), names say so.
// World frame of INTERFACES.md: +Z up, table surface z = 0, balls served toward -Y.
// Models and default values: docs/physics.md (from shared PHYSICS.md).
// Everything here is deterministic and allocation-free except FlightPath, which stores
// the integrated trajectory (offline and planning use, not the per-frame path).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "spinstrike/base.hpp"

namespace spinstrike {

// Ball and air. I = (2/3) m r^2 (thin shell) enters through the impact spin factor 3/(2r).
struct BallModel {
  double radius_m = 0.020;
  double mass_kg = 0.0027;
  double gravity_mps2 = 9.81;
  double k_drag_per_m = 0.14;     // k_D = rho C_D A / (2 m): a_drag = -k_D |v| v
  double k_magnus_per_rad = 0.002;  // k_M = rho C_L A r / (2 m): a_magnus = k_M (w x v)
  double spin_decay_per_s = 0.0;  // dw/dt = -spin_decay * w (about 0.005/s in reality)
};

// A rigid surface the ball bounces on (table or racket rubber).
struct SurfaceModel {
  double restitution = 0.93;  // normal coefficient e: v_n' = -e v_n
  double friction = 0.25;     // Coulomb mu of the tangential impulse
};

// Ball state: position, velocity, spin (angular velocity) in the world frame.
struct BallState {
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_radps = Eigen::Vector3d::Zero();
};

// dv/dt = -g e_z - k_D |v| v + k_M (w x v). Real-time safe.
Eigen::Vector3d FlightAcceleration(const BallModel& ball, const Eigen::Vector3d& v_mps,
                                   const Eigen::Vector3d& w_radps) noexcept;

// One classical Runge-Kutta step of length h_s (any h_s >= 0). Real-time safe.
BallState Rk4Step(const BallModel& ball, const BallState& state, double h_s) noexcept;

// Outcome of an impulse impact.
struct ImpactResult {
  BallState state;     // just after the impact
  double alpha = 0.0;  // tangential impulse ratio, in [0, 2/5]
  bool rolling = false;  // alpha hit the 2/5 cap: slip ended during contact
};

// Impact on a flat surface with outward unit normal n moving at surface_v (a racket; the
// table is n = +Z, surface_v = 0). Requires the ball to approach: (v - surface_v).n < 0;
// otherwise returns the state unchanged with alpha = 0. Real-time safe.
//   v_rel = v - v_s; v_n = v_rel.n; u = v_rel + w x (-r n); u_T = u - (u.n) n
//   alpha = min(mu (1 + e) |v_n| / |u_T|, 2/5)
//   v' = v_s + v_rel - (1 + e) v_n n - alpha u_T;  w' = w + (3 alpha / 2r) (n x u_T)
ImpactResult SurfaceImpact(const SurfaceModel& surface, double radius_m, const BallState& before,
                           const Eigen::Vector3d& normal, const Eigen::Vector3d& surface_v_mps) noexcept;

// Nakashima table bounce: SurfaceImpact with n = +Z and a still table.
ImpactResult TableBounce(const SurfaceModel& table, double radius_m, const BallState& before) noexcept;

// Kinetic energy (translational + rotational, thin shell) in joules, for checks.
double BallEnergyJ(const BallModel& ball, const BallState& state) noexcept;

// Table geometry in metres (values of INTERFACES.md).
struct TableGeometry {
  double length_m = 2.74;
  double width_m = 1.525;
  double net_y_m = 1.37;
  double net_height_m = 0.1525;
  double net_post_overhang_m = 0.1525;
  double floor_z_m = -0.76;  // floor relative to the table surface
};

enum class FlightEventType {
  kTableBounce,   // contact with the table surface inside its outline; the flight goes on
  kNetCleared,    // centre crossed the net plane with the ball's bottom above the net top
  kNetHit,        // centre crossed the net plane with the bottom below the top, between posts: stops
  kHittingPlane,  // centre crossed y = hitting_plane_y_m moving toward -Y
  kFloor,         // bottom reached the floor: stops
  kTimeLimit,     // the configured end of the flight: stops
};
const char* ToString(FlightEventType type);

struct FlightEvent {
  FlightEventType type;
  double t_s = 0.0;
  BallState before;  // state at the event (before the impulse for a bounce)
  BallState after;   // state right after (equals `before` unless it is a bounce)
  bool rolling = false;  // bounce only: the slip ended during contact
};

struct FlightOptions {
  double step_s = 0.5e-3;          // RK4 step; events are located inside a step
  double max_duration_s = 3.0;     // hard end of the flight
  double hitting_plane_y_m = -0.42;
  double stop_after_plane_s = -1;  // >= 0: end the flight this long after the plane crossing
  double event_tolerance_s = 1e-12;  // event-time accuracy of the root finder
};

// A ball flight integrated with RK4 from a start state, with table bounces, the net, the
// floor and the hitting plane located by root finding on the step length (not snapped to
// steps). Invariant: nodes are in time order; a bounce starts a new segment, so StateAt
// is exact to RK4 accuracy everywhere, including right after a bounce.
class FlightPath {
 public:
  static FlightPath Integrate(const BallModel& ball, const SurfaceModel& table,
                              const TableGeometry& geometry, const BallState& start, double t0_s,
                              const FlightOptions& options);

  // State at time t_s in [t_begin_s(), t_end_s()]; clamped outside. At a bounce time it
  // returns the state after the bounce.
  BallState StateAt(double t_s) const;
  double t_begin_s() const { return segments_.front().t_s.front(); }
  double t_end_s() const { return segments_.back().t_s.back(); }
  const std::vector<FlightEvent>& events() const { return events_; }
  // First event of a type, or nullptr.
  const FlightEvent* Find(FlightEventType type) const;
  int Count(FlightEventType type) const;

 private:
  struct Segment {
    std::vector<double> t_s;
    std::vector<BallState> state;
  };
  BallModel ball_;
  std::vector<Segment> segments_;
  std::vector<FlightEvent> events_;
};

}  // namespace spinstrike

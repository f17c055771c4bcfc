// spinstrike/strike.hpp — the strike judge: where the swinging racket meets the true ball,
// the racket impact (mirror law with friction, PHYSICS.md), the return flight and its
// verdict (ok, miss, net, long, wide); the ideal tilt of a throw. The closed loop that runs
// the controller and this judge on simulated throws is spinstrike/closed_loop.hpp.
//
// Clocks: a FlightPath runs on its own clock in seconds (the simulator's log clock); a
// StrikePlan's times are in ms on the predictors' clock, which counts from point 11. The
// judge takes `plan_t0_ms`, the path-clock time (ms) of the plan clock's zero.
// Units: cm, cm/s, ms, deg in names that say so; BallState is SI (spinstrike/physics.hpp).
//
// Target spinstrike_strike: physics + kinematics, Eigen and header-only Boost.Math; no
// OpenCV, no Ceres.
// docs/strike.md has the models, the verdict rules and the measured tables.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/fuzzy.hpp"
#include "spinstrike/kinematics.hpp"
#include "spinstrike/physics.hpp"

namespace spinstrike {

// Everything the judge needs besides the robot: the ball and table (normally the
// scenario's), the racket blade and its rubber. restitution/friction of the racket are
// calibration parameters (PHYSICS.md: e_r 0.7-0.9, mu_r 0.3-0.6 unsourced).
struct StrikeModel {
  BallModel ball;
  SurfaceModel table{0.90, 0.25};
  TableGeometry geometry;
  double racket_radius_cm = 7.5;        // blade modelled as a flat disc around the racket centre
  SurfaceModel racket{0.78, 0.40};      // e_r, mu_r
  double contact_scan_ms = 0.25;        // bracketing step of the contact search
  double return_max_ms = 3000.0;        // longest return flight integrated
  double return_step_ms = 0.5;          // RK4 step of the return flight
  // Every violated constraint, each naming its strike.yml key. Empty when valid.
  Violations Validate() const;
};

// The verdict of one strike (INTERFACES.md strikes.csv `reason`).
enum class StrikeReason { kOk = 0, kMiss, kNet, kLong, kWide };
const char* ToString(StrikeReason reason) noexcept;  // ok, miss, net, long, wide
bool StrikeReasonFromString(const std::string& text, StrikeReason* reason) noexcept;

struct StrikeJudgement {
  StrikeReason reason = StrikeReason::kMiss;
  bool success() const noexcept { return reason == StrikeReason::kOk; }
  // Contact (valid when reason != kMiss).
  bool contact = false;
  double t_contact_ms = 0.0;           // path clock
  Eigen::Vector3d ball_at_contact_cm = Eigen::Vector3d::Zero();
  double contact_offset_cm = 0.0;      // distance on the face from the racket centre to the touch point
  BallState after;                     // ball right after the impact (SI)
  double impact_alpha = 0.0;           // tangential impulse ratio of the impact
  // Return flight: first point where the ball's bottom comes down to table height
  // (z = 0), on or off the table; NaN when the ball never gets there (or a miss).
  double land_x_cm = std::numeric_limits<double>::quiet_NaN();
  double land_y_cm = std::numeric_limits<double>::quiet_NaN();
  bool crossed_net_plane = false;      // the centre reached y = 137 cm before landing
  double net_clearance_cm = std::numeric_limits<double>::quiet_NaN();  // ball bottom minus net top at the net plane
  // Miss only: the smallest distance from the ball centre to the blade disc over the scan.
  double miss_distance_cm = std::numeric_limits<double>::quiet_NaN();
};

// Judges one strike. The contact is the first time in the swing at which the ball's
// sphere reaches the racket face from the front — the root in time of (ball centre -
// racket centre) . n - r_ball, bracketed by a scan at contact_scan_ms and refined by TOMS
// 748 — with the touch point inside the blade disc. The racket velocity at the touch
// point includes the swing's rotation (omega = phi_dot e_z about the Joint-1 axis). The
// ball then leaves with SurfaceImpact(racket) and flies toward +Y (FlightPath, net and
// hitting plane disabled; the net is judged here). Verdict, in this order:
//   miss  no contact with the blade during the swing (or the plan failed);
//   net   the ball does not pass the net: its bottom is below the net top between the
//         posts at the net plane, or it comes down to table height at y <= 137 cm
//         (own half, short of the table, or moving back toward -Y);
//   long  it comes down beyond the far end line (y > 274 cm) or never comes down;
//   wide  it comes down in (137, 274] cm but outside |x| <= 76.25 cm;
//   ok    otherwise: the first table contact is inside the opponent's half.
// Offline/planning use (allocates the return flight).
StrikeJudgement JudgeStrike(const StrikeModel& model, const RobotParams& robot, const StrikePlan& plan,
                            double plan_t0_ms, const FlightPath& incoming);

// The aim of a return and how finely the ideal tilt is searched. The tilt sets the
// return's length (y); its direction across the table (x) follows from the swing timing,
// so only target_y_cm is aimed for (target_x_cm is reported against).
// What tune-fuzzy takes as a throw's ideal tilt: the middle of the largest success
// window of tilt (the most margin against tilt errors, docs/strike.md "Ideal tilt"), or
// the tilt whose return lands on target_y_cm (the first method; kept for comparison).
enum class IdealAim { kWindowCentre = 0, kLandingTarget };
const char* ToString(IdealAim aim) noexcept;  // window_centre, landing_target
bool IdealAimFromString(const std::string& text, IdealAim* aim) noexcept;

struct IdealTiltOptions {
  IdealAim aim = IdealAim::kWindowCentre;
  double window_step_deg = 1.0; // scan grid of the success window (edges refined by bisection)
  double target_x_cm = 0.0;
  // Middle of the window a fast, flat drive can land in: it clears the net only when it
  // lands beyond ~200 cm (docs/strike.md), and the end line is at 274 cm.
  double target_y_cm = 235.0;
  double scan_step_deg = 2.0;   // bracketing grid over the robot's tilt limits
  int brent_bits = 30;          // root/minimum precision in bits
};

struct IdealTilt {
  bool found = false;           // some tilt in the limits makes contact and lands
  double tilt_deg = 0.0;
  double landing_error_cm = std::numeric_limits<double>::infinity();  // |land_y - target_y|
  StrikeJudgement judgement;    // at tilt_deg
  int judgements = 0;           // strike simulations spent
};

// The tilt in [robot.tilt_min_deg, robot.tilt_max_deg] whose return comes down at
// target_y_cm, for a strike planned at the given (true) contact point and time (plan
// clock). A grid from the most closed to the most open face brackets the first upward
// crossing of the target by the landing point (the drive, not the lob that opening the
// face further produces), TOMS 748 refines the root. Without a crossing, Brent's method
// minimises the squared landing error around the best grid node. found == false when no
// tilt makes contact (or the plan fails).
IdealTilt FindIdealTilt(const StrikeModel& model, const RobotParams& robot, const FlightPath& incoming,
                        double x_hp_cm, double z_hp_cm, double t_h_ms, double plan_t0_ms,
                        const IdealTiltOptions& options);

// The success window of tilt of one strike: the contiguous range of tilts in the
// robot's limits whose return is judged ok around the DRIVE, for a strike planned at the
// given contact point and time. A grid at options.window_step_deg over the limits finds
// the runs of ok tilts; the window is the run holding the drive's landing-target tilt
// (FindIdealTilt), else the run nearest to it (a window narrower than the grid is still
// found when the drive tilt lies in it). The drive is chosen rather than the widest run
// because topspin throws also have a lob window at the open-face tilt limit: the largest
// window would jump between the two families from throw to throw, which no smooth
// controller surface can follow (docs/strike.md). The run's edges are bisected to
// edge_tol_deg. found == false when no tilt returns the ball.
struct TiltWindow {
  bool found = false;
  double lo_deg = std::numeric_limits<double>::quiet_NaN();
  double hi_deg = std::numeric_limits<double>::quiet_NaN();
  double centre_deg() const { return 0.5 * (lo_deg + hi_deg); }
  double width_deg() const { return hi_deg - lo_deg; }
  int runs = 0;                 // separate ok runs on the grid (e.g. drive and lob)
  std::vector<std::pair<double, double>> grid_runs;  // every run's first and last ok grid tilt
  StrikeJudgement at_centre;    // the strike at centre_deg()
  IdealTilt drive;              // the landing-target tilt (FindIdealTilt with options)
  int judgements = 0;
};
TiltWindow FindSuccessWindow(const StrikeModel& model, const RobotParams& robot, const FlightPath& incoming,
                             double x_hp_cm, double z_hp_cm, double t_h_ms, double plan_t0_ms,
                             const IdealTiltOptions& options, double edge_tol_deg = 0.02);

// A ball state known at one time (e.g. truth.csv at the hitting plane) turned into a
// FlightPath covering [t_s - before_s, t_s + after_s]: RK4 backwards, then forwards.
FlightPath FlightAround(const BallModel& ball, const SurfaceModel& table, const TableGeometry& geometry,
                        const BallState& state, double t_s, double before_s = 0.06, double after_s = 0.15);

// ---------------------------------------------------------------------------------------
// strike.yml's error sizes of the closed loop's truth + error stand-in (spinstrike/closed_loop.hpp).

// Sizes of the "truth + error" predictor's Gaussian errors. Defaults: the paper's test
// standard deviations (Tables 3 and 4): z 3.29 / 3.70 cm, T_h 8.24 / 15.66 ms (top / back);
// x the same as z (the paper prints no x figure); spin strength 0.10 1/s (PHYSICS.md:
// a quadratic fit over 11 samples at 60 fps with ~3 mm noise).
struct PredictionErrors {
  double x_sd_cm_top = 3.29, x_sd_cm_back = 3.70;
  double z_sd_cm_top = 3.29, z_sd_cm_back = 3.70;
  double t_sd_ms_top = 8.24, t_sd_ms_back = 15.66;
  double spin_sd_per_s = 0.10;
  double misclassify_prob = 0.0;  // chance the spin class is reported wrong
};

}  // namespace spinstrike

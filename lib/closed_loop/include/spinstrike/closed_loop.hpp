// spinstrike/closed_loop.hpp — simulate --strike: every simulated throw's triangulated points
// through the runtime Controller (the robot's own decision path: tracking, spin class,
// prediction, tilt, swing), the committed command's swing against the true ball
// (JudgeStrike), and the paper's Table 5 analogue. A truth + error stand-in replaces the
// controller's prediction by the simulator's crossing plus Gaussian errors, and shares the
// controller's last step (PlanTiltAndSwing).
//
// Clocks: the simulator's log clock in ms is the controller's frame clock, so a command's
// plan is judged with plan_t0_ms = 0. Offline (target spinstrike_closed_loop).
// docs/strike.md has the verdict rules and the measured tables.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/runtime.hpp"
#include "spinstrike/strike.hpp"

namespace spinstrike {

class Rng;              // spinstrike/sim.hpp
struct SimulatedThrow;  // spinstrike/sim.hpp

// The stand-in's prediction, on the plan clock of point 11.
struct ContactPrediction {
  bool valid = false;
  SpinClass spin = SpinClass::kTop;
  double x_hp_cm = 0.0, z_hp_cm = 0.0;
  double t_h_ms = 0.0;          // from point 11 (INTERFACES.md T_h)
  double spin_per_s = 0.0;      // |a_z / v_y| as the controller takes it
  double t_origin_ms = 0.0;     // log-clock time of point 11: the plan clock's zero
  std::string why_invalid;      // e.g. "fewer than 11 points"
};

// The "truth + error" predictor: the simulator's true hitting-plane crossing and T_h plus
// Gaussian errors of the given sizes, the spin class from the truth (flipped with
// misclassify_prob) and the spin strength |a_z/v_y| of the true Magnus acceleration at
// point 11, plus noise. Point 11 is the 11th observed (triangulated) point of the throw;
// invalid when there are fewer than 11 or the ball never reaches the plane.
ContactPrediction PredictTruthPlusError(const SimulatedThrow& ball, const std::vector<WorldPoint>& observed,
                                        const BallModel& model, const PredictionErrors& errors, Rng& rng);

// Time (ms, log clock) of the 11th observed point, NaN when there are fewer.
double Point11TimeMs(const std::vector<WorldPoint>& observed);

// The arm as a real one moves (robot.yml's latency and joints): every plan reaches the arm
// swing_latency_ms after the frame it was planned from (StrikeCommand::t_planned_ms); the
// posture joints (rail, Joints 2-4, tilt) leave the home posture when the first plan arrives
// and move toward the latest arrived plan's targets at their speed limits (each joint on its
// own, at its top speed); the swing starts at the final plan's swing start, or on its arrival
// when that is later. Returns the plan the arm carries out: the final plan's swing timing
// (shifted when late) with the posture the joints hold at the plane crossing.
struct ArmTarget {
  double t_planned_ms = 0;
  StrikePlan plan;
};
struct ArmExecution {
  StrikePlan plan;          // what the arm does
  double late_ms = 0;       // the swing started this much after the final plan's swing start
  double posture_gap_cm = 0;  // racket centre at the crossing: reached against planned
};
ArmExecution ExecuteOnArm(const RobotParams& robot, const std::vector<ArmTarget>& plans);

// One strikes.csv row (INTERFACES.md) and what led to it.
struct StrikeRecord {
  int throw_id = 0;
  std::string spin;          // top / back / none (the truth)
  double launch_deg = 0.0;
  bool planned = false;      // a command was planned (the throw reached its feature point)
  StrikeCommand command;     // the command struck with (the committed one)
  std::string plan_status;   // "ok" or what stopped the plan
  StrikeJudgement judgement;
  double contact_err_cm = std::numeric_limits<double>::quiet_NaN();  // |aimed - true| (x, z) on the plane
  double t_err_ms = std::numeric_limits<double>::quiet_NaN();        // aimed - true contact time
  ArmExecution arm;          // what the arm carried out (planned and committed commands)
};

// Success per spin type and launch angle, like the paper's Table 5, with failure reasons.
struct StrikeTable {
  struct Cell {
    int success = 0, failed = 0;
    std::map<std::string, int> reasons;  // failure reason -> count
  };
  std::map<std::string, std::map<double, Cell>> by_spin_angle;  // spin -> launch_deg -> cell
  std::map<std::string, Cell> by_spin;                          // totals
  void Add(const StrikeRecord& record);
  std::string Markdown() const;  // one table, rows per spin and angle plus totals
  std::string BriefReport() const;  // "top 85.3 % (128/150), back ..."
};

// The closed loop. Invariant: a controller (measured) or a tilt controller and an Rng (the
// stand-in) built from validated parameters (the Create functions check).
class ClosedLoopStriker {
 public:
  // The robot's controller from `params` (regressors, fuzzy, robot; UsePredictor chose the
  // prediction it strikes with).
  static Result<ClosedLoopStriker> Create(const RuntimeParams& params, const StrikeModel& model);
  // The truth + error stand-in: params.fuzzy and params.robot only; `seed` seeds its errors.
  static Result<ClosedLoopStriker> CreateTruthPlusError(const RuntimeParams& params, const StrikeModel& model,
                                                        const PredictionErrors& errors, std::uint64_t seed);
  ClosedLoopStriker(ClosedLoopStriker&&) noexcept;
  ClosedLoopStriker& operator=(ClosedLoopStriker&&) noexcept;
  ~ClosedLoopStriker();

  // A practice round from now on (PracticePlan: each class's k-th planned strike adds its
  // k-th offset to the fuzzy tilt); an empty plan is play. The counts start again at 0.
  void SetPractice(const PracticePlan& plan);
  // Strikes one throw with its observed (triangulated) points and records it.
  const StrikeRecord& Strike(const SimulatedThrow& ball, const std::vector<WorldPoint>& observed);
  const std::vector<StrikeRecord>& records() const { return records_; }
  const StrikeTable& table() const { return table_; }
  // strikes.csv: throw,spin,launch_deg,success,reason,contact_err_cm,t_err_ms,land_x_cm,
  // land_y_cm,z_hp,spin_per_s,tilt_deg (z_hp, spin_per_s: the tilt controller's inputs), then
  // x_hp,t_h_ms (the aimed contact, t_h from t11_ms), spin_pred,plan_spin,spin_from_physics,
  // t11_ms,t_contact_ms,swing_start_ms,replans,plan_status, then the arm's swing_late_ms and
  // posture_gap_cm (ExecuteOnArm) and tilt_offset_deg (the practice offset in tilt_deg).
  // Written atomically.
  Status WriteCsv(const std::string& path) const;

 private:
  ClosedLoopStriker(const RuntimeParams& params, const StrikeModel& model, TiltController tilt);
  // The judge's model for one throw: its own ball and table constants (they vary ball to
  // ball under the scenario's BallToBall), the racket and geometry of model_.
  StrikeModel ModelFor(const SimulatedThrow& ball) const;
  StrikeModel model_;
  RuntimeParams params_;
  TiltController tilt_;
  std::unique_ptr<Controller> controller_;  // measured; null for the stand-in
  std::unique_ptr<Rng> rng_;                // the stand-in's errors
  PredictionErrors errors_;
  PracticePlan practice_;
  int practice_count_[2] = {0, 0};  // planned strikes of the round per class (top, back)
  std::vector<StrikeRecord> records_;
  StrikeTable table_;
};

}  // namespace spinstrike

// The closed loop on simulated throws: the runtime controller, the judge, strikes.csv; and
// the truth + error stand-in (spinstrike_closed_loop).
#include "spinstrike/closed_loop.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "spinstrike/io.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string Percent(int success, int total) { return total > 0 ? Fmt(100.0 * success / total, 1) : "—"; }

}  // namespace

double Point11TimeMs(const std::vector<WorldPoint>& observed) {
  return observed.size() >= 11 ? observed[10].t_ms : kNaN;
}

ContactPrediction PredictTruthPlusError(const SimulatedThrow& ball, const std::vector<WorldPoint>& observed,
                                        const BallModel& model, const PredictionErrors& e, Rng& rng) {
  // Draw every number first, in a fixed order, so one invalid throw does not shift the
  // stream of the next.
  const double nx = rng.Normal(), nz = rng.Normal(), nt = rng.Normal(), ns = rng.Normal(), flip = rng.Uniform();
  ContactPrediction p;
  const FlightEvent* plane = ball.plane();
  const double t11 = Point11TimeMs(observed);
  if (plane == nullptr) {
    p.why_invalid = "the ball never reaches the hitting plane";
    return p;
  }
  if (!std::isfinite(t11)) {
    p.why_invalid = "fewer than 11 observed points";
    return p;
  }
  if (ball.spin == SpinClass::kNone) {
    p.why_invalid = "no spin class";
    return p;
  }
  const bool top = ball.spin == SpinClass::kTop;
  p.spin = top ? SpinClass::kTop : SpinClass::kBack;
  if (flip < e.misclassify_prob) p.spin = top ? SpinClass::kBack : SpinClass::kTop;
  p.t_origin_ms = t11;
  p.x_hp_cm = MToCm(plane->before.p_m.x()) + (top ? e.x_sd_cm_top : e.x_sd_cm_back) * nx;
  p.z_hp_cm = MToCm(plane->before.p_m.z()) + (top ? e.z_sd_cm_top : e.z_sd_cm_back) * nz;
  p.t_h_ms = SToMs(plane->t_s) - t11 + (top ? e.t_sd_ms_top : e.t_sd_ms_back) * nt;
  const BallState s11 = ball.path.StateAt(MsToS(t11));
  const double az_magnus = model.k_magnus_per_rad * s11.w_radps.cross(s11.v_mps).z();
  p.spin_per_s = std::abs(std::abs(az_magnus / s11.v_mps.y()) + e.spin_sd_per_s * ns);
  p.valid = true;
  return p;
}

namespace {

// One posture joint moving toward its targets at a top speed (0: at once).
double JointAt(double start, double speed, const std::vector<std::pair<double, double>>& targets, double t_ms) {
  double x = start;
  for (size_t i = 0; i < targets.size() && targets[i].first < t_ms; ++i) {
    const double until = i + 1 < targets.size() ? std::min(targets[i + 1].first, t_ms) : t_ms;
    const double step = speed > 0 ? speed * (until - targets[i].first) * 1e-3 : INFINITY;
    const double d = targets[i].second - x;
    x += std::abs(d) <= step ? d : std::copysign(step, d);
  }
  return x;
}

}  // namespace

ArmExecution ExecuteOnArm(const RobotParams& robot, const std::vector<ArmTarget>& plans) {
  ArmExecution out;
  if (plans.empty()) return out;
  out.plan = plans.back().plan;
  StrikePlan& p = out.plan;
  const double arrival = plans.back().t_planned_ms + robot.swing_latency_ms;
  out.late_ms = std::max(0.0, arrival - p.swing_start_ms);
  p.swing_start_ms += out.late_ms;
  const double t_cross = p.swing_start_ms + p.swing.TimeAtAngle(robot.swing_start_behind_deg);
  ArmPose home;
  if (ArmInverse(robot, {robot.swing_radius_preferred_cm, robot.home_z_cm}, &home) != KinematicsStatus::kOk) home = p.arm;
  const double start[5] = {robot.home_rail_x_cm, home.theta2_deg, home.theta3_deg, home.theta4_deg, robot.home_tilt_deg};
  const double speed[5] = {robot.rail_speed_cm_s, robot.arm_speed_deg_s, robot.arm_speed_deg_s, robot.arm_speed_deg_s,
                           robot.tilt_speed_deg_s};
  double reached[5];
  for (int j = 0; j < 5; ++j) {
    std::vector<std::pair<double, double>> targets;
    for (const ArmTarget& a : plans) {
      const StrikePlan& q = a.plan;
      const double v[5] = {q.rail_x_cm, q.arm.theta2_deg, q.arm.theta3_deg, q.arm.theta4_deg, q.tilt_deg};
      targets.emplace_back(a.t_planned_ms + robot.swing_latency_ms, v[j]);
    }
    reached[j] = JointAt(start[j], speed[j], targets, t_cross);
  }
  const RacketState planned = RacketAt(robot, p, t_cross);
  p.rail_x_cm = reached[0];
  p.arm = {reached[1], reached[2], reached[3]};
  p.tilt_deg = reached[4];
  out.posture_gap_cm = (RacketAt(robot, p, t_cross).centre_cm - planned.centre_cm).norm();
  return out;
}

void StrikeTable::Add(const StrikeRecord& r) {
  for (Cell* c : {&by_spin_angle[r.spin][r.launch_deg], &by_spin[r.spin]}) {
    if (r.judgement.success()) {
      ++c->success;
    } else {
      ++c->failed;
      ++c->reasons[ToString(r.judgement.reason)];
    }
  }
}

std::string StrikeTable::Markdown() const {
  std::ostringstream ss;
  ss << "| spin | angle (deg) | successful return | failed | success rate (%) | miss | net | long | wide |\n";
  ss << "|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&ss](const std::string& spin, const std::string& angle, const Cell& c) {
    auto n = [&c](const char* reason) {
      auto it = c.reasons.find(reason);
      return std::to_string(it == c.reasons.end() ? 0 : it->second);
    };
    ss << "| " << spin << " | " << angle << " | " << c.success << " | " << c.failed << " | "
       << Percent(c.success, c.success + c.failed) << " | " << n("miss") << " | " << n("net") << " | " << n("long")
       << " | " << n("wide") << " |\n";
  };
  for (const auto& [spin, angles] : by_spin_angle) {
    for (const auto& [angle, cell] : angles) row(spin, Fmt(angle, 1), cell);
    row(spin, "**total**", by_spin.at(spin));
  }
  return ss.str();
}

std::string StrikeTable::BriefReport() const {
  std::ostringstream ss;
  ss << "strikes:";
  bool first = true;
  for (const auto& [spin, c] : by_spin) {
    ss << (first ? " " : ", ") << spin << " " << Percent(c.success, c.success + c.failed) << " % (" << c.success
       << "/" << c.success + c.failed << ")";
    first = false;
  }
  return ss.str();
}

ClosedLoopStriker::ClosedLoopStriker(const RuntimeParams& params, const StrikeModel& model, TiltController tilt)
    : model_(model), params_(params), tilt_(std::move(tilt)) {}
ClosedLoopStriker::ClosedLoopStriker(ClosedLoopStriker&&) noexcept = default;
ClosedLoopStriker& ClosedLoopStriker::operator=(ClosedLoopStriker&&) noexcept = default;
ClosedLoopStriker::~ClosedLoopStriker() = default;

Result<ClosedLoopStriker> ClosedLoopStriker::Create(const RuntimeParams& params, const StrikeModel& model) {
  if (Violations v = model.Validate(); !v.empty()) return ViolationError("strike model", v);
  auto controller = Controller::Create(params);
  if (!controller) return controller.error();
  auto tilt = TiltController::Create(params.fuzzy);
  if (!tilt) return tilt.error();
  ClosedLoopStriker s(params, model, *tilt);
  s.controller_ = std::move(*controller);
  return s;
}

Result<ClosedLoopStriker> ClosedLoopStriker::CreateTruthPlusError(const RuntimeParams& params, const StrikeModel& model,
                                                                  const PredictionErrors& errors, std::uint64_t seed) {
  if (Violations v = model.Validate(); !v.empty()) return ViolationError("strike model", v);
  if (Violations v = params.ValidateTiltAndArm(); !v.empty()) return ViolationError("parameters", v);
  auto tilt = TiltController::Create(params.fuzzy);
  if (!tilt) return tilt.error();
  ClosedLoopStriker s(params, model, *tilt);
  s.rng_ = std::make_unique<Rng>(seed ^ 0x5DEECE66DULL);
  s.errors_ = errors;
  return s;
}

StrikeModel ClosedLoopStriker::ModelFor(const SimulatedThrow& ball) const {
  StrikeModel m = model_;
  m.ball = ball.ball;
  m.table = ball.table;
  return m;
}

void ClosedLoopStriker::SetPractice(const PracticePlan& plan) {
  practice_ = plan;
  practice_count_[0] = practice_count_[1] = 0;
}

const StrikeRecord& ClosedLoopStriker::Strike(const SimulatedThrow& ball, const std::vector<WorldPoint>& observed) {
  StrikeRecord r;
  r.throw_id = ball.index;
  r.spin = ToString(ball.spin);
  r.launch_deg = ball.launch_deg;
  StrikeCommand& c = r.command;
  const double offset_top = practice_.Offset(SpinClass::kTop, practice_count_[0]);
  const double offset_back = practice_.Offset(SpinClass::kBack, practice_count_[1]);
  if (controller_) {
    controller_->SetPracticeTiltOffsets(offset_top, offset_back);
    // The robot's decision path on what the rig saw.
    // Every plan the arm receives until the command is final (it acts on no later one).
    std::vector<ArmTarget> sent;
    bool final_sent = false;
    auto on_plan = [&](const StrikeCommand& k) {
      if (!k.ok || final_sent) return;
      sent.push_back({k.t_planned_ms, k.plan});
      final_sent = k.committed;
    };
    const ThrowDecision d = controller_->Decide(observed.data(), static_cast<int>(observed.size()), on_plan);
    r.planned = d.planned;
    c = d.last;
    if (!d.planned) r.plan_status = "no prediction: the track never reached its feature point";
    if (c.ok && !final_sent) sent.push_back({c.t_planned_ms, c.plan});
    r.arm = ExecuteOnArm(params_.robot, sent);
  } else {
    const ContactPrediction p = PredictTruthPlusError(ball, observed, model_.ball, errors_, *rng_);
    r.planned = p.valid;
    if (!p.valid) {
      r.plan_status = "no prediction: " + p.why_invalid;
    } else {
      c.t11_ms = p.t_origin_ms;
      c.spin = c.plan_spin = p.spin;
      c.primary = c.refined = Prediction{true, p.x_hp_cm, p.z_hp_cm, p.t_h_ms};
      PlanTiltAndSwing(tilt_, params_.robot, c.refined, p.t_origin_ms + p.t_h_ms, p.spin_per_s, p.t_origin_ms,
                       p.spin == SpinClass::kTop ? offset_top : offset_back, &c);
      c.committed = true;
      if (c.ok) r.arm = ExecuteOnArm(params_.robot, {{c.t_planned_ms, c.plan}});
    }
  }
  if (r.planned && c.tilt_status == TiltStatus::kOk && c.plan_spin != SpinClass::kNone)
    ++practice_count_[c.plan_spin == SpinClass::kTop ? 0 : 1];
  const FlightEvent* plane = ball.plane();
  if (r.planned) {
    const Prediction& aim = c.refined;
    if (plane != nullptr && aim.ok) {
      r.contact_err_cm = std::hypot(aim.x_hp_cm - MToCm(plane->before.p_m.x()), aim.z_hp_cm - MToCm(plane->before.p_m.z()));
      r.t_err_ms = c.t_contact_ms - SToMs(plane->t_s);
    }
    if (c.tilt_status != TiltStatus::kOk) {
      r.plan_status = std::string("fuzzy: ") + ToString(c.tilt_status);
    } else if (!aim.ok) {
      r.plan_status = "no prediction: the predictor failed";
    } else {
      r.plan_status = ToString(c.plan.status);
      // The plan is on the frame clock, which is the simulator's log clock.
      if (c.ok) r.judgement = JudgeStrike(ModelFor(ball), params_.robot, r.arm.plan, 0.0, ball.path);
    }
  }
  records_.push_back(r);
  table_.Add(records_.back());
  return records_.back();
}

Status ClosedLoopStriker::WriteCsv(const std::string& path) const {
  auto csv = CsvWriter::Open(path, {"throw", "spin", "launch_deg", "success", "reason", "contact_err_cm", "t_err_ms",
                                    "land_x_cm", "land_y_cm", "z_hp", "spin_per_s", "tilt_deg", "x_hp", "t_h_ms",
                                    "spin_pred", "plan_spin", "spin_from_physics", "t11_ms", "t_contact_ms",
                                    "swing_start_ms", "replans", "plan_status", "swing_late_ms", "posture_gap_cm",
                                    "tilt_offset_deg"},
                             17);
  if (!csv) return csv.error();
  for (const StrikeRecord& r : records_) {
    const StrikeCommand& c = r.command;
    const bool aimed = r.planned && c.refined.ok;
    const bool tilted = aimed && c.tilt_status == TiltStatus::kOk;
    csv->Row({r.throw_id, r.spin, r.launch_deg, r.judgement.success() ? 1 : 0, ToString(r.judgement.reason),
              r.contact_err_cm, r.t_err_ms, r.judgement.land_x_cm, r.judgement.land_y_cm, tilted ? c.tilt_z_cm : kNaN,
              tilted ? c.tilt_spin_per_s : kNaN, tilted ? c.tilt_deg : kNaN, aimed ? c.refined.x_hp_cm : kNaN,
              aimed ? c.refined.t_h_ms : kNaN, r.planned ? ToString(c.spin) : "", r.planned ? ToString(c.plan_spin) : "",
              r.planned ? (c.spin_from_physics ? 1 : 0) : 0, r.planned ? c.t11_ms : kNaN, aimed ? c.t_contact_ms : kNaN,
              c.ok ? c.plan.swing_start_ms : kNaN, c.replans, r.plan_status, c.ok ? r.arm.late_ms : kNaN,
              c.ok ? r.arm.posture_gap_cm : kNaN, tilted ? c.tilt_offset_deg : kNaN});
  }
  return csv->Commit();
}

}  // namespace spinstrike

// The closed loop on simulated throws and the truth + error predictor (spinstrike_strike_sim).
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/strike.hpp"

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

ClosedLoopStriker::ClosedLoopStriker(const ParamFolder& params, const StrikeModel& model, TiltController controller,
                                     StrikePredictor predictor)
    : model_(model), robot_(params.runtime.robot), controller_(std::move(controller)), predictor_(std::move(predictor)) {}

Result<ClosedLoopStriker> ClosedLoopStriker::Create(const ParamFolder& params, const StrikeModel& model,
                                                    StrikePredictor predictor) {
  auto controller = TiltController::Create(params.runtime.fuzzy);
  if (!controller) return controller.error();
  if (auto problems = ValidateStrikeModel(model); !problems.empty())
    return Error{"strike model: " + problems.front()};
  if (!predictor) return Error{"closed loop: no predictor given"};
  return ClosedLoopStriker(params, model, *controller, std::move(predictor));
}

const StrikeRecord& ClosedLoopStriker::Strike(const SimulatedThrow& ball, const std::vector<WorldPoint>& observed) {
  StrikeRecord r;
  r.throw_id = ball.index;
  r.spin = ToString(ball.spin);
  r.launch_deg = ball.launch_deg;
  r.prediction = predictor_(ball, observed);
  const ContactPrediction& p = r.prediction;
  const FlightEvent* plane = ball.plane();
  if (!p.valid) {
    r.plan_status = "no prediction: " + p.why_invalid;
  } else {
    if (plane != nullptr) {
      r.contact_err_cm = std::hypot(p.x_hp_cm - MToCm(plane->before.p_m.x()), p.z_hp_cm - MToCm(plane->before.p_m.z()));
      r.t_err_ms = p.t_origin_ms + p.t_h_ms - SToMs(plane->t_s);
    }
    const TiltResult tilt = controller_.Evaluate(p.spin, p.z_hp_cm, p.spin_per_s);
    if (tilt.status != TiltStatus::kOk) {
      r.plan_status = std::string("fuzzy: ") + ToString(tilt.status);
    } else {
      r.tilt_deg = tilt.tilt_deg;
      const StrikePlan plan = PlanStrike(robot_, p.x_hp_cm, p.z_hp_cm, p.t_h_ms, tilt.tilt_deg);
      r.plan_status = ToString(plan.status);
      r.judgement = JudgeStrike(model_, robot_, plan, p.t_origin_ms, ball.path);
    }
  }
  records_.push_back(r);
  table_.Add(records_.back());
  return records_.back();
}

Status ClosedLoopStriker::WriteCsv(const std::string& path) const {
  auto csv = CsvWriter::Open(path, {"throw", "spin", "launch_deg", "success", "reason", "contact_err_cm", "t_err_ms",
                                    "land_x_cm", "land_y_cm", "tilt_deg", "x_hp", "z_hp", "t_h_ms", "spin_per_s",
                                    "plan_status"});
  if (!csv) return csv.error();
  for (const StrikeRecord& r : records_) {
    const ContactPrediction& p = r.prediction;
    csv->Row({r.throw_id, r.spin, r.launch_deg, r.judgement.success() ? 1 : 0, ToString(r.judgement.reason),
              r.contact_err_cm, r.t_err_ms, r.judgement.land_x_cm, r.judgement.land_y_cm, r.tilt_deg,
              p.valid ? p.x_hp_cm : kNaN, p.valid ? p.z_hp_cm : kNaN, p.valid ? p.t_h_ms : kNaN,
              p.valid ? p.spin_per_s : kNaN, r.plan_status});
  }
  return csv->Commit();
}

}  // namespace spinstrike

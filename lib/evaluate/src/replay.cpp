// The replay of a log through the runtime controller, and its predictions CSV.
#include <cmath>
#include <sstream>

#include "spinstrike/evaluate.hpp"

namespace spinstrike {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::string ReplaySummary::BriefReport() const {
  std::ostringstream ss;
  ss << throws << " throws, " << planned << " planned, " << committed << " committed, " << lost
     << " lost before the feature point; " << frames << " frames, " << accepted << " points accepted, " << jumps
     << " impossible jumps, " << not_finite << " non-finite, " << time_backwards << " time going backwards";
  return ss.str();
}

Result<ReplaySummary> Replay(SampleSource& source, Controller& controller, std::vector<ReplayRow>* rows,
                             const std::function<void(long long)>& progress) {
  ReplaySummary sum;
  StrikeCommand first;
  auto after = [&] {
    const unsigned ev = controller.events();
    if (ev & kEventPlanned) first = controller.command();
    if (ev & kEventThrowEnded) {
      ++sum.throws;
      const StrikeCommand& last = controller.last_throw();
      if (ev & kEventTrackLost) ++sum.lost;
      if (last.points > 0 && (last.primary.ok || last.physics.ok || last.paper.ok)) {
        ++sum.planned;
        if (last.committed) ++sum.committed;
        rows->push_back({controller.last_throw_id(), first, last});
      }
      first = StrikeCommand{};
    }
  };
  LogSample s;
  while (true) {
    auto more = source.Next(&s);
    if (!more) return more.error();
    if (!*more) break;
    ++sum.frames;
    Frame f;
    f.t_ms = s.t_ms;
    f.valid = s.valid;
    f.x_cm = s.p_cm.x(), f.y_cm = s.p_cm.y(), f.z_cm = s.p_cm.z();
    switch (controller.Update(f)) {
      case FrameStatus::kAccepted: ++sum.accepted; break;
      case FrameStatus::kNotFinite: ++sum.not_finite; break;
      case FrameStatus::kTimeBackwards: ++sum.time_backwards; break;
      case FrameStatus::kImpossibleJump: ++sum.jumps; break;
      default: break;
    }
    after();
    if (progress && (sum.frames & 4095) == 0) progress(sum.frames);
  }
  controller.Finish();
  after();
  return sum;
}

const std::vector<std::string>& ReplayColumns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c = {"throw", "spin", "spin_pred", "x_hp", "z_hp", "t_h_ms", "tilt_deg"};
    for (const char* p : {"paper", "physics", "hybrid", "refined"})
      for (const char* q : {"x_hp_", "z_hp_", "t_h_ms_"}) c.push_back(std::string(q) + p);
    for (const char* q : {"committed", "t11_ms", "t_contact_ms", "spin_az_vy", "spin_score", "plan_status", "rail_x_cm",
                          "swing_radius_cm", "theta2_deg", "theta3_deg", "theta4_deg", "swing_start_ms",
                          "tilt_deg_refined", "swing_start_ms_refined"})
      c.push_back(q);
    return c;
  }();
  return cols;
}

Status WriteReplayCsv(const std::string& path, const std::vector<ReplayRow>& rows) {
  auto csv = CsvWriter::Open(path, ReplayColumns(), 12);
  if (!csv) return csv.error();
  for (const ReplayRow& r : rows) {
    const StrikeCommand& c = r.first;
    const Prediction& p = c.primary;
    auto v = [](const Prediction& q, double Prediction::*m) { return q.ok ? q.*m : kNaN; };
    const bool planned = c.plan.status == KinematicsStatus::kOk && c.ok;
    // spin: the class at the end (every pre-bounce point, extract-dataset's view); spin_pred: at point 11.
    std::vector<CsvWriter::Field> row = {r.throw_id, ToString(r.last.spin), ToString(c.spin), v(p, &Prediction::x_hp_cm),
                                         v(p, &Prediction::z_hp_cm), v(p, &Prediction::t_h_ms),
                                         c.tilt_status == TiltStatus::kOk && p.ok ? c.tilt_deg : kNaN};
    for (const Prediction* q : {&c.paper, &c.physics, &c.hybrid, &r.last.refined}) {
      row.emplace_back(v(*q, &Prediction::x_hp_cm));
      row.emplace_back(v(*q, &Prediction::z_hp_cm));
      row.emplace_back(v(*q, &Prediction::t_h_ms));
    }
    row.emplace_back(r.last.committed ? 1 : 0);
    row.emplace_back(c.t11_ms);
    row.emplace_back(p.ok ? c.t_contact_ms : kNaN);
    row.emplace_back(c.spin_az_vy_per_s);
    row.emplace_back(c.spin_score);
    row.emplace_back(ToString(c.plan.status));
    row.emplace_back(planned ? c.plan.rail_x_cm : kNaN);
    row.emplace_back(planned ? c.plan.swing_radius_cm : kNaN);
    row.emplace_back(planned ? c.plan.arm.theta2_deg : kNaN);
    row.emplace_back(planned ? c.plan.arm.theta3_deg : kNaN);
    row.emplace_back(planned ? c.plan.arm.theta4_deg : kNaN);
    row.emplace_back(planned ? c.plan.swing_start_ms : kNaN);
    const bool last_ok = r.last.ok;
    row.emplace_back(last_ok ? r.last.tilt_deg : kNaN);
    row.emplace_back(last_ok ? r.last.plan.swing_start_ms : kNaN);
    csv->Row(row);
  }
  return csv->Commit();
}

}  // namespace spinstrike

// The replay of a log through the runtime controller, and the predictions CSV.
#include <cmath>
#include <limits>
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

namespace {

// One ThrowDecision per ended throw that reached its feature point, from the controller's
// events after each call.
class DecisionCollector {
 public:
  DecisionCollector(Controller& controller, ReplaySummary* sum, std::vector<ThrowDecision>* rows)
      : controller_(controller), sum_(sum), rows_(rows) {}
  void AfterCall() {
    const unsigned ev = controller_.events();
    if (ev & kEventPlanned) {
      first_ = controller_.command();
      planned_ = true;
    }
    if (ev & kEventThrowEnded) {
      ++sum_->throws;
      if (ev & kEventTrackLost) ++sum_->lost;
      if (planned_) {
        ThrowDecision d;
        d.throw_id = controller_.last_throw_id();
        d.planned = true;
        d.first = first_;
        d.last = controller_.last_throw();
        d.tracks = 1;
        ++sum_->planned;
        if (d.last.committed) ++sum_->committed;
        rows_->push_back(d);
      }
      planned_ = false;
    }
  }
  void Count(FrameStatus status) {
    switch (status) {
      case FrameStatus::kAccepted: ++sum_->accepted; break;
      case FrameStatus::kNotFinite: ++sum_->not_finite; break;
      case FrameStatus::kTimeBackwards: ++sum_->time_backwards; break;
      case FrameStatus::kImpossibleJump: ++sum_->jumps; break;
      default: break;
    }
  }

 private:
  Controller& controller_;
  ReplaySummary* sum_;
  std::vector<ThrowDecision>* rows_;
  StrikeCommand first_;
  bool planned_ = false;
};

}  // namespace

Result<ReplaySummary> Replay(SampleSource& source, Controller& controller, std::vector<ThrowDecision>* rows,
                             const std::function<void(long long)>& progress) {
  ReplaySummary sum;
  DecisionCollector collect(controller, &sum, rows);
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
    collect.Count(controller.Update(f));
    collect.AfterCall();
    if (progress && (sum.frames & 4095) == 0) progress(sum.frames);
  }
  controller.Finish();
  collect.AfterCall();
  return sum;
}

Result<ReplaySummary> ReplayCameraLog(const CameraLog& log, Controller& controller, std::vector<ThrowDecision>* rows,
                                      const std::function<void(long long)>& progress) {
  if (!controller.params().rig) return Error{log.file + ": the controller has no rig (rig.yml) for camera detections"};
  ReplaySummary sum;
  DecisionCollector collect(controller, &sum, rows);
  long long detections = 0;
  for (const CameraDetection& d : log.detections) {
    // The log's camera indices are into the rig it was read with: the controller's.
    collect.Count(controller.UpdateCamera(d.camera, d.t_ms, d.u, d.v));
    sum.frames += controller.rig_point_count();
    collect.AfterCall();
    if (progress && (++detections & 4095) == 0) progress(detections);
  }
  controller.Finish();
  sum.frames += controller.rig_point_count();
  collect.AfterCall();
  return sum;
}

const std::vector<std::string>& PredictionColumns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c = {"throw", "spin", "spin_pred", "x_hp", "z_hp", "t_h_ms", "tilt_deg",
                                  "err_x_cm", "err_z_cm", "err_t_ms"};
    for (const char* p : {"paper", "physics", "hybrid", "refined"})
      for (const char* q : {"x_hp_", "z_hp_", "t_h_ms_"}) c.push_back(std::string(q) + p);
    for (const char* q : {"plan_spin", "tilt_z_cm", "tilt_spin_per_s", "plan_spin_refined", "tilt_z_cm_refined",
                          "tilt_spin_per_s_refined", "tilt_deg_refined", "spin_from_physics", "spin_final", "replans",
                          "committed", "t11_ms", "t_contact_ms", "spin_az_vy", "spin_score", "plan_status",
                          "rail_x_cm", "swing_radius_cm", "theta2_deg", "theta3_deg", "theta4_deg", "swing_start_ms",
                          "swing_start_ms_refined"})
      c.push_back(q);
    return c;
  }();
  return cols;
}

Status WritePredictionsCsv(const std::string& path, const std::vector<PredictionRow>& rows) {
  auto csv = CsvWriter::Open(path, PredictionColumns(), 17);
  if (!csv) return csv.error();
  auto v = [](const Prediction& q, double Prediction::*m) { return q.ok ? q.*m : kNaN; };
  for (const PredictionRow& r : rows) {
    static const ThrowDecision kNone;
    const ThrowDecision& d = r.decision != nullptr ? *r.decision : kNone;
    const StrikeCommand& c = d.first;
    const StrikeCommand& last = d.last;
    const Prediction& p = c.primary;
    const bool tilted = d.planned && p.ok && c.tilt_status == TiltStatus::kOk;
    const bool tilted_last = d.planned && last.refined.ok && last.tilt_status == TiltStatus::kOk;
    const bool planned = d.planned && c.ok;
    auto err = [&](double pred, double label) { return r.labelled && p.ok ? pred - label : kNaN; };
    std::vector<CsvWriter::Field> row = {r.throw_id, r.spin, d.planned ? ToString(c.spin) : "",
                                         v(p, &Prediction::x_hp_cm), v(p, &Prediction::z_hp_cm),
                                         v(p, &Prediction::t_h_ms), tilted ? c.tilt_deg : kNaN,
                                         err(p.x_hp_cm, r.x_hit), err(p.z_hp_cm, r.z_hit), err(p.t_h_ms, r.t_hit_ms)};
    for (const Prediction* q : {&c.paper, &c.physics, &c.hybrid, &last.refined}) {
      row.emplace_back(v(*q, &Prediction::x_hp_cm));
      row.emplace_back(v(*q, &Prediction::z_hp_cm));
      row.emplace_back(v(*q, &Prediction::t_h_ms));
    }
    row.emplace_back(tilted ? ToString(c.plan_spin) : "");
    row.emplace_back(tilted ? c.tilt_z_cm : kNaN);
    row.emplace_back(tilted ? c.tilt_spin_per_s : kNaN);
    row.emplace_back(tilted_last ? ToString(last.plan_spin) : "");
    row.emplace_back(tilted_last ? last.tilt_z_cm : kNaN);
    row.emplace_back(tilted_last ? last.tilt_spin_per_s : kNaN);
    row.emplace_back(tilted_last ? last.tilt_deg : kNaN);
    row.emplace_back(d.planned && c.spin_from_physics ? 1 : 0);
    row.emplace_back(d.planned ? ToString(last.spin) : "");
    row.emplace_back(last.replans);
    row.emplace_back(last.committed ? 1 : 0);
    row.emplace_back(d.planned ? c.t11_ms : kNaN);
    row.emplace_back(p.ok ? c.t_contact_ms : kNaN);
    row.emplace_back(d.planned ? c.spin_az_vy_per_s : kNaN);
    row.emplace_back(d.planned ? c.spin_score : kNaN);
    row.emplace_back(d.planned ? ToString(c.plan.status) : "not planned");
    row.emplace_back(planned ? c.plan.rail_x_cm : kNaN);
    row.emplace_back(planned ? c.plan.swing_radius_cm : kNaN);
    row.emplace_back(planned ? c.plan.arm.theta2_deg : kNaN);
    row.emplace_back(planned ? c.plan.arm.theta3_deg : kNaN);
    row.emplace_back(planned ? c.plan.arm.theta4_deg : kNaN);
    row.emplace_back(planned ? c.plan.swing_start_ms : kNaN);
    row.emplace_back(d.planned && last.ok ? last.plan.swing_start_ms : kNaN);
    csv->Row(row);
  }
  return csv->Commit();
}

}  // namespace spinstrike

// Free-running cameras of a simulation (FreeRunningCameraConfig): per-camera frame clocks,
// detections, and their files (camera_detections.csv, rig.yml, camera truth).
#include <algorithm>
#include <cmath>
#include <tuple>

#include "internal.hpp"

namespace spinstrike::internal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Each camera's own stream, independent of the launcher's, the stereo noise's and the other
// cameras' (adding or retuning one camera changes nothing else).
std::uint64_t CameraSeed(std::uint64_t seed, size_t index) {
  return seed ^ 0xC2B2AE3D27D4EB4FULL ^ (0x165667B19E3779F9ULL * static_cast<std::uint64_t>(index + 1));
}

RigCamera ToRigCamera(const FreeRunningCameraConfig& config, const PinholeCamera& cam) {
  RigCamera c;
  c.name = config.name;
  c.image_width = cam.width;
  c.image_height = cam.height;
  c.K = cam.K;
  c.D = cam.distortion;
  c.cam_from_world.linear() = cam.R_cam_from_world;
  c.cam_from_world.translation() = cam.t_cam_from_world_cm;
  c.time_offset_ms = 0.0;  // the true offsets are in camera_truth.csv: estimating them is the user's job
  return c;
}

}  // namespace

FreeRunningLog::FreeRunningLog(const Scenario& scenario, std::uint64_t seed)
    : scenario_path_(scenario.path), radius_cm_(MToCm(scenario.ball.radius_m)), noise_(scenario.noise) {
  for (size_t i = 0; i < scenario.free_running_cameras.size(); ++i) {
    const FreeRunningCameraConfig& config = scenario.free_running_cameras[i];
    Camera c{config, PinholeCamera::FromConfig(config.camera, config.image_width, config.image_height),
             Rng(CameraSeed(seed, i)), 0, {}};
    c.summary.name = config.name;
    cameras_.push_back(std::move(c));
  }
}

void FreeRunningLog::Advance(double until_ms, bool inclusive, const SimulatedThrow* ball) {
  for (size_t ci = 0; ci < cameras_.size(); ++ci) {
    Camera& c = cameras_[ci];
    const double period_ms = c.config.period_ms();
    while (true) {
      // From the frame index, not accumulated: no drift over a long log.
      const double t_true = c.config.phase_ms + static_cast<double>(c.next_frame) * period_ms;
      if (inclusive ? t_true > until_ms : t_true >= until_ms) break;
      const double t_ms = t_true - c.config.time_offset_ms + c.config.jitter_ms * c.rng.Normal();
      Eigen::Vector3d p_cm = Eigen::Vector3d::Constant(kNaN);
      bool in_flight = false;
      if (ball != nullptr) {
        const double t_s = MsToS(t_true);
        if (t_s >= ball->path.t_begin_s() && t_s <= ball->path.t_end_s()) {
          p_cm = MToCm(1.0) * ball->path.StateAt(t_s).p_m;
          in_flight = true;
        }
      }
      bool is_false = false;
      const Detection d = Detect(c.pinhole, in_flight ? &p_cm : nullptr, radius_cm_, noise_, c.rng, &is_false);
      if (d.valid) rows_.push_back({t_ms, static_cast<int>(ci), d});
      if (in_flight) {
        Eigen::Vector3d uvr = Eigen::Vector3d::Constant(kNaN);
        if (c.pinhole.Sees(p_cm, radius_cm_)) {
          const Eigen::Vector2d uv = c.pinhole.Project(p_cm);
          uvr = {uv.x(), uv.y(), c.pinhole.ApparentRadiusPx(p_cm, radius_cm_)};
        }
        truth_.push_back({t_true, t_ms, static_cast<int>(ci), c.next_frame, ball->index, p_cm, uvr});
        ++c.summary.ball_frames;
      }
      c.summary.detections += d.valid;
      c.summary.false_detections += is_false;
      ++c.summary.frames;
      ++c.next_frame;
    }
  }
}

std::vector<FreeRunningCameraSummary> FreeRunningLog::Summaries() const {
  std::vector<FreeRunningCameraSummary> out;
  for (const Camera& c : cameras_) out.push_back(c.summary);
  return out;
}

Status FreeRunningLog::Write(const std::string& out_dir, const Provenance& provenance,
                             std::vector<std::string>* files) const {
  // Time order across cameras (INTERFACES.md, camera detections CSV); ties by camera.
  std::vector<const Row*> rows;
  for (const Row& r : rows_) rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Row* a, const Row* b) { return std::tie(a->t_ms, a->camera) < std::tie(b->t_ms, b->camera); });
  std::vector<const TruthRow*> truth;
  for (const TruthRow& t : truth_) truth.push_back(&t);
  std::stable_sort(truth.begin(), truth.end(), [](const TruthRow* a, const TruthRow* b) {
    return std::tie(a->t_true_ms, a->camera) < std::tie(b->t_true_ms, b->camera);
  });

  const std::string det_path = JoinPath(out_dir, "camera_detections.csv");
  const std::string truth_path = JoinPath(out_dir, "camera_truth.csv");
  const std::string pos_path = JoinPath(out_dir, "camera_truth_positions.csv");
  const std::string rig_path = JoinPath(out_dir, "rig.yml");
  // 17 digits: a reader sees the simulator's doubles exactly.
  auto det = CsvWriter::Open(det_path, {"camera", "t_ms", "u", "v", "r"}, 17);
  if (!det) return det.error();
  for (const Row* r : rows) det->Row({cameras_[static_cast<size_t>(r->camera)].config.name, r->t_ms, r->d.u, r->d.v, r->d.r});
  auto pos = CsvWriter::Open(pos_path, CameraTruthPositionColumns(), 17);
  if (!pos) return pos.error();
  for (const TruthRow* t : truth)
    pos->Row({cameras_[static_cast<size_t>(t->camera)].config.name, t->frame, t->t_true_ms, t->t_ms, t->throw_id,
              t->p_cm.x(), t->p_cm.y(), t->p_cm.z(), t->uvr_px.x(), t->uvr_px.y(), t->uvr_px.z()});
  auto clocks = CsvWriter::Open(truth_path, CameraTruthColumns());
  if (!clocks) return clocks.error();
  for (const Camera& c : cameras_)
    clocks->Row({c.config.name, c.config.fps, c.config.time_offset_ms, c.config.jitter_ms, c.config.phase_ms,
                 c.summary.frames, c.summary.ball_frames, c.summary.detections, c.summary.false_detections});

  RigFile rig;
  for (const Camera& c : cameras_) rig.rig.cameras.push_back(ToRigCamera(c.config, c.pinhole));
  rig.notes.push_back("the free-running cameras of the simulated scenario " +
                      (scenario_path_.empty() ? std::string("(built in code)") : scenario_path_) +
                      ": true poses and lenses");
  rig.notes.push_back("time_offset_ms is 0 for every camera: the true offsets (true time = timestamp + "
                      "time_offset_ms) are in camera_truth.csv");
  rig.provenance = provenance;

  for (CsvWriter* w : {&*det, &*pos, &*clocks})
    if (Status st = w->Commit(); !st) return st.error();
  if (Status st = SaveRig(rig_path, rig); !st) return st.error();
  for (const std::string& f : {det_path, rig_path, truth_path, pos_path}) files->push_back(f);
  return Status::Ok();
}

}  // namespace spinstrike::internal

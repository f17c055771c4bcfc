// What is left in the real rig's residuals, and what refining the lenses does (a CLI that
// prints figures; docs/rig.md, "What is left in the residuals"):
//   build/bench/rig_residual_study [--rig FILE]   (default: configs/rig-lfg.yml; ~7 min)
// 1. The rig is refined on four recordings (poses, clock offsets; then also the lenses).
// 2. Two other recordings are fitted with all three cameras and the refined rig: per camera
//    the median residual, the correlation of one detection's residual with the next one's
//    (the same track, < 8 ms apart), and the mean residual in four rings of image radius.
// 3. Three other recordings are judged by leaving each camera out, with either rig.
// 0. First, the detector's own noise on those three, with no model (DetectorNoise).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "spinstrike/params.hpp"
#include "spinstrike/tracks.hpp"

namespace spinstrike {
namespace {

const std::string kLogs = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/lfg-launcher/camera-detections/";

int Residuals(const RigGeometry& rig, const std::string& path) {
  auto log = ReadCameraLog(path, rig);
  if (!log) return std::fprintf(stderr, "%s\n", log.error().message.c_str()), 1;
  auto fit = FitTracks(*log, rig, TrackOptions{});
  if (!fit) return std::fprintf(stderr, "%s\n", fit.error().message.c_str()), 1;
  const RigGeometry& fr = fit->summary.rig;
  for (size_t c = 0; c < fr.cameras.size(); ++c) {
    auto lens = LensModel::Create(fr.cameras[c].K, fr.cameras[c].D, "K", "D");
    std::vector<double> e;
    double ac_num = 0, ac_den = 0, prev_x = 0, prev_y = 0, prev_t = -1e9;
    double ring_sum[4] = {0, 0, 0, 0}, ring_n[4] = {0, 0, 0, 0};
    const double cx = fr.cameras[c].image_width / 2.0, cy = fr.cameras[c].image_height / 2.0;
    const double r_max = std::hypot(cx, cy);
    for (const CameraDetection& d : log->detections) {
      if (d.camera != static_cast<int>(c)) continue;
      const double t = d.t_ms + fr.cameras[c].time_offset_ms;
      const FittedTrack* track = nullptr;
      for (const FittedTrack& x : fit->tracks)
        if (x.Covers(t)) track = &x;
      Eigen::Vector2d uv;
      if (!track || !ProjectWorld(fr.cameras[c], *lens, track->Position(t), &uv)) {
        prev_t = -1e9;
        continue;
      }
      const double rx = d.u - uv.x(), ry = d.v - uv.y(), n = std::hypot(rx, ry);
      if (n > 5) {  // not the ball's (the fit's outliers lie beyond 8 px; 5 keeps the core)
        prev_t = -1e9;
        continue;
      }
      e.push_back(n);
      if (t - prev_t < 8) {
        ac_num += rx * prev_x + ry * prev_y;
        ac_den += rx * rx + ry * ry;
      }
      prev_x = rx, prev_y = ry, prev_t = t;
      const int ring = std::min(3, static_cast<int>(4 * std::hypot(d.u - cx, d.v - cy) / r_max));
      ring_sum[ring] += n;
      ring_n[ring] += 1;
    }
    std::sort(e.begin(), e.end());
    std::printf("%s, camera %s: %zu detections, residual median %.2f px, lag-1 correlation %.2f, by image radius",
                log->file.c_str(), fr.cameras[c].name.c_str(), e.size(), e.empty() ? NAN : e[e.size() / 2],
                ac_den > 0 ? ac_num / ac_den : NAN);
    for (int k = 0; k < 4; ++k) std::printf(" %.2f", ring_n[k] > 0 ? ring_sum[k] / ring_n[k] : NAN);
    std::printf(" px\n");
  }
  return 0;
}

// The detector's own frame-to-frame noise, from no model at all: each run of 7 consecutive
// detections of one camera (2-8 ms apart) fitted with a quadratic in time per image axis;
// the residuals' sum of squares over their degrees of freedom (7 - 3 per axis). Windows with
// a residual beyond 5 px (a bounce, a stray) are skipped. A track that were exact would still
// sit 1.18 sigma (the median of a 2-D normal's radius) from the detections.
void DetectorNoise(const RigGeometry& rig, const std::vector<std::string>& paths) {
  constexpr int kW = 7;
  std::vector<double> ss(rig.cameras.size(), 0.0);
  std::vector<long long> windows(rig.cameras.size(), 0);
  for (const std::string& path : paths) {
    auto log = ReadCameraLog(path, rig);
    if (!log) continue;
    std::vector<std::vector<const CameraDetection*>> by(rig.cameras.size());
    for (const CameraDetection& d : log->detections) by[static_cast<size_t>(d.camera)].push_back(&d);
    for (size_t c = 0; c < by.size(); ++c) {
      const auto& d = by[c];
      for (size_t i = 0; i + kW <= d.size(); ++i) {
        bool ok = true;
        for (int k = 0; k + 1 < kW && ok; ++k) {
          const double dt = d[i + k + 1]->t_ms - d[i + k]->t_ms;
          ok = dt > 2.0 && dt < 8.0;
        }
        if (!ok) continue;
        Eigen::Matrix<double, kW, 3> A;
        Eigen::Matrix<double, kW, 2> y;
        for (int k = 0; k < kW; ++k) {
          const double t = d[i + k]->t_ms - d[i + kW / 2]->t_ms;
          A.row(k) << 1.0, t, t * t;
          y.row(k) << d[i + k]->u, d[i + k]->v;
        }
        const Eigen::Matrix<double, kW, 2> r = y - A * A.colPivHouseholderQr().solve(y);
        if (r.cwiseAbs().maxCoeff() > 5.0) continue;
        ss[c] += r.squaredNorm();
        ++windows[c];
      }
    }
  }
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    const double sigma = std::sqrt(ss[c] / std::max(1.0, 2.0 * (kW - 3) * windows[c]));
    std::printf("detector noise, camera %s: %lld windows of %d detections, sd %.2f px per axis, "
                "median distance of an exact track %.2f px\n",
                rig.cameras[c].name.c_str(), windows[c], kW, sigma, 1.1774 * sigma);
  }
}

int Main(int argc, char** argv) {
  std::string rig_path = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/rig-lfg.yml";
  if (argc == 3 && std::string(argv[1]) == "--rig") rig_path = argv[2];
  else if (argc != 1) return std::fprintf(stderr, "usage: rig_residual_study [--rig FILE]\n"), 2;
  auto rig = LoadRig(rig_path);
  if (!rig) return std::fprintf(stderr, "%s\n", rig.error().message.c_str()), 1;
  const std::vector<std::string> refine = {kLogs + "n1_n1.csv", kLogs + "p0_p0.csv", kLogs + "p3_p1.csv",
                                           kLogs + "n3_p3.csv"};
  const std::vector<std::string> judge = {kLogs + "n1_n3.csv", kLogs + "n3_n5.csv", kLogs + "p2_p2.csv"};
  DetectorNoise(rig->rig, judge);
  for (bool lenses : {false, true}) {
    RigTrackingOptions ro;
    ro.refine_rig = true;
    ro.refine_logs = static_cast<int>(refine.size());
    ro.track.refine_intrinsics = lenses;
    auto refined = TrackCameraLogs(refine, rig->rig, ro);
    if (!refined) return std::fprintf(stderr, "%s\n", refined.error().message.c_str()), 1;
    std::printf("== rig refined on 4 recordings, lenses %s\n", lenses ? "refined too" : "as published");
    if (!lenses)
      for (const std::string& p : {judge[0], judge[1]})
        if (int rc = Residuals(refined->refinement.rig, p); rc != 0) return rc;
    RigTrackingOptions jo;
    jo.leave_one_camera_out = true;
    auto judged = TrackCameraLogs(judge, refined->refinement.rig, jo);
    if (!judged) return std::fprintf(stderr, "%s\n", judged.error().message.c_str()), 1;
    for (size_t c = 0; c < judged->rig.cameras.size(); ++c) {
      const std::array<double, 5>& l = refined->refinement.lens_change[c];
      std::printf("camera %s: residual %.2f px, left out median %.2f px (p90 %.2f; %lld triangulated frames), whole "
                  "span %.2f px (%lld frames); lens change: focal %.3f %%, principal point %.1f, %.1f px, k1 %.4f, "
                  "k2 %.4f\n",
                  judged->rig.cameras[c].name.c_str(), judged->median_residual_px[c], judged->loo_median_px[c],
                  judged->loo_p90_px[c], judged->loo_detections[c], judged->loo_span_median_px[c],
                  judged->loo_span_detections[c], 100 * l[0], l[1], l[2], l[3], l[4]);
    }
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace
}  // namespace spinstrike

int main(int argc, char** argv) { return spinstrike::Main(argc, argv); }

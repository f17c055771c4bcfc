// Leave one camera out (spinstrike_tracks): the tracks of the other cameras against the
// left-out camera's own detections.
#include <algorithm>
#include <cmath>

#include "internal.hpp"

namespace spinstrike {
namespace {

using tracks_internal::Frame;
using tracks_internal::Quantile;

// True when every fitting camera has an inlier of the track within kLeaveOneOutBracketMs
// before and after t.
bool Triangulated(const FittedTrack& tr, const std::vector<int>& cameras, double t) {
  for (int c : cameras) {
    const std::vector<double>& ts = tr.camera_t_ms[static_cast<size_t>(c)];
    const auto after = std::lower_bound(ts.begin(), ts.end(), t);
    if (after == ts.end() || after == ts.begin()) return false;
    if (*after - t > kLeaveOneOutBracketMs || t - *(after - 1) > kLeaveOneOutBracketMs) return false;
  }
  return true;
}

// Per frame inside a track: the distance from the projected track to the nearest candidate;
// `triangulated` (when given) keeps only the frames where the fitting cameras bracket it.
std::vector<double> FrameErrors(const std::vector<Frame>& frames, const TrackFit& fit, const RigCamera& camera,
                                const LensModel& lens, double offset_ms, const std::vector<int>* triangulated) {
  std::vector<double> e;
  size_t k = 0;
  for (const Frame& f : frames) {
    const double t = f.t_ms + offset_ms;
    while (k < fit.tracks.size() && fit.tracks[k].t_last_ms < t) ++k;
    if (k >= fit.tracks.size()) break;
    const FittedTrack& tr = fit.tracks[k];
    if (t < tr.t_first_ms) continue;
    if (triangulated && !Triangulated(tr, *triangulated, t)) continue;
    Eigen::Vector2d uv;
    if (!ProjectWorld(camera, lens, tr.Position(t), &uv)) continue;
    double best = INFINITY;
    for (const auto& c : f.uv) best = std::min(best, (c - uv).norm());
    e.push_back(best);
  }
  return e;
}

}  // namespace

Result<LeaveOneOutResult> LeaveOneCameraOut(const CameraLog& log, const RigGeometry& rig, const TrackOptions& options,
                                            int left_out) {
  if (left_out < 0 || left_out >= static_cast<int>(rig.cameras.size()))
    return Error{"leave one camera out: no camera " + std::to_string(left_out) + " in the rig"};
  TrackOptions o = options;
  o.cameras.clear();
  for (int c = 0; c < static_cast<int>(rig.cameras.size()); ++c)
    if (c != left_out && (options.cameras.empty() || std::count(options.cameras.begin(), options.cameras.end(), c)))
      o.cameras.push_back(c);
  auto fit = FitTracks(log, rig, o);
  if (!fit) return fit.error();
  const RigCamera& camera = rig.cameras[static_cast<size_t>(left_out)];
  auto lens = LensModel::Create(camera.K, camera.D, "K", "D");
  if (!lens) return lens.error();
  const std::vector<Frame> frames = tracks_internal::FramesOf(log, left_out, 0.0);
  LeaveOneOutResult out;
  out.camera = left_out;
  out.tracks = static_cast<int>(fit->tracks.size());
  // The left-out camera's clock: a coarse scan, then a fine one, of the median error.
  auto median_at = [&](double off) { return Quantile(FrameErrors(frames, *fit, camera, *lens, off, &o.cameras), 0.5); };
  double best = camera.time_offset_ms, best_err = median_at(best);
  for (double d = -20.0; d <= 20.0; d += 0.5) {
    const double e = median_at(camera.time_offset_ms + d);
    if (e < best_err) {
      best_err = e;
      best = camera.time_offset_ms + d;
    }
  }
  const double coarse = best;
  for (double d = -0.5; d <= 0.5; d += 0.02) {
    const double e = median_at(coarse + d);
    if (e < best_err) {
      best_err = e;
      best = coarse + d;
    }
  }
  out.offset_ms = best;
  out.errors_px = FrameErrors(frames, *fit, camera, *lens, best, &o.cameras);
  out.detections = static_cast<long long>(out.errors_px.size());
  out.median_px = Quantile(out.errors_px, 0.5);
  out.p90_px = Quantile(out.errors_px, 0.9);
  out.span_errors_px = FrameErrors(frames, *fit, camera, *lens, best, nullptr);
  out.span_detections = static_cast<long long>(out.span_errors_px.size());
  out.span_median_px = Quantile(out.span_errors_px, 0.5);
  out.span_p90_px = Quantile(out.span_errors_px, 0.9);
  return out;
}

}  // namespace spinstrike

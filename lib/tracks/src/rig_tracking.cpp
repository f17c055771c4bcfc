// Several recordings of one rig (spinstrike_tracks): reading, the optional rig refinement,
// each log's fit, the samples on one clock and the tracks report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "spinstrike/io.hpp"
#include "internal.hpp"

namespace spinstrike {
namespace {

using tracks_internal::Quantile;
double Median(const std::vector<double>& v) { return Quantile(v, 0.5); }

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

}  // namespace

CameraLog ConcatenateLogs(const std::vector<const CameraLog*>& logs, double gap_ms, std::vector<double>* shifts) {
  CameraLog out;
  out.file = logs.size() == 1 ? logs.front()->file : std::to_string(logs.size()) + " logs";
  // The first log keeps its own clock (a single log's samples are on the log's clock).
  double next_start = 0;
  for (const CameraLog* log : logs)
    if (!log->detections.empty()) {
      next_start = log->detections.front().t_ms;
      break;
    }
  if (shifts) shifts->clear();
  for (const CameraLog* log : logs) {
    if (log->detections.empty()) {
      if (shifts) shifts->push_back(0);
      continue;
    }
    const double shift = next_start - log->detections.front().t_ms;
    if (shifts) shifts->push_back(shift);
    for (CameraDetection d : log->detections) {
      d.t_ms += shift;
      out.detections.push_back(d);
    }
    if (out.per_camera.size() < log->per_camera.size()) out.per_camera.resize(log->per_camera.size(), 0);
    for (size_t c = 0; c < log->per_camera.size(); ++c) out.per_camera[c] += log->per_camera[c];
    out.rows += log->rows;
    for (const auto& [k, n] : log->anomalies) out.anomalies[k] += n;
    next_start = out.detections.back().t_ms + gap_ms;
  }
  return out;
}

Violations RigTrackingOptions::Validate() const {
  Violations v = track.Validate();
  for (const std::string& e : log.Validate()) v.push_back(e);
  if (refine_logs < 1) v.push_back("refine_logs: expected >= 1");
  if (!(gap_ms > 0)) v.push_back("gap_ms: expected > 0");
  return v;
}

std::string RigTracking::FullReport() const {
  std::ostringstream s;
  long long rows = 0, kept = 0;
  for (const LogTracks& l : logs) {
    rows += l.rows;
    kept += l.detections;
  }
  s << "camera detections: " << logs.size() << " logs, " << rows << " rows, " << kept << " detections kept";
  for (const auto& [k, n] : anomalies) s << ", " << n << " " << k;
  s << "\n";
  if (!refine_files.empty()) {
    s << "rig refined on " << refine_files.size() << " logs (" << Fixed(refinement.seconds, 1) << " s):";
    for (int c : cameras)
      s << " " << rig.cameras[static_cast<size_t>(c)].name << " "
        << Fixed(refinement.pose_change_deg[static_cast<size_t>(c)], 2) << " deg / "
        << Fixed(refinement.pose_change_cm[static_cast<size_t>(c)], 2) << " cm"
        << (refinement.lens_change[static_cast<size_t>(c)] != std::array<double, 5>{}
                ? ", focal " + Fixed(100.0 * refinement.lens_change[static_cast<size_t>(c)][0], 2) + " %"
                : std::string())
        << ";";
    s << "\n";
  }
  s << "tracks: " << tracks << " throws fitted in " << Fixed(seconds, 1) << " s; per camera:";
  for (int c : cameras) {
    const size_t i = static_cast<size_t>(c);
    s << " " << rig.cameras[i].name << " offset " << Fixed(rig.cameras[i].time_offset_ms, 2) << " ms, median "
      << Fixed(median_residual_px[i], 2) << " px";
    if (!loo_median_px.empty() && std::isfinite(loo_median_px[i]))
      s << ", left out " << Fixed(loo_median_px[i], 2) << " px";
    s << ";";
  }
  s << "\n";
  return s.str();
}

Result<RigTracking> TrackCameraLogs(const std::vector<std::string>& paths, const RigGeometry& rig,
                                    const RigTrackingOptions& options, const std::function<void(int, int)>& progress) {
  const auto started = std::chrono::steady_clock::now();
  if (Violations v = options.Validate(); !v.empty()) return ViolationError("camera tracking options", v);
  if (Violations v = ValidateRig(rig); !v.empty()) return ViolationError("rig", v);
  if (paths.empty()) return Error{"camera detections: no log given"};
  RigTracking out;
  out.input_rig = rig;
  out.rig = rig;
  out.cameras = options.track.cameras;
  if (out.cameras.empty())
    for (size_t c = 0; c < rig.cameras.size(); ++c) out.cameras.push_back(static_cast<int>(c));
  std::vector<CameraLog> logs;
  for (const std::string& p : paths) {
    auto log = ReadCameraLog(p, rig, options.log);
    if (!log) return log.error();
    logs.push_back(std::move(*log));
  }
  const int total = static_cast<int>(logs.size()) + (options.refine_rig ? 1 : 0);
  int done = 0;
  if (options.refine_rig) {
    // Logs spread over the list, fitted jointly: the rig's poses and offsets are shared.
    const int n = std::min<int>(options.refine_logs, static_cast<int>(logs.size()));
    std::vector<const CameraLog*> chosen;
    for (int k = 0; k < n; ++k) {
      const size_t i = static_cast<size_t>((2 * k + 1) * static_cast<int>(logs.size()) / (2 * n));
      chosen.push_back(&logs[i]);
      out.refine_files.push_back(logs[i].file);
    }
    const CameraLog joint = ConcatenateLogs(chosen, options.gap_ms, nullptr);
    TrackOptions o = options.track;
    o.refine_extrinsics = true;
    o.estimate_offsets = true;
    auto fit = FitTracks(joint, rig, o);
    if (!fit) return fit.error();
    out.refinement = fit->summary;
    out.rig = fit->summary.rig;
    if (progress) progress(++done, total);
  }
  TrackOptions per_log = options.track;
  per_log.refine_extrinsics = false;
  per_log.estimate_offsets = options.estimate_offsets;
  std::vector<double> shifts;
  std::vector<const CameraLog*> all;
  for (const CameraLog& l : logs) all.push_back(&l);
  ConcatenateLogs(all, options.gap_ms, &shifts);
  std::vector<std::vector<double>> offsets(rig.cameras.size()), residuals(rig.cameras.size()),
      loo(rig.cameras.size()), loo_span(rig.cameras.size());
  for (size_t i = 0; i < logs.size(); ++i) {
    const CameraLog& log = logs[i];
    LogTracks lt;
    lt.file = log.file;
    lt.rows = log.rows;
    lt.detections = static_cast<long long>(log.detections.size());
    lt.anomalies = log.anomalies;
    lt.shift_ms = shifts[i];
    lt.start_ms = log.detections.front().t_ms + shifts[i];
    lt.end_ms = log.detections.back().t_ms + shifts[i];
    for (const auto& [k, n] : log.anomalies) out.anomalies[k] += n;
    auto fit = FitTracks(log, out.rig, per_log);
    if (!fit) return fit.error();
    lt.summary = fit->summary;
    lt.tracks = static_cast<int>(fit->tracks.size());
    out.tracks += lt.tracks;
    for (const TrackSample& s : SampleTracks(*fit)) out.samples.push_back({s.t_ms + shifts[i], s.p_cm});
    for (int c : out.cameras) {
      const size_t ci = static_cast<size_t>(c);
      if (lt.tracks > 0 && lt.summary.inliers[ci] > 0) offsets[ci].push_back(lt.summary.time_offset_ms[ci]);
    }
    for (const FittedTrack& t : fit->tracks)
      for (size_t c = 0; c < t.median_residual_px.size(); ++c)
        if (std::isfinite(t.median_residual_px[c])) residuals[c].push_back(t.median_residual_px[c]);
    if (options.leave_one_camera_out && out.cameras.size() >= 3) {
      for (int c : out.cameras) {
        auto l = LeaveOneCameraOut(log, out.rig, per_log, c);
        if (!l) return l.error();
        for (double e : l->errors_px) loo[static_cast<size_t>(c)].push_back(e);
        for (double e : l->span_errors_px) loo_span[static_cast<size_t>(c)].push_back(e);
        l->errors_px.clear();
        l->span_errors_px.clear();
        lt.leave_one_out.push_back(std::move(*l));
      }
    }
    out.logs.push_back(std::move(lt));
    if (progress) progress(++done, total);
  }
  // The rig as fitted: the median of the logs' offsets.
  out.median_residual_px.assign(rig.cameras.size(), NAN);
  out.loo_median_px.assign(rig.cameras.size(), NAN);
  out.loo_p90_px.assign(rig.cameras.size(), NAN);
  out.loo_detections.assign(rig.cameras.size(), 0);
  out.loo_span_median_px.assign(rig.cameras.size(), NAN);
  out.loo_span_detections.assign(rig.cameras.size(), 0);
  for (int c : out.cameras) {
    const size_t ci = static_cast<size_t>(c);
    if (options.estimate_offsets && !offsets[ci].empty()) out.rig.cameras[ci].time_offset_ms = Median(offsets[ci]);
    out.median_residual_px[ci] = Median(residuals[ci]);
    if (!loo[ci].empty()) {
      out.loo_median_px[ci] = Quantile(loo[ci], 0.5);
      out.loo_p90_px[ci] = Quantile(loo[ci], 0.9);
      out.loo_detections[ci] = static_cast<long long>(loo[ci].size());
      out.loo_span_median_px[ci] = Quantile(loo_span[ci], 0.5);
      out.loo_span_detections[ci] = static_cast<long long>(loo_span[ci].size());
    }
  }
  std::sort(out.samples.begin(), out.samples.end(),
            [](const TrackSample& a, const TrackSample& b) { return a.t_ms < b.t_ms; });
  out.samples.erase(std::unique(out.samples.begin(), out.samples.end(),
                                [](const TrackSample& a, const TrackSample& b) { return a.t_ms == b.t_ms; }),
                    out.samples.end());
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

Status WriteTracksReport(const std::string& dir, const RigTracking& t) {
  if (Status st = EnsureDirectory(dir); !st) return st;
  std::ostringstream s;
  s << "# Tracks from " << t.cameras.size() << " free-running cameras\n\n";
  s << "A continuous-time fit of the flight model (drag + Magnus, bounces as events) to every camera's\n"
       "pixels, with each camera's clock offset (docs/rig.md). Residuals are pixel distances between a\n"
       "detection and the fitted track projected through the camera; 'left out' fits the tracks without\n"
       "the camera and compares them with its own detections (its clock offset scanned) where the other\n"
       "cameras triangulate the ball (each has a detection at most 15 ms before and after the frame);\n"
       "'whole span' compares every frame between the track's first and last detection, including the\n"
       "stretches one camera alone sees, where the track is the model's extrapolation.\n\n";
  s << "## Input\n\n| log | rows | kept | anomalies | throws | fit s |\n|---|---|---|---|---|---|\n";
  for (const LogTracks& l : t.logs) {
    std::string an;
    for (const auto& [k, n] : l.anomalies) an += (an.empty() ? "" : ", ") + std::to_string(n) + " " + k;
    s << "| " << l.file << " | " << l.rows << " | " << l.detections << " | " << (an.empty() ? "none" : an) << " | "
      << l.tracks << " | " << Fixed(l.summary.seconds, 1) << " |\n";
  }
  s << "\n## The rig as fitted\n\n";
  if (!t.refine_files.empty()) {
    s << "Extrinsics and offsets refined jointly on " << t.refine_files.size() << " logs:";
    for (const std::string& f : t.refine_files) s << " " << f;
    s << " (" << Fixed(t.refinement.seconds, 1) << " s).\n\n";
  } else {
    s << "Extrinsics as given (no refinement asked).\n\n";
  }
  s << "| camera | offset in ms | offset fitted ms | pose change deg | centre moved cm | focal change % | "
       "principal point change px | k1, k2 change | residual median px | "
       "left out median px | left out p90 px | compared | whole span median px | compared |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int c : t.cameras) {
    const size_t i = static_cast<size_t>(c);
    const bool refined = !t.refine_files.empty();
    s << "| " << t.rig.cameras[i].name << " | " << Fixed(t.input_rig.cameras[i].time_offset_ms, 2) << " | "
      << Fixed(t.rig.cameras[i].time_offset_ms, 2) << " | "
      << (refined ? Fixed(t.refinement.pose_change_deg[i], 3) : "-") << " | "
      << (refined ? Fixed(t.refinement.pose_change_cm[i], 2) : "-") << " | "
      << (refined ? Fixed(100.0 * t.refinement.lens_change[i][0], 3) : "-") << " | "
      << (refined ? Fixed(t.refinement.lens_change[i][1], 2) + ", " + Fixed(t.refinement.lens_change[i][2], 2) : "-")
      << " | "
      << (refined ? Fixed(t.refinement.lens_change[i][3], 4) + ", " + Fixed(t.refinement.lens_change[i][4], 4) : "-")
      << " | " << Fixed(t.median_residual_px[i], 2)
      << " | " << Fixed(t.loo_median_px[i], 2) << " | " << Fixed(t.loo_p90_px[i], 2) << " | " << t.loo_detections[i]
      << " | " << Fixed(t.loo_span_median_px[i], 2) << " | " << t.loo_span_detections[i] << " |\n";
  }
  s << "\n## Per log\n\nshift: added to the log's times in the positions log (--positions-out).\n\n"
       "| log | shift ms | throws | segments | dropped | offsets ms | median residual px |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const LogTracks& l : t.logs) {
    std::string dropped, off, res;
    for (const auto& [k, n] : l.summary.dropped) dropped += (dropped.empty() ? "" : ", ") + std::to_string(n) + " " + k;
    for (int c : t.cameras) {
      off += (off.empty() ? "" : " / ") + Fixed(l.summary.time_offset_ms[static_cast<size_t>(c)], 2);
      res += (res.empty() ? "" : " / ") + Fixed(l.summary.median_residual_px[static_cast<size_t>(c)], 2);
    }
    s << "| " << l.file << " | " << Fixed(l.shift_ms, 3) << " | " << l.tracks << " | " << l.summary.segments << " | "
      << (dropped.empty() ? "none" : dropped) << " | " << off << " | " << res << " |\n";
  }
  return WriteFileAtomically(JoinPath(dir, "tracks.md"), s.str());
}

}  // namespace spinstrike

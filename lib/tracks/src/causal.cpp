// The runtime's causal triangulation over a whole camera log (spinstrike/tracks.hpp).
#include <algorithm>
#include <sstream>

#include "spinstrike/tracks.hpp"

namespace spinstrike {

std::string CausalTriangulation::BriefReport() const {
  std::ostringstream ss;
  ss << detections << " detections -> " << ok << " points (" << missed << " grid times without two agreeing cameras)";
  for (const auto& [kind, n] : ignored) ss << "; " << n << " " << kind;
  for (const auto& [kind, n] : anomalies)
    if (n > 0) ss << "; log: " << n << " " << kind;
  return ss.str();
}

Result<CausalTriangulation> TriangulateCausally(const CameraLog& log, const RigGeometry& rig,
                                                const RigTriangulationOptions& options,
                                                const std::vector<int>& cameras) {
  // The cameras used as a rig of their own; detections remapped into it.
  RigGeometry used;
  std::vector<int> index(rig.cameras.size(), -1);
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const bool wanted = cameras.empty() || std::find(cameras.begin(), cameras.end(), static_cast<int>(i)) != cameras.end();
    if (!wanted) continue;
    index[i] = static_cast<int>(used.cameras.size());
    used.cameras.push_back(rig.cameras[i]);
  }
  auto tri = RigTriangulator::Create(used, options);
  if (!tri) return Error{log.file + ": " + tri.error().message};
  CausalTriangulation out;
  auto take = [&] {
    for (int k = 0; k < tri->count(); ++k) {
      out.points.push_back(tri->points()[k]);
      ++(tri->points()[k].ok ? out.ok : out.missed);
    }
  };
  for (const CameraDetection& d : log.detections) {
    const int c = d.camera >= 0 && d.camera < static_cast<int>(index.size()) ? index[static_cast<size_t>(d.camera)] : -1;
    if (c < 0) continue;
    ++out.detections;
    const RigAddStatus s = tri->Add(c, d.t_ms, d.u, d.v);
    if (s != RigAddStatus::kStored) ++out.ignored[ToString(s)];
    take();
  }
  tri->Flush();
  take();
  return out;
}

Result<CausalTriangulation> TriangulateCameraLogsCausally(const std::vector<std::string>& paths,
                                                          const RigGeometry& rig, const std::vector<int>& cameras,
                                                          const RigTriangulationOptions& options,
                                                          const std::function<void(int, int)>& progress) {
  std::vector<CameraLog> logs;
  logs.reserve(paths.size());
  for (size_t i = 0; i < paths.size(); ++i) {
    auto log = ReadCameraLog(paths[i], rig);
    if (!log) return log.error();
    logs.push_back(std::move(*log));
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(paths.size()));
  }
  std::vector<const CameraLog*> ptrs;
  for (const CameraLog& l : logs) ptrs.push_back(&l);
  std::vector<double> shifts;
  const CameraLog all = logs.size() == 1 ? logs.front() : ConcatenateLogs(ptrs, 2000.0, &shifts);
  auto out = TriangulateCausally(all, rig, options, cameras);
  if (!out) return out.error();
  for (size_t i = 0; i < logs.size(); ++i) {
    for (const auto& [kind, n] : logs[i].anomalies) out->anomalies[kind] += n;
    CausalTriangulation::LogSpan span{logs[i].file};
    if (!logs[i].detections.empty()) {
      const double shift = logs.size() == 1 ? 0.0 : shifts[i];
      span.start_ms = logs[i].detections.front().t_ms + shift;
      span.end_ms = logs[i].detections.back().t_ms + shift;
    }
    out->logs.push_back(span);
  }
  return out;
}

}  // namespace spinstrike

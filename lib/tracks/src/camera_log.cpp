// The camera detections log (spinstrike_tracks): reading, anomalies counted by kind.
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include "spinstrike/io.hpp"
#include "spinstrike/tracks.hpp"

namespace spinstrike {

Violations CameraLogOptions::Validate() const {
  Violations v;
  if (!(outside_margin_px >= 0) || !std::isfinite(outside_margin_px)) v.push_back("outside_margin_px: expected >= 0");
  if (!(max_outside_fraction > 0 && max_outside_fraction <= 1)) v.push_back("max_outside_fraction: expected in (0, 1]");
  return v;
}

std::string CameraLog::BriefReport() const {
  std::ostringstream s;
  s << file << ": " << rows << " rows, " << detections.size() << " detections kept";
  for (const auto& [kind, n] : anomalies) s << "; " << n << " " << kind;
  return s.str();
}

Result<CameraLog> ReadCameraLog(const std::string& path, const RigGeometry& rig, const CameraLogOptions& options) {
  if (Violations v = options.Validate(); !v.empty()) return ViolationError("camera log options", v);
  auto reader = CsvReader::Open(path, {"camera", "t_ms", "u", "v"});
  if (!reader) return reader.error();
  CsvReader& r = *reader;
  const int c_cam = r.Column("camera"), c_t = r.Column("t_ms"), c_u = r.Column("u"), c_v = r.Column("v");
  const int c_r = r.Column("r");
  CameraLog log;
  log.file = path;
  log.per_camera.assign(rig.cameras.size(), 0);
  std::vector<long long> outside(rig.cameras.size(), 0), seen(rig.cameras.size(), 0);
  std::map<std::string, long long> unknown;
  std::set<std::tuple<int, double, double, double>> recent;  // duplicates within one timestamp
  double last_t = -INFINITY;
  while (true) {
    auto more = r.Next();
    if (!more) return more.error();
    if (!*more) break;
    ++log.rows;
    const std::string where = path + ":" + std::to_string(r.line());
    double f[4] = {0, 0, 0, NAN};
    const int cols[4] = {c_t, c_u, c_v, c_r};
    for (int k = 0; k < 4; ++k) {
      if (cols[k] < 0) continue;
      auto n = r.Number(cols[k]);
      if (!n) return n.error();
      f[k] = *n;
    }
    const std::string& name = r.Text(c_cam);
    const int cam = rig.Find(name);
    if (cam < 0) {
      ++unknown[name.empty() ? "(empty)" : name];
      ++log.anomalies["unknown_camera"];
      continue;
    }
    if (!std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2])) {
      ++log.anomalies["non_finite"];
      continue;
    }
    ++seen[static_cast<size_t>(cam)];
    const RigCamera& c = rig.cameras[static_cast<size_t>(cam)];
    // Pixel centres span [-0.5, size - 0.5]; a margin beyond that is a detector's rounding.
    const double du = std::max(-0.5 - f[1], f[1] - (c.image_width - 0.5));
    const double dv = std::max(-0.5 - f[2], f[2] - (c.image_height - 0.5));
    const double out = std::max(du, dv);
    if (out > 0) {
      ++outside[static_cast<size_t>(cam)];
      ++log.anomalies[out <= options.outside_margin_px ? "outside_image" : "far_outside_image"];
      continue;
    }
    if (f[0] != last_t) recent.clear();
    if (!recent.insert({cam, f[0], f[1], f[2]}).second) {
      ++log.anomalies["duplicate"];
      continue;
    }
    if (f[0] < last_t) ++log.anomalies["out_of_order"];
    last_t = std::max(last_t, f[0]);
    log.detections.push_back({cam, f[0], f[1], f[2], f[3]});
    ++log.per_camera[static_cast<size_t>(cam)];
  }
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    if (seen[c] >= 20 && static_cast<double>(outside[c]) > options.max_outside_fraction * static_cast<double>(seen[c]))
      return Error{path + ": camera '" + rig.cameras[c].name + "': " + std::to_string(outside[c]) + " of " +
                   std::to_string(seen[c]) + " detections outside its " + std::to_string(rig.cameras[c].image_width) +
                   "x" + std::to_string(rig.cameras[c].image_height) + " image (the wrong rig?)"};
  }
  if (log.detections.empty()) {
    std::string names;
    for (const auto& [n, count] : unknown) names += (names.empty() ? "" : ", ") + n;
    return Error{path + ": camera: no detection of a rig camera" +
                 (names.empty() ? std::string() : " (the log names " + names + ")")};
  }
  if (log.anomalies.count("out_of_order"))
    std::stable_sort(log.detections.begin(), log.detections.end(),
                     [](const CameraDetection& a, const CameraDetection& b) { return a.t_ms < b.t_ms; });
  return log;
}

}  // namespace spinstrike

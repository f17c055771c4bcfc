// A synthetic free-running rig with ground truth: flights integrated with the project's
// ball model (drag, Magnus, Nakashima bounces on the table), seen by N cameras placed like
// the lfg rig, each with its own frame rate, phase, clock offset, timing jitter and pixel
// noise, plus stray detections. The truth is what the tests compare the fit against.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "../common/lfg_like_rig.hpp"
#include "spinstrike/physics.hpp"
#include "spinstrike/tracks.hpp"

namespace spinstrike::test {

struct SyntheticCamera {
  double fps = 170, phase_ms = 0, offset_ms = 0, jitter_ms = 0.0;
};

struct SyntheticFlight {
  std::vector<double> t_ms;            // truth on the common clock, 0.1 ms steps
  std::vector<Eigen::Vector3d> p_cm;
  Eigen::Vector3d Position(double t) const {
    const double k = (t - t_ms.front()) / 0.1;
    const size_t i = static_cast<size_t>(std::clamp(k, 0.0, static_cast<double>(t_ms.size() - 2)));
    const double s = std::clamp(k - static_cast<double>(i), 0.0, 1.0);
    return (1 - s) * p_cm[i] + s * p_cm[i + 1];
  }
};

// Flights toward -Y from near the launcher, with topspin or backspin, bouncing on the
// table (on the launcher's half first when `serve`), until past the end line or below it.
inline SyntheticFlight Fly(double t0_ms, const Eigen::Vector3d& p0_cm, const Eigen::Vector3d& v0_cm_s,
                           const Eigen::Vector3d& w_rad_s, const BallModel& ball = {}) {
  SyntheticFlight f;
  BallState s;
  s.p_m = p0_cm * 0.01;
  s.v_mps = v0_cm_s * 0.01;
  s.w_radps = w_rad_s;
  SurfaceModel table;
  const double h = 1e-4;
  for (double t = 0; t < 2.0; t += h) {
    f.t_ms.push_back(t0_ms + t * 1e3);
    f.p_cm.push_back(s.p_m * 100.0);
    if (s.p_m.y() < -0.9 || s.p_m.z() < -0.1) break;
    BallState next = Rk4Step(ball, s, h);
    const bool over_table = next.p_m.y() > 0 && next.p_m.y() < 2.74 && std::abs(next.p_m.x()) < 0.7625;
    if (over_table && next.p_m.z() < ball.radius_m && next.v_mps.z() < 0) next = TableBounce(table, ball.radius_m, next).state;
    s = next;
  }
  return f;
}

struct SyntheticLog {
  CameraLog log;
  std::vector<SyntheticFlight> flights;
};

// Every camera's frames over [0, end of the last flight + 200 ms]: a detection (pixel noise
// sd `pixel_sd`) where the ball is in front of the camera and inside its image, its
// timestamp the true time minus the camera's offset plus jitter; `strays` stray detections
// per camera at random pixels and frames.
inline SyntheticLog MakeLog(const RigGeometry& rig, const std::vector<SyntheticCamera>& cams,
                            const std::vector<SyntheticFlight>& flights, double pixel_sd, int strays,
                            unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  SyntheticLog out;
  out.flights = flights;
  const double t_end = flights.back().t_ms.back() + 200.0;
  std::vector<CameraDetection> det;
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    auto lens = LensModel::Create(rig.cameras[c].K, rig.cameras[c].D, "K", "D");
    std::uniform_int_distribution<int> frame_pick(0, static_cast<int>(t_end * cams[c].fps / 1000.0));
    std::vector<int> stray_frames;
    for (int k = 0; k < strays; ++k) stray_frames.push_back(frame_pick(rng));
    for (int k = 0;; ++k) {
      const double t_true = cams[c].phase_ms + k * 1000.0 / cams[c].fps;
      if (t_true > t_end) break;
      const double stamp = t_true - cams[c].offset_ms + cams[c].jitter_ms * n01(rng);
      for (const SyntheticFlight& f : flights) {
        if (t_true < f.t_ms.front() || t_true > f.t_ms.back()) continue;
        Eigen::Vector2d uv;
        if (!ProjectWorld(rig.cameras[c], *lens, f.Position(t_true), &uv)) continue;
        uv += pixel_sd * Eigen::Vector2d(n01(rng), n01(rng));
        if (uv.x() < 0 || uv.y() < 0 || uv.x() > 1279 || uv.y() > 1023) continue;
        det.push_back({static_cast<int>(c), stamp, uv.x(), uv.y(), NAN});
      }
      if (std::count(stray_frames.begin(), stray_frames.end(), k))
        det.push_back({static_cast<int>(c), stamp, 1279.0 * (n01(rng) * 0.2 + 0.5), 1023.0 * (n01(rng) * 0.2 + 0.5), NAN});
    }
  }
  std::stable_sort(det.begin(), det.end(), [](const CameraDetection& a, const CameraDetection& b) { return a.t_ms < b.t_ms; });
  out.log.file = "synthetic";
  out.log.detections = det;
  out.log.rows = static_cast<long long>(det.size());
  out.log.per_camera.assign(rig.cameras.size(), 0);
  for (const CameraDetection& d : det) ++out.log.per_camera[static_cast<size_t>(d.camera)];
  return out;
}

// Four flights 2 s apart: topspin and backspin, one serve-like (first bounce on the
// launcher's half), sidespin on one.
inline std::vector<SyntheticFlight> FourFlights() {
  return {Fly(100, {10, 330, 25}, {-30, -520, 60}, {-180, 0, 0}),
          Fly(2100, {-15, 335, 30}, {40, -480, 90}, {220, 0, 40}),
          Fly(4100, {0, 330, 30}, {10, -600, -80}, {-120, 30, 0}),
          Fly(6100, {20, 328, 28}, {-45, -560, 40}, {150, 0, -60})};
}

}  // namespace spinstrike::test

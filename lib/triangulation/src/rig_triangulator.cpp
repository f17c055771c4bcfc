// Causal N-view triangulation of free-running cameras on a regular grid of the rig clock
// (spinstrike/triangulation.hpp: the method; docs/rig.md: the decisions).
#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "spinstrike/triangulation.hpp"

namespace spinstrike {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

Violations RigTriangulationOptions::Validate() const {
  Violations v;
  if (!(point_rate_hz > 0 && point_rate_hz <= 10000)) v.push_back("point_rate_hz: expected 0 < rate <= 10000");
  if (!(max_gap_ms > 0 && max_gap_ms <= 1000)) v.push_back("max_gap_ms: expected 0 < gap <= 1000");
  if (!(max_wait_ms >= 0 && max_wait_ms <= 1000)) v.push_back("max_wait_ms: expected 0 <= wait <= 1000");
  if (!(gate_px > 0 && std::isfinite(gate_px))) v.push_back("gate_px: expected > 0");
  return v;
}

const char* ToString(RigAddStatus status) noexcept {
  switch (status) {
    case RigAddStatus::kStored: return "stored";
    case RigAddStatus::kNotFinite: return "not_finite";
    case RigAddStatus::kUnknownCamera: return "unknown_camera";
    case RigAddStatus::kTimeBackwards: return "time_backwards";
    case RigAddStatus::kCandidateDropped: return "candidate_dropped";
  }
  return "unknown";
}

Result<RigTriangulator> RigTriangulator::Create(const RigGeometry& rig, const RigTriangulationOptions& options) {
  if (Violations v = ValidateRig(rig); !v.empty()) return Error{"rig: " + v.front()};
  if (Violations v = options.Validate(); !v.empty()) return Error{"rig triangulation: " + v.front()};
  if (rig.cameras.size() > static_cast<size_t>(kMaxCameras))
    return Error{"rig: cameras: " + std::to_string(rig.cameras.size()) + " cameras, at most " +
                 std::to_string(kMaxCameras) + " supported"};
  const double interval = 1000.0 / options.point_rate_hz;
  if ((options.max_gap_ms + options.max_wait_ms) / interval + 3 > kMaxPoints)
    return Error{"rig triangulation: point_rate_hz: a grid this fine completes more than " +
                 std::to_string(kMaxPoints) + " points per detection (max_gap_ms + max_wait_ms too long for it)"};
  RigTriangulator t;
  t.options_ = options;
  t.interval_ms_ = interval;
  t.n_cameras_ = static_cast<int>(rig.cameras.size());
  for (int i = 0; i < t.n_cameras_; ++i) {
    const RigCamera& rc = rig.cameras[static_cast<size_t>(i)];
    Camera& c = t.cams_[static_cast<size_t>(i)];
    auto lens = LensModel::Create(rc.K, rc.D, "K", "D");
    if (!lens) return Error{"rig: cameras[" + std::to_string(i) + "]: " + lens.error().message};
    c.lens = *lens;
    c.K_inv = rc.K.inverse();
    c.R = rc.cam_from_world.linear();
    c.t = rc.cam_from_world.translation();
    c.centre = -c.R.transpose() * c.t;
    c.focal_px = 0.5 * (rc.K(0, 0) + rc.K(1, 1));
    c.offset_ms = rc.time_offset_ms;
  }
  return t;
}

void RigTriangulator::Reset() noexcept {
  for (int i = 0; i < n_cameras_; ++i) {
    cams_[static_cast<size_t>(i)].frames = 0;
    cams_[static_cast<size_t>(i)].head = 0;
  }
  started_ = active_ = false;
  next_grid_ms_ = 0;
  last_seen_ms_ = 0;
  count_ = 0;
}

RigAddStatus RigTriangulator::Add(int camera, double t_ms, double u_px, double v_px) noexcept {
  count_ = 0;
  if (camera < 0 || camera >= n_cameras_) return RigAddStatus::kUnknownCamera;
  if (!std::isfinite(t_ms) || !std::isfinite(u_px) || !std::isfinite(v_px)) return RigAddStatus::kNotFinite;
  Camera& c = cams_[static_cast<size_t>(camera)];
  const bool same_frame = c.frames > 0 && c.Back(0).raw_t_ms == t_ms;
  if (c.frames > 0 && t_ms < c.Back(0).raw_t_ms) return RigAddStatus::kTimeBackwards;
  if (same_frame && c.Back(0).n >= kCandidates) return RigAddStatus::kCandidateDropped;
  const double now = t_ms + c.offset_ms;
  // A gap of every camera: what is left of the stretch before it is decided; the grid goes
  // on (its phase kept) from the first grid time at or after this detection.
  if (active_ && now - last_seen_ms_ > options_.max_gap_ms) {
    Advance(last_seen_ms_, true);
    ResumeGrid(now);
  }
  const Vector2d ideal = c.lens.Undistort({u_px, v_px});
  const Vector2d xy = (c.K_inv * Vector3d(ideal.x(), ideal.y(), 1.0)).hnormalized();
  if (same_frame) {
    Frame& f = c.ring[static_cast<size_t>(c.head)];
    f.xy[static_cast<size_t>(f.n++)] = xy;
  } else {
    c.head = (c.head + 1) % kFrames;
    if (c.frames < kFrames) ++c.frames;
    Frame& f = c.ring[static_cast<size_t>(c.head)];
    f.t_ms = now;
    f.raw_t_ms = t_ms;
    f.n = 1;
    f.xy[0] = xy;
  }
  if (!started_) {
    started_ = active_ = true;
    next_grid_ms_ = now;  // the grid starts at the first detection
    last_seen_ms_ = now;
  } else if (!active_) {  // after Flush
    ResumeGrid(now);
  }
  last_seen_ms_ = std::max(last_seen_ms_, now);
  Advance(now, false);
  return RigAddStatus::kStored;
}

void RigTriangulator::ResumeGrid(double now_ms) noexcept {
  active_ = true;
  if (next_grid_ms_ < now_ms) next_grid_ms_ += std::ceil((now_ms - next_grid_ms_) / interval_ms_) * interval_ms_;
}

void RigTriangulator::Flush() noexcept {
  count_ = 0;
  Advance(last_seen_ms_, true);
}

void RigTriangulator::Advance(double now_ms, bool flush) noexcept {
  while (active_ && count_ < kMaxPoints) {
    const double T = next_grid_ms_;
    if (flush && T > last_seen_ms_) {
      active_ = false;
      return;
    }
    // No camera can bracket T any more (each one's latest frame is over max_gap_ms before
    // it): the ball is gone for now; a detection within max_gap_ms of the last one resumes
    // the grid, a later one restarts it (Add).
    bool stale = true;
    for (int i = 0; i < n_cameras_ && stale; ++i) {
      const Camera& c = cams_[static_cast<size_t>(i)];
      stale = c.frames == 0 || c.Back(0).t_ms < T - options_.max_gap_ms;
    }
    if (stale && !flush) return;
    bool due = flush || now_ms >= T + options_.max_wait_ms;
    if (!due) {
      // Every camera that could still bracket T has a frame at or after it.
      due = true;
      for (int i = 0; i < n_cameras_ && due; ++i) {
        const Camera& c = cams_[static_cast<size_t>(i)];
        if (c.frames == 0) continue;
        const double latest = c.Back(0).t_ms;
        due = latest >= T || latest < T - options_.max_gap_ms;
      }
    }
    if (!due) return;
    const RigPoint p = Solve(T);
    if (p.cameras >= 0) out_[static_cast<size_t>(count_++)] = p;  // cameras < 0: no camera saw T
    next_grid_ms_ += interval_ms_;
  }
}

int RigTriangulator::Around(const Camera& c, double t_ms,
                            std::array<Vector2d, kCandidates * kCandidates>* xy) const noexcept {
  for (int k = 0; k < c.frames; ++k) {
    const Frame& a = c.Back(k);
    if (a.t_ms > t_ms) continue;
    if (a.t_ms == t_ms) {
      for (int i = 0; i < a.n; ++i) (*xy)[static_cast<size_t>(i)] = a.xy[static_cast<size_t>(i)];
      return a.n;
    }
    if (k == 0) return 0;  // no frame after t_ms yet
    const Frame& b = c.Back(k - 1);
    if (b.t_ms - a.t_ms > options_.max_gap_ms) return 0;
    const double s = (t_ms - a.t_ms) / (b.t_ms - a.t_ms);
    int n = 0;
    for (int i = 0; i < a.n; ++i)
      for (int j = 0; j < b.n; ++j)
        (*xy)[static_cast<size_t>(n++)] = (1 - s) * a.xy[static_cast<size_t>(i)] + s * b.xy[static_cast<size_t>(j)];
    return n;
  }
  return 0;
}

RigPoint RigTriangulator::Solve(double t_ms) const noexcept {
  RigPoint out;
  out.t_ms = t_ms;
  std::array<std::array<Vector2d, kCandidates * kCandidates>, kMaxCameras> cand;
  std::array<int, kMaxCameras> n{};
  bool seen = false;
  for (int i = 0; i < n_cameras_; ++i) {
    n[static_cast<size_t>(i)] = Around(cams_[static_cast<size_t>(i)], t_ms, &cand[static_cast<size_t>(i)]);
    seen = seen || n[static_cast<size_t>(i)] > 0;
  }
  if (!seen) {
    out.cameras = -1;
    return out;
  }
  auto residual = [&](int c, const Vector2d& obs, const Vector3d& X) {
    const Camera& cam = cams_[static_cast<size_t>(c)];
    const Vector3d p = cam.R * X + cam.t;
    if (!(p.z() > 0)) return kInf;
    return cam.focal_px * (p.head<2>() / p.z() - obs).norm();
  };
  // The N-view point of the chosen candidates (chosen[c] < 0: camera unused): least squared
  // ray distances weighted by (focal / depth)^2, the depths from `X` (when finite) or 1.
  auto solve = [&](const std::array<int, kMaxCameras>& chosen, Vector3d X) {
    for (int pass = 0; pass < 2; ++pass) {
      Matrix3d A = Matrix3d::Zero();
      Vector3d b = Vector3d::Zero();
      for (int c = 0; c < n_cameras_; ++c) {
        const int k = chosen[static_cast<size_t>(c)];
        if (k < 0) continue;
        const Camera& cam = cams_[static_cast<size_t>(c)];
        const Vector2d& xy = cand[static_cast<size_t>(c)][static_cast<size_t>(k)];
        const Vector3d d = (cam.R.transpose() * Vector3d(xy.x(), xy.y(), 1.0)).normalized();
        const double depth = X.allFinite() ? std::max((X - cam.centre).dot(d), 1e-6) : 1.0;
        const double w = (cam.focal_px / depth) * (cam.focal_px / depth);
        const Matrix3d P = Matrix3d::Identity() - d * d.transpose();
        A += w * P;
        b += w * P * cam.centre;
      }
      X = A.ldlt().solve(b);
    }
    return X;
  };
  int best_cams = 0;
  double best_sse = kInf;
  Vector3d best_X = Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const double gate = options_.gate_px;
  const Vector3d unknown = Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (int a = 0; a < n_cameras_; ++a) {
    for (int b = a + 1; b < n_cameras_; ++b) {
      for (int i = 0; i < n[static_cast<size_t>(a)]; ++i) {
        for (int j = 0; j < n[static_cast<size_t>(b)]; ++j) {
          std::array<int, kMaxCameras> chosen;
          chosen.fill(-1);
          chosen[static_cast<size_t>(a)] = i;
          chosen[static_cast<size_t>(b)] = j;
          Vector3d X = solve(chosen, unknown);
          if (!X.allFinite() || residual(a, cand[static_cast<size_t>(a)][static_cast<size_t>(i)], X) > gate ||
              residual(b, cand[static_cast<size_t>(b)][static_cast<size_t>(j)], X) > gate)
            continue;
          // Every other camera: its candidate nearest the point, within the gate.
          int cams = 2;
          for (int c = 0; c < n_cameras_; ++c) {
            if (c == a || c == b) continue;
            double near = gate;
            for (int k = 0; k < n[static_cast<size_t>(c)]; ++k) {
              const double r = residual(c, cand[static_cast<size_t>(c)][static_cast<size_t>(k)], X);
              if (r <= near) {
                near = r;
                chosen[static_cast<size_t>(c)] = k;
              }
            }
            if (chosen[static_cast<size_t>(c)] >= 0) ++cams;
          }
          if (cams > 2) X = solve(chosen, X);
          if (cams < best_cams) continue;
          double sse = 0;
          for (int c = 0; c < n_cameras_; ++c) {
            const int k = chosen[static_cast<size_t>(c)];
            if (k < 0) continue;
            const double r = residual(c, cand[static_cast<size_t>(c)][static_cast<size_t>(k)], X);
            sse += r * r;
          }
          if (!std::isfinite(sse)) continue;
          if (cams > best_cams || sse < best_sse) {
            best_cams = cams;
            best_sse = sse;
            best_X = X;
          }
        }
      }
    }
  }
  out.cameras = best_cams;
  if (best_cams >= 2) {
    out.ok = true;
    out.world_cm = best_X;
    out.rms_px = std::sqrt(best_sse / best_cams);
  }
  return out;
}

}  // namespace spinstrike

// Seed points and throw segments (spinstrike_tracks): what starts the continuous-time fit.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "internal.hpp"

namespace spinstrike::tracks_internal {
namespace {

// Least-squares quadratic p(t) = a + b s + c s^2, s = (t - t0) in s, per axis; false when
// fewer than 4 points. Points farther than reject_cm from a first fit are left out of a second.
bool FitQuadratic(const std::vector<SeedPoint>& pts, size_t begin, size_t end, double t0_ms, double reject_cm,
                  Eigen::Vector3d* p0, Eigen::Vector3d* v0) {
  if (end <= begin + 3) return false;
  std::vector<char> use(end - begin, 1);
  Eigen::Matrix3d coef;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::MatrixXd A(static_cast<Eigen::Index>(end - begin), 3);
    Eigen::MatrixXd B(static_cast<Eigen::Index>(end - begin), 3);
    Eigen::Index n = 0;
    for (size_t i = begin; i < end; ++i) {
      if (!use[i - begin]) continue;
      const double s = (pts[i].t_ms - t0_ms) * 1e-3;
      A.row(n) << 1, s, s * s;
      B.row(n) = pts[i].p_cm.transpose();
      ++n;
    }
    if (n < 4) return false;
    coef = A.topRows(n).colPivHouseholderQr().solve(B.topRows(n));
    for (size_t i = begin; i < end; ++i) {
      const double s = (pts[i].t_ms - t0_ms) * 1e-3;
      const Eigen::Vector3d fit = coef.row(0).transpose() + s * coef.row(1).transpose() + s * s * coef.row(2).transpose();
      use[i - begin] = (fit - pts[i].p_cm).norm() <= reject_cm;
    }
  }
  *p0 = coef.row(0).transpose();
  *v0 = coef.row(1).transpose();
  return p0->allFinite() && v0->allFinite();
}

// Median z of the points within +-half_ms of t.
double MedianZ(const std::vector<SeedPoint>& pts, double t, double half_ms) {
  std::vector<double> z;
  auto lo = std::lower_bound(pts.begin(), pts.end(), t - half_ms,
                             [](const SeedPoint& p, double x) { return p.t_ms < x; });
  for (auto it = lo; it != pts.end() && it->t_ms <= t + half_ms; ++it) z.push_back(it->p_cm.z());
  if (z.empty()) return NAN;
  std::nth_element(z.begin(), z.begin() + static_cast<long>(z.size() / 2), z.end());
  return z[z.size() / 2];
}

}  // namespace

std::vector<Frame> FramesOf(const CameraLog& log, int camera, double offset_ms) {
  std::vector<Frame> frames;
  for (const CameraDetection& d : log.detections) {
    if (d.camera != camera) continue;
    const double t = d.t_ms + offset_ms;
    if (frames.empty() || frames.back().t_ms != t) frames.push_back({t, {}});
    frames.back().uv.emplace_back(d.u, d.v);
  }
  return frames;
}

std::vector<SeedPoint> SeedPoints(const CameraLog& log, const RigGeometry& rig, const std::vector<int>& cameras,
                                  const TrackOptions& options) {
  std::vector<SeedPoint> out;
  TriangulationOptions tri;
  tri.epipolar_threshold_px = options.seed_epipolar_px;
  for (size_t ia = 0; ia < cameras.size(); ++ia) {
    for (size_t ib = ia + 1; ib < cameras.size(); ++ib) {
      const int a = cameras[ia], b = cameras[ib];
      auto triangulator = StereoTriangulator::Create(PairGeometry(rig, a, b), tri);
      if (!triangulator) continue;
      const std::vector<Frame> fa = FramesOf(log, a, rig.cameras[static_cast<size_t>(a)].time_offset_ms);
      const std::vector<Frame> fb = FramesOf(log, b, rig.cameras[static_cast<size_t>(b)].time_offset_ms);
      size_t j = 0;
      for (const Frame& f : fa) {
        while (j + 1 < fb.size() && fb[j + 1].t_ms <= f.t_ms) ++j;
        if (fb.empty()) break;
        // b's frames around f: j (at or before) and j + 1 (after), when close enough.
        const Frame* before = fb[j].t_ms <= f.t_ms && f.t_ms - fb[j].t_ms <= options.seed_max_gap_ms ? &fb[j] : nullptr;
        const Frame* after = j + 1 < fb.size() && fb[j + 1].t_ms - f.t_ms <= options.seed_max_gap_ms ? &fb[j + 1]
                             : fb[j].t_ms > f.t_ms && fb[j].t_ms - f.t_ms <= options.seed_max_gap_ms ? &fb[j]
                                                                                                   : nullptr;
        if (!before && !after) continue;
        std::vector<Eigen::Vector2d> candidates;
        if (before && after && before != after) {
          const double s = (f.t_ms - before->t_ms) / (after->t_ms - before->t_ms);
          for (const auto& p0 : before->uv)
            for (const auto& p1 : after->uv)
              if ((p1 - p0).norm() < 60.0) candidates.push_back(p0 + s * (p1 - p0));
        }
        if (candidates.empty()) {
          const Frame* nearest = !before ? after : !after ? before
                                 : (f.t_ms - before->t_ms <= after->t_ms - f.t_ms) ? before : after;
          if (std::abs(nearest->t_ms - f.t_ms) <= 0.5 * options.seed_max_gap_ms) candidates = nearest->uv;
        }
        for (const auto& ua : f.uv) {
          double best = INFINITY;
          Eigen::Vector3d best_p;
          for (const auto& ub : candidates) {
            const StereoPoint sp = triangulator->Triangulate(ua.x(), ua.y(), ub.x(), ub.y());
            if (sp.ok() && std::abs(sp.epipolar_px) < best) {
              best = std::abs(sp.epipolar_px);
              best_p = sp.world_cm;
            }
          }
          if (std::isfinite(best)) out.push_back({f.t_ms, best_p});
        }
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const SeedPoint& x, const SeedPoint& y) { return x.t_ms < y.t_ms; });
  return out;
}

std::vector<SeedThrow> SegmentThrows(const std::vector<SeedPoint>& all, const TrackOptions& o, int* segments,
                                     std::map<std::string, int>* dropped) {
  // Points that agree with their neighbours in time (a false pair lands anywhere).
  std::vector<SeedPoint> pts;
  for (size_t i = 0; i < all.size(); ++i) {
    int near = 0;
    for (size_t k = i; k-- > 0 && all[i].t_ms - all[k].t_ms <= 12.0;)
      near += (all[k].p_cm - all[i].p_cm).norm() < 12.0;
    for (size_t k = i + 1; k < all.size() && all[k].t_ms - all[i].t_ms <= 12.0; ++k)
      near += (all[k].p_cm - all[i].p_cm).norm() < 12.0;
    if (near >= 2) pts.push_back(all[i]);
  }
  // Segments: split at time gaps and where the ball is back near the launcher.
  std::vector<std::pair<size_t, size_t>> spans;
  size_t start = 0;
  for (size_t i = 1; i <= pts.size(); ++i) {
    const bool split = i == pts.size() || pts[i].t_ms - pts[i - 1].t_ms > o.max_gap_ms ||
                       pts[i].p_cm.y() - pts[i - 1].p_cm.y() > 40.0;
    if (split) {
      if (i > start) spans.emplace_back(start, i);
      start = i;
    }
  }
  std::vector<SeedThrow> throws;
  for (auto [b, e] : spans) {
    ++*segments;
    std::vector<SeedPoint> seg(pts.begin() + static_cast<long>(b), pts.begin() + static_cast<long>(e));
    // Up to where the ball leaves the table's space (a few points beyond are the
    // neighbours' noise; three in a row end it).
    for (size_t i = 0, run = 0; i < seg.size(); ++i) {
      run = seg[i].p_cm.y() < o.end_y_cm || seg[i].p_cm.z() < o.min_z_cm ? run + 1 : 0;
      if (run == 3) {
        seg.resize(i - 2);
        break;
      }
    }
    if (seg.empty()) {
      ++(*dropped)["too_short"];
      continue;
    }
    const double duration = seg.back().t_ms - seg.front().t_ms;
    const double travel = seg.front().p_cm.y() - seg.back().p_cm.y();
    if (seg.size() < 12 || duration < o.min_duration_ms) {
      ++(*dropped)["too_short"];
      continue;
    }
    if (travel < o.min_travel_cm) {
      ++(*dropped)["not_a_flight"];
      continue;
    }
    SeedThrow t;
    t.t_first_ms = seg.front().t_ms;
    t.t_last_ms = seg.back().t_ms;
    // Bounces: local minima of the median height near the table, rising on both sides.
    const double radius_cm = o.ball.radius_m * 100.0;
    double last_bounce = -INFINITY;
    for (double tc = t.t_first_ms + 20.0; tc <= t.t_last_ms - 20.0; tc += 1.0) {
      const double z = MedianZ(seg, tc, 6.0);
      if (!(z < radius_cm + 8.0) || tc - last_bounce < 60.0) continue;
      bool minimum = true;
      for (double dt = -30.0; dt <= 30.0 && minimum; dt += 3.0) {
        const double zz = MedianZ(seg, tc + dt, 6.0);
        if (dt != 0 && std::isfinite(zz) && zz < z) minimum = false;
      }
      const double z_before = MedianZ(seg, tc - 40.0, 8.0), z_after = MedianZ(seg, tc + 40.0, 8.0);
      if (minimum && z_before > z + 2.0 && z_after > z + 2.0) {
        t.bounce_t_ms.push_back(tc);
        last_bounce = tc;
      }
    }
    // Starting values per arc: a robust quadratic over the arc's first 120 ms. A bounce whose
    // next arc has too few points for one (a bounce at the end of the data, a false one) is
    // dropped and the arcs around it merged.
    bool ok = false;
    while (!ok) {
      ok = true;
      t.arc_p_cm.clear();
      t.arc_v_cm_s.clear();
      for (size_t a = 0; a <= t.bounce_t_ms.size() && ok; ++a) {
        const double t0 = a == 0 ? t.t_first_ms : t.bounce_t_ms[a - 1];
        const double t1 = a < t.bounce_t_ms.size() ? t.bounce_t_ms[a] : t.t_last_ms;
        const double lo = a == 0 ? t0 : t0 + 4.0, hi = std::min(t1 - 4.0, lo + 120.0);
        size_t i0 = 0, i1 = 0;
        while (i0 < seg.size() && seg[i0].t_ms < lo) ++i0;
        i1 = i0;
        while (i1 < seg.size() && seg[i1].t_ms <= hi) ++i1;
        Eigen::Vector3d p, v;
        if (!FitQuadratic(seg, i0, i1, t0, 5.0, &p, &v)) {
          ok = false;
          if (a == 0) break;
          t.bounce_t_ms.erase(t.bounce_t_ms.begin() + static_cast<long>(a) - 1);
          break;
        }
        if (a > 0) p.z() = radius_cm;
        t.arc_p_cm.push_back(p);
        t.arc_v_cm_s.push_back(v);
      }
      if (!ok && t.arc_p_cm.empty()) break;  // the first arc itself has no start
    }
    if (!ok) {
      ++(*dropped)["no_start_state"];
      continue;
    }
    t.points = std::move(seg);
    throws.push_back(std::move(t));
  }
  return throws;
}

}  // namespace spinstrike::tracks_internal

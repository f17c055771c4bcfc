// The continuous-time fit of the flight model to every camera's pixels (spinstrike_tracks).
//
// Per throw the parameters are the state at t_ref (position, velocity), the ball's own k_D,
// a spin per arc (the Magnus term k_M w x v) and per bounce its time and the velocity just
// after it (the position carries over: the bounce is an event, not a model). Shared by the
// throws of a log: each camera's clock offset (the first used camera fixed: a common shift
// is the trajectories' own) and, with refine_extrinsics, a change of each camera's pose
// with a prior that keeps the input's world frame (and, with refine_intrinsics, of its
// focal length, principal point, k1 and k2, with priors around the input calibration). One cost block per throw integrates the
// flight (RK4 on a uniform grid per arc) and interpolates it at every observation's time
// (cubic Hermite), so the clock offsets enter as differentiable times. The robust loss is
// iteratively reweighted Cauchy (the whole throw is one block), its scale annealed from
// the seeds' error down to robust_scale_px.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "internal.hpp"

namespace spinstrike {

Violations TrackOptions::Validate() const {
  Violations v;
  auto positive = [&](double x, const char* what) {
    if (!(x > 0) || !std::isfinite(x)) v.push_back(std::string(what) + ": expected > 0");
  };
  positive(k_drag_prior_sd, "k_drag_prior_sd");
  positive(pixel_sd_px, "pixel_sd_px");
  positive(robust_scale_px, "robust_scale_px");
  positive(outlier_px, "outlier_px");
  positive(contact_sd_cm, "contact_sd_cm");
  positive(refine_contact_sd_cm, "refine_contact_sd_cm");
  positive(seed_max_gap_ms, "seed_max_gap_ms");
  positive(seed_epipolar_px, "seed_epipolar_px");
  positive(max_gap_ms, "max_gap_ms");
  positive(min_duration_ms, "min_duration_ms");
  positive(step_ms, "step_ms");
  if (!(extend_ms >= 0) || !std::isfinite(extend_ms)) v.push_back("extend_ms: expected >= 0");
  positive(pose_prior_deg, "pose_prior_deg");
  positive(pose_prior_cm, "pose_prior_cm");
  positive(lens_prior_focal, "lens_prior_focal");
  positive(lens_prior_px, "lens_prior_px");
  positive(lens_prior_k, "lens_prior_k");
  if (!(min_travel_cm >= 0)) v.push_back("min_travel_cm: expected >= 0");
  if (irls_rounds < 1) v.push_back("irls_rounds: expected >= 1");
  return v;
}

std::string TrackSummary::BriefReport() const {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  int dropped_n = 0;
  for (const auto& [k, n] : dropped) dropped_n += n;
  s << segments - dropped_n << " of " << segments << " segments fitted (" << seed_points << " seed points)";
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    if (inliers[c] + outliers[c] == 0) continue;
    s << "; " << rig.cameras[c].name << ": offset " << time_offset_ms[c] << " ms, median " << median_residual_px[c]
      << " px, " << outliers[c] << "/" << inliers[c] + outliers[c] << " outliers";
  }
  s << "; " << ceres_iterations << " iterations, " << seconds << " s";
  return s.str();
}

Eigen::Vector3d FittedTrack::Position(double t_ms) const {
  if (arcs.empty() || !Covers(t_ms)) return Eigen::Vector3d::Constant(NAN);
  size_t a = 0;
  while (a + 1 < arcs.size() && t_ms >= arcs[a].back().t_ms) ++a;
  const std::vector<Node>& n = arcs[a];
  auto it = std::upper_bound(n.begin(), n.end(), t_ms, [](double t, const Node& x) { return t < x.t_ms; });
  size_t k = it == n.begin() ? 0 : static_cast<size_t>(it - n.begin()) - 1;
  if (k + 1 >= n.size()) k = n.size() - 2;
  const double h = (n[k + 1].t_ms - n[k].t_ms) * 1e-3, s = (t_ms - n[k].t_ms) * 1e-3 / h;
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  return h00 * n[k].p_cm + h10 * h * n[k].v_cm_s + h01 * n[k + 1].p_cm + h11 * h * n[k + 1].v_cm_s;
}

namespace {

using tracks_internal::SeedThrow;

inline double Val(double x) { return x; }
inline bool Finite(double x) { return std::isfinite(x); }
template <typename J>
bool Finite(const J& j) {
  return ceres::isfinite(j);
}
// A step that makes the flight non-finite (a bounce pushed past its neighbour, a ball at
// rest) is refused: the evaluation fails and the solver shortens its step.
template <typename T>
bool AllFinite(const T* r, int n) {
  for (int i = 0; i < n; ++i)
    if (!Finite(r[i])) return false;
  return true;
}
template <typename J>
double Val(const J& j) {
  return j.a;
}

struct Observation {
  int camera;    // rig index
  int slot;      // the camera's block index in the throw's cost
  double t_s;    // camera timestamp + input offset - t_ref
  double u, v;
  double sqrt_w = 1.0;
  bool core = true;  // inside the seeds' span; else an extension, used only while it fits
};

// One throw's parameters (what the Ceres blocks point at).
struct ThrowParams {
  double state[6];  // p m, v m/s at t_ref
  double k_drag[1];
  std::vector<std::array<double, 3>> spin;    // rad/s, per arc
  std::vector<std::array<double, 4>> bounce;  // t_b (s after t_ref), v after (m/s)
};

struct CameraBlocks {
  double offset_ms[1] = {0};  // change of the camera's offset
  double pose[6] = {0, 0, 0, 0, 0, 0};  // turn about the centre (angle-axis), centre move (cm, world)
  double lens[5] = {0, 0, 0, 0, 0};  // focal change (relative), principal point change (px), k1, k2 change
};

class ThrowCost {
 public:
  ThrowCost(std::vector<Observation>* obs, int arcs, double t_end_s, const std::vector<int>* slot_camera,
            const std::vector<LensModel>* lenses, const RigGeometry* rig, const TrackOptions* o)
      : obs_(obs), arcs_(arcs), t_end_s_(t_end_s), slot_camera_(slot_camera), lenses_(lenses), rig_(rig), o_(o) {}

  int NumResiduals() const { return 2 * static_cast<int>(obs_->size()) + (arcs_ - 1) + 1 + 3 * arcs_; }
  int Blocks() const { return 2 + arcs_ + (arcs_ - 1) + 2 * static_cast<int>(slot_camera_->size()); }

  template <typename T>
  bool operator()(T const* const* x, T* residuals) const {
    return Evaluate(x, residuals, false);
  }

  // weighted = false: the plain pixel errors (residuals before weights and sigma).
  template <typename T>
  bool Evaluate(T const* const* x, T* r, bool raw) const {
    struct Node {
      T t, p[3], v[3];
    };
    const int B = arcs_ - 1, S = static_cast<int>(slot_camera_->size());
    const T* state = x[0];
    const T kd = x[1][0];
    const double km = o_->ball.k_magnus_per_rad, g = o_->ball.gravity_mps2;
    auto accel = [&](const T v[3], const T* w, T a[3]) {
      const T speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      a[0] = -kd * speed * v[0] + km * (w[1] * v[2] - w[2] * v[1]);
      a[1] = -kd * speed * v[1] + km * (w[2] * v[0] - w[0] * v[2]);
      a[2] = -kd * speed * v[2] + km * (w[0] * v[1] - w[1] * v[0]) - g;
    };
    std::vector<std::vector<Node>> arcs(static_cast<size_t>(arcs_));
    T p[3] = {state[0], state[1], state[2]}, v[3] = {state[3], state[4], state[5]};
    T t0 = T(0.0);
    for (int a = 0; a < arcs_; ++a) {
      const T t1 = a < B ? x[2 + arcs_ + a][0] : T(t_end_s_);
      if (a > 0)
        for (int k = 0; k < 3; ++k) v[k] = x[2 + arcs_ + a - 1][1 + k];
      const double span = Val(t1) - Val(t0);
      if (!(span > 0)) return false;
      const int n = std::max(1, static_cast<int>(std::ceil(span / (o_->step_ms * 1e-3))));
      const T h = (t1 - t0) / double(n);
      const T* w = x[2 + a];
      std::vector<Node>& nodes = arcs[static_cast<size_t>(a)];
      nodes.reserve(static_cast<size_t>(n) + 1);
      for (int i = 0; i <= n; ++i) {
        Node nd;
        nd.t = t0 + h * double(i);
        for (int k = 0; k < 3; ++k) {
          nd.p[k] = p[k];
          nd.v[k] = v[k];
        }
        nodes.push_back(nd);
        if (i == n) break;
        T k1v[3], k2v[3], k3v[3], k4v[3], tmp[3];
        accel(v, w, k1v);
        for (int k = 0; k < 3; ++k) tmp[k] = v[k] + 0.5 * h * k1v[k];
        accel(tmp, w, k2v);
        T k2p[3] = {tmp[0], tmp[1], tmp[2]};
        for (int k = 0; k < 3; ++k) tmp[k] = v[k] + 0.5 * h * k2v[k];
        accel(tmp, w, k3v);
        T k3p[3] = {tmp[0], tmp[1], tmp[2]};
        for (int k = 0; k < 3; ++k) tmp[k] = v[k] + h * k3v[k];
        accel(tmp, w, k4v);
        for (int k = 0; k < 3; ++k) {
          p[k] = p[k] + h / 6.0 * (v[k] + 2.0 * k2p[k] + 2.0 * k3p[k] + tmp[k]);
          v[k] = v[k] + h / 6.0 * (k1v[k] + 2.0 * k2v[k] + 2.0 * k3v[k] + k4v[k]);
        }
      }
      t0 = t1;
    }
    int out = 0;
    for (const Observation& ob : *obs_) {
      const T tau = T(ob.t_s) + x[2 + arcs_ + B + ob.slot][0] * 1e-3;
      size_t a = 0;
      while (a + 1 < arcs.size() && Val(tau) >= Val(arcs[a].back().t)) ++a;
      const std::vector<Node>& n = arcs[a];
      const double h0 = Val(n[1].t) - Val(n[0].t);
      long k = static_cast<long>(std::floor((Val(tau) - Val(n[0].t)) / h0));
      k = std::clamp(k, 0L, static_cast<long>(n.size()) - 2);
      const Node& A = n[static_cast<size_t>(k)];
      const Node& Bn = n[static_cast<size_t>(k) + 1];
      const T h = Bn.t - A.t, s = (tau - A.t) / h;
      const T s2 = s * s, s3 = s2 * s;
      const T h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s, h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
      T pw[3];
      for (int c = 0; c < 3; ++c)
        pw[c] = 100.0 * (h00 * A.p[c] + h10 * h * A.v[c] + h01 * Bn.p[c] + h11 * h * Bn.v[c]);
      // The camera turned by dpose[0..2] about its centre and moved by dpose[3..5] (world
      // frame, cm): x_cam = R (Rot(d) (p - c - dc)).
      const RigCamera& cam = rig_->cameras[static_cast<size_t>(ob.camera)];
      const Eigen::Matrix3d& R = cam.cam_from_world.linear();
      const Eigen::Vector3d centre = -(R.transpose() * cam.cam_from_world.translation());
      const T* dpose = x[2 + arcs_ + B + S + ob.slot];
      T rel[3], rot[3];
      for (int c = 0; c < 3; ++c) rel[c] = pw[c] - centre[c] - dpose[3 + c];
      ceres::AngleAxisRotatePoint(dpose, rel, rot);
      T pr[3];
      for (int c = 0; c < 3; ++c) pr[c] = R(c, 0) * rot[0] + R(c, 1) * rot[1] + R(c, 2) * rot[2];
      T uv[2];
      if (Val(pr[2]) > 1.0) {
        ProjectToRaw((*lenses_)[static_cast<size_t>(ob.camera)], pr, uv, x[2 + arcs_ + B + 2 * S + ob.slot]);
      } else {
        uv[0] = T(ob.u + 1e3);
        uv[1] = T(ob.v + 1e3);
      }
      const double scale = raw ? 1.0 : ob.sqrt_w / o_->pixel_sd_px;
      r[out++] = (uv[0] - ob.u) * scale;
      r[out++] = (uv[1] - ob.v) * scale;
    }
    if (raw) return AllFinite(r, out);
    const double radius_cm = o_->ball.radius_m * 100.0;
    for (int b = 0; b < B; ++b) {
      const Node& end = arcs[static_cast<size_t>(b)].back();
      r[out++] = (100.0 * end.p[2] - radius_cm) / (o_->refine_extrinsics ? o_->refine_contact_sd_cm : o_->contact_sd_cm);
    }
    r[out++] = (kd - o_->ball.k_drag_per_m) / o_->k_drag_prior_sd;
    for (int a = 0; a < arcs_; ++a)
      for (int k = 0; k < 3; ++k) r[out++] = x[2 + a][k] / 2000.0;  // keeps the unseen spin axis finite
    return AllFinite(r, out);
  }

 private:
  std::vector<Observation>* obs_;
  int arcs_;
  double t_end_s_;
  const std::vector<int>* slot_camera_;
  const std::vector<LensModel>* lenses_;
  const RigGeometry* rig_;
  const TrackOptions* o_;
};

// The rig's frame is the input's: the cameras' changes add up to no common turn or move
// (n cameras; the sums of their rotation vectors and centre moves are held at zero).
struct FrameGauge {
  int n;
  double sd_rad, sd_cm;
  template <typename T>
  bool operator()(T const* const* pose, T* r) const {
    for (int k = 0; k < 6; ++k) r[k] = T(0.0);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 6; ++k) r[k] += pose[i][k];
    for (int k = 0; k < 3; ++k) r[k] /= n * sd_rad;
    for (int k = 3; k < 6; ++k) r[k] /= n * sd_cm;
    return true;
  }
};

// Keeps the lens near the input calibration: the focal length within lens_prior_focal, the
// principal point within lens_prior_px, k1 and k2 within lens_prior_k.
struct LensPrior {
  double sd_focal, sd_px, sd_k;
  template <typename T>
  bool operator()(const T* lens, T* r) const {
    r[0] = lens[0] / sd_focal;
    r[1] = lens[1] / sd_px;
    r[2] = lens[2] / sd_px;
    r[3] = lens[3] / sd_k;
    r[4] = lens[4] / sd_k;
    return true;
  }
};

struct PosePrior {
  double sd_rad, sd_cm;
  template <typename T>
  bool operator()(const T* pose, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = pose[k] / sd_rad;
    for (int k = 0; k < 3; ++k) r[3 + k] = pose[3 + k] / sd_cm;
    return true;
  }
};

// Everything of one throw in the problem.
struct ThrowFit {
  SeedThrow seed;
  double t_ref_ms = 0, t_end_s = 0;
  std::vector<Observation> obs;
  ThrowParams params;
  std::unique_ptr<ThrowCost> cost;  // for evaluation; Ceres owns its own copy's wrapper
  std::vector<double*> blocks;
};

double Median(const std::vector<double>& v) { return tracks_internal::Quantile(v, 0.5); }

}  // namespace

namespace {

// Fits the seed throws (the body of FitTracks after the seeds): one problem for the log's
// throws with the cameras' offsets (and poses) shared. `result` holds the summary's seed
// counts; its tracks and the rest of the summary are filled here.
void FitSeeds(const CameraLog& log, const RigGeometry& rig_in, const TrackOptions& o, const std::vector<int>& cameras,
              const std::vector<LensModel>& lenses, std::vector<SeedThrow>& seed_throws, TrackFit& result,
              std::chrono::steady_clock::time_point started) {
  TrackSummary& sum = result.summary;
  const size_t N = rig_in.cameras.size();

  std::vector<CameraBlocks> cam(N);
  std::vector<int> slot_camera = cameras;  // slot -> rig camera
  std::vector<int> camera_slot(N, -1);
  for (size_t s = 0; s < slot_camera.size(); ++s) camera_slot[static_cast<size_t>(slot_camera[s])] = static_cast<int>(s);

  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  std::vector<std::unique_ptr<ThrowFit>> fits;
  for (size_t ti = 0; ti < seed_throws.size(); ++ti) {
    SeedThrow& st = seed_throws[ti];
    // Detections beyond the seeds (seen by one camera only) extend the throw, up to halfway
    // to the neighbouring throws.
    const double before = std::min(o.extend_ms, ti > 0 ? 0.5 * (st.t_first_ms - seed_throws[ti - 1].t_last_ms) : INFINITY);
    const double after =
        std::min(o.extend_ms, ti + 1 < seed_throws.size() ? 0.5 * (seed_throws[ti + 1].t_first_ms - st.t_last_ms) : INFINITY);
    auto f = std::make_unique<ThrowFit>();
    // The grid reaches well past the observations: the clock offsets may move them.
    f->t_ref_ms = st.t_first_ms - before - 25.0;
    const double t_stop_ms = st.t_last_ms + after + 25.0;
    f->t_end_s = (t_stop_ms - f->t_ref_ms) * 1e-3;
    for (const CameraDetection& d : log.detections) {
      const int slot = camera_slot[static_cast<size_t>(d.camera)];
      if (slot < 0) continue;
      const double t = d.t_ms + rig_in.cameras[static_cast<size_t>(d.camera)].time_offset_ms;
      if (t < st.t_first_ms - before || t > st.t_last_ms + after) continue;
      const bool core = t >= st.t_first_ms - 15.0 && t <= st.t_last_ms + 15.0;
      f->obs.push_back({d.camera, slot, (t - f->t_ref_ms) * 1e-3, d.u, d.v, core ? 1.0 : 0.0, core});
    }
    const int arcs = static_cast<int>(st.bounce_t_ms.size()) + 1;
    const double lead_s = (st.t_first_ms - f->t_ref_ms) * 1e-3;
    const Eigen::Vector3d p0 = st.arc_p_cm[0] - lead_s * st.arc_v_cm_s[0] - 0.5 * lead_s * lead_s * Eigen::Vector3d(0, 0, -981.0);
    const Eigen::Vector3d v0 = st.arc_v_cm_s[0] - lead_s * Eigen::Vector3d(0, 0, -981.0);
    for (int k = 0; k < 3; ++k) {
      f->params.state[k] = p0[k] * 1e-2;
      f->params.state[3 + k] = v0[k] * 1e-2;
    }
    f->params.k_drag[0] = o.ball.k_drag_per_m;
    f->params.spin.assign(static_cast<size_t>(arcs), {0, 0, 0});
    for (size_t b = 0; b + 1 < static_cast<size_t>(arcs); ++b) {
      const Eigen::Vector3d& vb = st.arc_v_cm_s[b + 1];
      f->params.bounce.push_back({(st.bounce_t_ms[b] - f->t_ref_ms) * 1e-3, vb.x() * 1e-2, vb.y() * 1e-2, vb.z() * 1e-2});
    }
    f->cost = std::make_unique<ThrowCost>(&f->obs, arcs, f->t_end_s, &slot_camera, &lenses, &rig_in, &o);
    auto* dyn = new ceres::DynamicAutoDiffCostFunction<ThrowCost, 8>(
        new ThrowCost(&f->obs, arcs, f->t_end_s, &slot_camera, &lenses, &rig_in, &o));
    f->blocks.push_back(f->params.state);
    dyn->AddParameterBlock(6);
    f->blocks.push_back(f->params.k_drag);
    dyn->AddParameterBlock(1);
    for (auto& w : f->params.spin) {
      f->blocks.push_back(w.data());
      dyn->AddParameterBlock(3);
    }
    for (auto& b : f->params.bounce) {
      f->blocks.push_back(b.data());
      dyn->AddParameterBlock(4);
    }
    for (int c : slot_camera) {
      f->blocks.push_back(cam[static_cast<size_t>(c)].offset_ms);
      dyn->AddParameterBlock(1);
    }
    for (int c : slot_camera) {
      f->blocks.push_back(cam[static_cast<size_t>(c)].pose);
      dyn->AddParameterBlock(6);
    }
    for (int c : slot_camera) {
      f->blocks.push_back(cam[static_cast<size_t>(c)].lens);
      dyn->AddParameterBlock(5);
    }
    dyn->SetNumResiduals(f->cost->NumResiduals());
    problem.AddResidualBlock(dyn, nullptr, f->blocks);
    problem.SetParameterLowerBound(f->params.k_drag, 0, 0.0);
    f->seed = st;  // a copy: the caller may fit the seeds again
    fits.push_back(std::move(f));
  }
  if (fits.empty()) {
    sum.time_offset_ms.assign(N, 0);
    for (size_t c = 0; c < N; ++c) sum.time_offset_ms[c] = rig_in.cameras[c].time_offset_ms;
    sum.median_residual_px.assign(N, NAN);
    sum.inliers.assign(N, 0);
    sum.outliers.assign(N, 0);
    sum.pose_change_deg.assign(N, 0);
    sum.pose_change_cm.assign(N, 0);
    sum.lens_change.assign(N, {0, 0, 0, 0, 0});
    return;
  }
  for (int c : slot_camera) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PosePrior, 6, 6>(
                                 new PosePrior{o.pose_prior_deg * M_PI / 180.0, o.pose_prior_cm}),
                             nullptr, cam[static_cast<size_t>(c)].pose);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LensPrior, 5, 5>(
                                 new LensPrior{o.lens_prior_focal, o.lens_prior_px, o.lens_prior_k}),
                             nullptr, cam[static_cast<size_t>(c)].lens);
  }
  {
    auto* gauge = new ceres::DynamicAutoDiffCostFunction<FrameGauge, 6>(
        new FrameGauge{static_cast<int>(slot_camera.size()), 1e-6, 1e-4});
    std::vector<double*> poses;
    for (int c : slot_camera) {
      gauge->AddParameterBlock(6);
      poses.push_back(cam[static_cast<size_t>(c)].pose);
    }
    gauge->SetNumResiduals(6);
    problem.AddResidualBlock(gauge, nullptr, poses);
  }

  auto set_cameras = [&](bool offsets, bool poses, bool lenses_free) {
    for (size_t s = 0; s < slot_camera.size(); ++s) {
      CameraBlocks& b = cam[static_cast<size_t>(slot_camera[s])];
      if (offsets && s > 0) problem.SetParameterBlockVariable(b.offset_ms);
      else problem.SetParameterBlockConstant(b.offset_ms);
      if (poses) problem.SetParameterBlockVariable(b.pose);
      else problem.SetParameterBlockConstant(b.pose);
      if (lenses_free) problem.SetParameterBlockVariable(b.lens);
      else problem.SetParameterBlockConstant(b.lens);
    }
  };
  // Pixel errors of every observation of a throw at the current parameters.
  auto errors = [&](ThrowFit& f) {
    std::vector<double> r(2 * f.obs.size());
    std::vector<const double*> blocks(f.blocks.begin(), f.blocks.end());
    std::vector<double> e(f.obs.size(), 1e9);
    if (!f.cost->Evaluate(blocks.data(), r.data(), true)) return e;
    for (size_t i = 0; i < f.obs.size(); ++i) e[i] = std::hypot(r[2 * i], r[2 * i + 1]);
    return e;
  };
  // Cauchy weights at the loss's current scale; the extensions beyond the seeds only once the
  // scale is final and only while the track reaches them (within the outlier gate), so the
  // track grows along the ball round by round and stops where the model no longer follows
  // it (an unseen bounce, another ball).
  auto reweight = [&](double scale, bool extend) {
    for (auto& f : fits) {
      const std::vector<double> e = errors(*f);
      for (size_t i = 0; i < f->obs.size(); ++i) {
        const bool use = std::isfinite(e[i]) && (f->obs[i].core || (extend && e[i] <= o.outlier_px));
        f->obs[i].sqrt_w = use ? 1.0 / std::sqrt(1.0 + std::pow(e[i] / scale, 2)) : 0.0;
      }
    }
  };
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = 40;
  so.function_tolerance = 1e-9;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  auto solve = [&]() {
    ceres::Solver::Summary cs;
    ceres::Solve(so, &problem, &cs);
    sum.ceres_iterations += static_cast<int>(cs.iterations.size());
  };
  // Stage 1: each throw's flight with the input clocks; the loss's scale annealed.
  set_cameras(false, false, false);
  std::vector<double> scales = {30.0, 10.0};
  for (int i = 0; i < o.irls_rounds; ++i) scales.push_back(o.robust_scale_px);
  for (double s : scales) {
    reweight(s, s == o.robust_scale_px);
    solve();
  }
  // Stage 2: the clock offsets; stage 3: the extrinsics.
  if (o.estimate_offsets && slot_camera.size() >= 2) {
    set_cameras(true, false, false);
    for (int i = 0; i < o.irls_rounds; ++i) {
      reweight(o.robust_scale_px, true);
      solve();
    }
  }
  if (o.refine_extrinsics) {
    set_cameras(o.estimate_offsets, true, o.refine_intrinsics);
    for (int i = 0; i < o.irls_rounds; ++i) {
      reweight(o.robust_scale_px, true);
      solve();
    }
  }

  // The rig as fitted.
  sum.time_offset_ms.assign(N, 0);
  sum.pose_change_deg.assign(N, 0);
  sum.pose_change_cm.assign(N, 0);
  sum.lens_change.assign(N, {0, 0, 0, 0, 0});
  for (size_t c = 0; c < N; ++c) {
    RigCamera& rc = sum.rig.cameras[c];
    rc.time_offset_ms += cam[c].offset_ms[0];
    sum.time_offset_ms[c] = rc.time_offset_ms;
    const Eigen::Vector3d aa(cam[c].pose[0], cam[c].pose[1], cam[c].pose[2]);
    const Eigen::Vector3d dc(cam[c].pose[3], cam[c].pose[4], cam[c].pose[5]);
    if (aa.norm() > 0 || dc.norm() > 0) {
      // x_cam = R Rot(d) (p - c - dc): R' = R Rot(d), centre c + dc.
      const Eigen::Matrix3d R = rc.cam_from_world.linear();
      const Eigen::Vector3d centre = -(R.transpose() * rc.cam_from_world.translation()) + dc;
      const Eigen::Matrix3d rot =
          aa.norm() > 0 ? Eigen::AngleAxisd(aa.norm(), aa.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
      rc.cam_from_world.linear() = R * rot;
      rc.cam_from_world.translation() = -(R * rot) * centre;
      sum.pose_change_deg[c] = aa.norm() * 180.0 / M_PI;
      sum.pose_change_cm[c] = dc.norm();
    }
    const double* l = cam[c].lens;
    if (l[0] != 0 || l[1] != 0 || l[2] != 0 || l[3] != 0 || l[4] != 0) ApplyIntrinsicsChange(l, &rc);
    sum.lens_change[c] = {l[0], l[1], l[2], l[3], l[4]};
  }
  // The tracks, their inliers and residuals.
  std::vector<std::vector<double>> all_res(N);
  sum.inliers.assign(N, 0);
  sum.outliers.assign(N, 0);
  for (auto& f : fits) {
    const std::vector<double> e = errors(*f);
    FittedTrack tr;
    tr.inliers.assign(N, 0);
    tr.outliers.assign(N, 0);
    tr.camera_t_ms.assign(N, {});
    std::vector<std::vector<double>> res(N);
    tr.t_first_ms = INFINITY;
    tr.t_last_ms = -INFINITY;
    for (size_t i = 0; i < f->obs.size(); ++i) {
      const Observation& ob = f->obs[i];
      const size_t c = static_cast<size_t>(ob.camera);
      if (!ob.core && !(ob.sqrt_w > 0 && e[i] <= o.outlier_px)) continue;  // not part of this throw
      if (e[i] <= o.outlier_px) {
        ++tr.inliers[c];
        res[c].push_back(e[i]);
        all_res[c].push_back(e[i]);
        const double t = f->t_ref_ms + ob.t_s * 1e3 + cam[c].offset_ms[0];
        tr.inlier_t_ms.push_back(t);
        tr.camera_t_ms[c].push_back(t);
        tr.t_first_ms = std::min(tr.t_first_ms, t);
        tr.t_last_ms = std::max(tr.t_last_ms, t);
      } else {
        ++tr.outliers[c];
      }
    }
    for (size_t c = 0; c < N; ++c) {
      tr.median_residual_px.push_back(Median(res[c]));
      sum.inliers[c] += tr.inliers[c];
      sum.outliers[c] += tr.outliers[c];
    }
    std::sort(tr.inlier_t_ms.begin(), tr.inlier_t_ms.end());
    for (auto& ts : tr.camera_t_ms) std::sort(ts.begin(), ts.end());
    if (tr.inlier_t_ms.size() < 20) {
      ++sum.dropped["fit_failed"];
      continue;
    }
    // The fitted flight on its grid, in cm and ms on the rig clock.
    const ThrowParams& P = f->params;
    BallModel ball = o.ball;
    ball.k_drag_per_m = P.k_drag[0];
    BallState s;
    s.p_m = {P.state[0], P.state[1], P.state[2]};
    s.v_mps = {P.state[3], P.state[4], P.state[5]};
    double t0 = 0;
    const size_t A = P.spin.size();
    for (size_t a = 0; a < A; ++a) {
      const double t1 = a + 1 < A ? P.bounce[a][0] : f->t_end_s;
      if (a > 0) s.v_mps = {P.bounce[a - 1][1], P.bounce[a - 1][2], P.bounce[a - 1][3]};
      s.w_radps = {P.spin[a][0], P.spin[a][1], P.spin[a][2]};
      const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / (o.step_ms * 1e-3))));
      const double h = (t1 - t0) / n;
      std::vector<FittedTrack::Node> nodes;
      for (int i = 0; i <= n; ++i) {
        nodes.push_back({f->t_ref_ms + (t0 + h * i) * 1e3, s.p_m * 100.0, s.v_mps * 100.0});
        if (i < n) s = Rk4Step(ball, s, h);
      }
      tr.arcs.push_back(std::move(nodes));
      tr.spin_rad_s.push_back(s.w_radps);
      if (a + 1 < A) tr.bounce_t_ms.push_back(f->t_ref_ms + t1 * 1e3);
      t0 = t1;
    }
    tr.k_drag_per_m = P.k_drag[0];
    result.tracks.push_back(std::move(tr));
  }
  sum.median_residual_px.clear();
  for (size_t c = 0; c < N; ++c) sum.median_residual_px.push_back(Median(all_res[c]));
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }

// A bounce the seeds did not see: the fitted flight goes through the table (its bottom more
// than 1.5 cm below z = 0 over the table) where the log still has detections after it. The
// first such time of each throw, or NaN.
double MissedBounce(const FittedTrack& t, const CameraLog& log, const TrackOptions& o) {
  const double r_cm = o.ball.radius_m * 100.0;
  for (const auto& arc : t.arcs) {
    for (size_t k = 1; k < arc.size(); ++k) {
      const FittedTrack::Node& n = arc[k];
      if (n.t_ms - arc.front().t_ms < 20.0) continue;
      const bool over = n.p_cm.y() > 0 && n.p_cm.y() < 274.0 && std::abs(n.p_cm.x()) < 76.25;
      if (!over || !(n.p_cm.z() < r_cm - 1.5) || !(arc[k - 1].p_cm.z() >= r_cm - 1.5)) continue;
      auto it = std::lower_bound(log.detections.begin(), log.detections.end(), n.t_ms,
                                 [](const CameraDetection& d, double v) { return d.t_ms < v; });
      int after = 0;
      for (; it != log.detections.end() && it->t_ms < n.t_ms + 100.0; ++it) ++after;
      if (after >= 10) return n.t_ms;
    }
  }
  return NAN;
}

}  // namespace

Result<TrackFit> FitTracks(const CameraLog& log, const RigGeometry& rig_in, const TrackOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  if (Violations v = o.Validate(); !v.empty()) return ViolationError("track options", v);
  if (Violations v = ValidateRig(rig_in); !v.empty()) return ViolationError("rig", v);
  std::vector<int> cameras = o.cameras;
  if (cameras.empty())
    for (size_t c = 0; c < rig_in.cameras.size(); ++c) cameras.push_back(static_cast<int>(c));
  for (int c : cameras)
    if (c < 0 || c >= static_cast<int>(rig_in.cameras.size()))
      return Error{"track options: cameras: no camera " + std::to_string(c) + " in the rig"};
  std::vector<int> usable;
  for (int c : cameras)
    if (log.per_camera.size() == rig_in.cameras.size() && log.per_camera[static_cast<size_t>(c)] > 0) usable.push_back(c);
  if (usable.size() < 2)
    return Error{log.file + ": camera: fewer than two of the chosen cameras have detections"};
  cameras = usable;
  std::vector<LensModel> lenses;
  for (const RigCamera& c : rig_in.cameras) {
    auto lens = LensModel::Create(c.K, c.D, "K", "D");
    if (!lens) return lens.error();
    lenses.push_back(*lens);
  }

  TrackFit result;
  TrackSummary& sum = result.summary;
  sum.rig = rig_in;
  const std::vector<tracks_internal::SeedPoint> seeds = tracks_internal::SeedPoints(log, rig_in, cameras, o);
  sum.seed_points = static_cast<long long>(seeds.size());
  std::vector<SeedThrow> seed_throws = tracks_internal::SegmentThrows(seeds, o, &sum.segments, &sum.dropped);
  const std::map<std::string, int> seed_dropped = result.summary.dropped;
  FitSeeds(log, rig_in, o, cameras, lenses, seed_throws, result, started);
  // Bounces the seeds missed (a pair of cameras sees less of the table): added where the
  // fitted flight goes through the table, and the throws fitted again, once.
  bool added = false;
  for (const FittedTrack& t : result.tracks) {
    const double tb = MissedBounce(t, log, o);
    if (!std::isfinite(tb)) continue;
    for (SeedThrow& st : seed_throws) {
      if (st.t_first_ms > t.t_last_ms || st.t_last_ms < t.t_first_ms) continue;
      size_t a = 0;
      while (a < st.bounce_t_ms.size() && st.bounce_t_ms[a] < tb) ++a;
      const Eigen::Vector3d p = t.Position(tb);
      const double h = 1.0;
      Eigen::Vector3d v = (t.Position(tb) - t.Position(tb - h)) / (h * 1e-3);
      v.z() = -0.8 * v.z();
      if (st.arc_p_cm.size() != st.bounce_t_ms.size() + 1) break;
      st.bounce_t_ms.insert(st.bounce_t_ms.begin() + static_cast<long>(a), tb);
      st.arc_p_cm.insert(st.arc_p_cm.begin() + static_cast<long>(a) + 1, Eigen::Vector3d(p.x(), p.y(), o.ball.radius_m * 100.0));
      st.arc_v_cm_s.insert(st.arc_v_cm_s.begin() + static_cast<long>(a) + 1, v);
      st.t_last_ms = std::max(st.t_last_ms, tb + 30.0);
      added = true;
      break;
    }
  }
  if (added) {
    const int segments = result.summary.segments;
    const long long seed_points = result.summary.seed_points;
    const std::map<std::string, int> dropped = seed_dropped;
    const int iterations = result.summary.ceres_iterations;
    result = TrackFit{};
    result.summary.rig = rig_in;
    result.summary.segments = segments;
    result.summary.seed_points = seed_points;
    result.summary.dropped = dropped;
    result.summary.ceres_iterations = iterations;
    FitSeeds(log, rig_in, o, cameras, lenses, seed_throws, result, started);
  }
  return result;
}

std::vector<TrackSample> SampleTracks(const TrackFit& fit) {
  std::vector<TrackSample> out;
  for (const FittedTrack& t : fit.tracks) {
    double last = -INFINITY;
    for (double tm : t.inlier_t_ms) {
      if (tm == last) continue;
      last = tm;
      const Eigen::Vector3d p = t.Position(tm);
      if (p.allFinite()) out.push_back({tm, p});
    }
  }
  return out;
}

}  // namespace spinstrike

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "spinstrike/dataset.hpp"

namespace spinstrike {
namespace {

using Eigen::Vector3d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Pt {
  long long frame = 0;
  double t_ms = 0;
  Vector3d p = Vector3d::Zero();
};

// Quadratic in tau = t - t_ref (s) for one axis over points [lo, hi]; false if singular.
struct Quad {
  double c0 = 0, c1 = 0, c2 = 0, rms = 0;
  double At(double tau) const { return c0 + tau * (c1 + tau * c2); }
};
bool FitQuad(const std::vector<WorldPoint>& pts, int lo, int hi, double t_ref, int axis, Quad* q) {
  const int n = hi - lo + 1;
  if (n < 3) return false;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  auto value = [&](int i) { return axis == 0 ? pts[i].x_cm : axis == 1 ? pts[i].y_cm : pts[i].z_cm; };
  for (int i = lo; i <= hi; ++i) {
    const double tau = MsToS(pts[i].t_ms - t_ref);
    const Eigen::Vector3d row(1.0, tau, tau * tau);
    A += row * row.transpose();
    b += value(i) * row;
  }
  Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-14 * ldlt.vectorD().maxCoeff())) return false;
  const Eigen::Vector3d c = ldlt.solve(b);
  q->c0 = c(0), q->c1 = c(1), q->c2 = c(2);
  double rss = 0;
  for (int i = lo; i <= hi; ++i) {
    const double r = value(i) - q->At(MsToS(pts[i].t_ms - t_ref));
    rss += r * r;
  }
  q->rms = std::sqrt(rss / n);
  return c.allFinite();
}

// Root of q(tau) = target in [lo, hi] (s), by bisection on a bracket, else NaN.
double SolveQuad(const Quad& q, double target, double lo, double hi) {
  double flo = q.At(lo) - target, fhi = q.At(hi) - target;
  if (flo == 0) return lo;
  if (fhi == 0) return hi;
  if ((flo > 0) == (fhi > 0)) return kNaN;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi), fm = q.At(mid) - target;
    if ((fm > 0) == (flo > 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

const std::vector<std::string>& ExtraDatasetColumns() {
  static const std::vector<std::string> cols = {
      "t1_ms",        "frame1",          "n_frames",         "n_pre_bounce", "t_bounce_ms",
      "bounce_x",     "bounce_y",        "spin_az_cm_s2",    "spin_az_sd",   "spin_score",
      "az11_sd",      "fit_rms_cm",      "spin_rms_cm",      "label_rms_cm", "label_points",
      "n_bounces"};
  return cols;
}

std::string ExtractionSummary::BriefReport() const {
  std::ostringstream ss;
  ss << "extracted " << kept << " throws of " << found << " found";
  if (!dropped.empty()) {
    ss << " (dropped:";
    for (const auto& [reason, n] : dropped) ss << " " << reason << " " << n;
    ss << ")";
  }
  ss << "; spin:";
  for (const auto& [spin, n] : spin_counts) ss << " " << spin << " " << n;
  ss << "; " << source.frames << " frames, " << source.measured << " measured, " << outliers << " outliers";
  return ss.str();
}

std::string ExtractionSummary::FullReport() const {
  std::ostringstream ss;
  ss << BriefReport() << "\n";
  ss << "stereo: missing left " << source.missing_left << ", missing right " << source.missing_right
     << ", epipolar rejected " << source.epipolar_rejected << ", behind camera " << source.behind_camera << "\n";
  ss << "segmentation: " << fragments << " fragments (tracks too short to be throws)\n";
  return ss.str();
}

Result<ExtractionResult> ExtractDataset(SampleSource& source, const ExtractionOptions& options_in,
                                        const std::function<void(long long)>& progress) {
  ExtractionOptions o = options_in;
  o.spin.model = o.features.model;
  if (Violations v = o.Validate(); !v.empty()) return ViolationError("extraction options", v);
  ExtractionResult result;
  ExtractionSummary& sum = result.summary;
  Dataset& ds = result.dataset;
  ds.extra_columns = ExtraDatasetColumns();
  const double g_cm = MToCm(o.features.model.gravity_m_s2);
  std::vector<WorldPoint> pts;
  std::map<std::string, int> plotted;

  auto drop = [&](const std::string& reason) { ++sum.dropped[reason]; };

  auto process = [&](std::vector<Pt>& track) {
    const int id = ++sum.found;
    const int n = static_cast<int>(track.size());
    pts.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) pts[i] = {track[i].t_ms, track[i].p.x(), track[i].p.y(), track[i].p.z()};
    // Direction: toward the robot (-Y) over the first points.
    const int k = std::min(n - 1, 4);
    if (!(pts[k].y_cm < pts[0].y_cm)) return drop("wrong_direction");
    // Table bounce: the first z minimum below bounce_max_z_cm (vz turns from - to +).
    const int first_min = PreBounceCount(pts.data(), n, o.segmentation.bounce_max_z_cm);
    const int bounce = first_min < n ? first_min : -1;
    // Is the lowest point before or after the contact? Whichever side's fit explains it.
    int first_post = bounce < 0 ? n : bounce + 1;
    if (bounce >= 0) {
      Quad pre_z, post_z;
      const bool have_pre = FitQuad(pts, std::max(0, bounce - 5), bounce - 1, pts[bounce].t_ms, 2, &pre_z);
      const bool have_post = FitQuad(pts, bounce + 1, std::min(n - 1, bounce + 5), pts[bounce].t_ms, 2, &post_z);
      if (have_pre && have_post && std::abs(pts[bounce].z_cm - post_z.c0) < std::abs(pts[bounce].z_cm - pre_z.c0))
        first_post = bounce;
    }
    const int n_pre = first_post;
    // Spin class over all pre-bounce points (the whole track when it shows no bounce).
    const SpinResult spin = ClassifySpin(pts.data(), std::min(n_pre, kMaxFitPoints), o.spin);
    ThrowSummary& ts = sum.throws.emplace_back();
    ts.throw_id = id;
    ts.t1_ms = pts[0].t_ms;
    ts.n_points = n;
    ts.n_pre_bounce = n_pre;
    ts.spin = ToString(spin.spin);
    ts.spin_az_cm_s2 = spin.az_cm_s2;
    ts.spin_score = spin.score;
    ts.status = "kept";
    auto drop_throw = [&](const std::string& reason) {
      ts.status = reason;
      drop(reason);
    };
    if (spin.status != FitStatus::kOk) return drop_throw(std::string("spin_") + ToString(spin.status));
    if (bounce < 0) return drop_throw("no_bounce");
    if (n_pre < o.features.point) return drop_throw("bounce_before_point_" + std::to_string(o.features.point));
    // Bounce time and place: the pre-bounce fit reaching z = ball radius.
    double t_bounce = kNaN, bounce_x = kNaN, bounce_y = kNaN;
    {
      const int lo = std::max(0, n_pre - 6), hi = n_pre - 1;
      const double t_ref = pts[hi].t_ms;
      Quad qx, qy, qz;
      if (FitQuad(pts, lo, hi, t_ref, 0, &qx) && FitQuad(pts, lo, hi, t_ref, 1, &qy) &&
          FitQuad(pts, lo, hi, t_ref, 2, &qz)) {
        const double span = first_post < n ? MsToS(pts[first_post].t_ms - t_ref) : 0.05;
        double tau = SolveQuad(qz, o.segmentation.ball_radius_cm, 0.0, span);
        if (!std::isfinite(tau)) tau = SolveQuad(qz, o.segmentation.ball_radius_cm, -span, 2 * span);  // noise
        if (std::isfinite(tau)) {
          t_bounce = t_ref + SToMs(tau);
          bounce_x = qx.At(tau);
          bounce_y = qy.At(tau);
        }
      }
    }
    // Point-11 features: the runtime's code on points 1..11.
    PointFeatures f;
    if (FitStatus st = ComputeFeatures(pts.data(), n_pre, o.features, &f); st != FitStatus::kOk)
      return drop_throw(std::string("features_") + ToString(st));
    if (!(f.vy11 < 0)) return drop_throw("wrong_direction");
    // Labels: first post-bounce point beyond the plane, quadratic fits over the nearest
    // post-bounce points on both sides.
    const double y_hp = o.labels.y_hp_cm;
    int j = -1;
    for (int i = first_post; i < n && j < 0; ++i)
      if (pts[i].y_cm <= y_hp) j = i;
    if (j < 0) return drop_throw("no_plane");
    // Later bounces (a served ball bounces on the launcher's half, then on the robot's, and
    // slow balls bounce again): the label fit stays between the last bounce before point j
    // and the next one. The z minimum itself is left out before the crossing; a bounce at or
    // after j ends the fit there.
    int seg = first_post, bounces = 1, next_bounce = n;
    while (seg < n) {
      const int b = seg + PreBounceCount(pts.data() + seg, n - seg, o.segmentation.bounce_max_z_cm);
      if (b >= n) break;
      if (b >= j) {
        next_bounce = b;
        break;
      }
      seg = b + 1;
      ++bounces;
    }
    const int m = o.labels.points_each_side;
    const int lo = std::max(seg, j - m), hi = std::min({n - 1, j + m - 1, next_bounce});
    if (j - 1 < lo || hi - lo + 1 < 3) return drop_throw("too_few_label_points");
    const double t_ref = pts[j].t_ms;
    Quad lx, ly, lz;
    if (!FitQuad(pts, lo, hi, t_ref, 0, &lx) || !FitQuad(pts, lo, hi, t_ref, 1, &ly) ||
        !FitQuad(pts, lo, hi, t_ref, 2, &lz))
      return drop_throw("label_fit_singular");
    const double tau_prev = MsToS(pts[j - 1].t_ms - t_ref);
    double tau = SolveQuad(ly, y_hp, tau_prev, 0.0);
    if (!std::isfinite(tau)) tau = SolveQuad(ly, y_hp, 2 * tau_prev, -tau_prev);  // noise at the ends
    if (!std::isfinite(tau)) return drop_throw("label_fit_no_crossing");
    const double t_hit = t_ref + SToMs(tau);

    DatasetRow row;
    row.throw_id = id;
    row.spin = ToString(spin.spin);
    row.n_points = n;
    row.t11_ms = f.t11_ms;
    row.x2 = f.x2, row.y2 = f.y2, row.z2 = f.z2;
    row.x11 = f.x11, row.y11 = f.y11, row.z11 = f.z11;
    row.vx11 = f.vx11, row.vy11 = f.vy11, row.vz11 = f.vz11;
    row.az11 = f.az11, row.az_vy11 = f.az_vy11;
    row.x_hit = lx.At(tau);
    row.z_hit = lz.At(tau);
    row.t_hit_ms = t_hit - f.t11_ms;
    const double label_rms = std::sqrt((lx.rms * lx.rms + ly.rms * ly.rms + lz.rms * lz.rms));
    row.extra = {track.front().t_ms,
                 static_cast<double>(track.front().frame),
                 static_cast<double>(track.back().frame - track.front().frame + 1),
                 static_cast<double>(n_pre),
                 t_bounce,
                 bounce_x,
                 bounce_y,
                 spin.az_cm_s2,
                 spin.az_sd_cm_s2,
                 spin.score,
                 f.az11_sd,
                 f.fit_rms_cm,
                 spin.rms_cm,
                 label_rms,
                 static_cast<double>(hi - lo + 1),
                 static_cast<double>(bounces)};
    ds.rows.push_back(std::move(row));
    result.points[id] = pts;
    ++sum.kept;
    ++sum.spin_counts[ToString(spin.spin)];
    if (plotted[ToString(spin.spin)] < o.plot_throws) {
      ++plotted[ToString(spin.spin)];
      ThrowPlot plot;
      plot.throw_id = id;
      plot.spin = ToString(spin.spin);
      for (const WorldPoint& p : pts) {
        plot.t_ms.push_back(p.t_ms);
        plot.y_cm.push_back(p.y_cm);
        plot.z_cm.push_back(p.z_cm);
      }
      ModelState s = spin.fit.state;
      for (int i = 0; i < n_pre; ++i) {
        s = Propagate(o.features.model, s, pts[i].t_ms);
        plot.model_y_cm.push_back(s.p_cm.y());
        plot.model_z_cm.push_back(s.p_cm.z());
      }
      sum.plots.push_back(std::move(plot));
    }
  };

  // Segmentation: the runtime's Segmenter (spinstrike/features.hpp); this side stores the
  // active track's points (with their frame numbers) and processes each closed throw.
  Segmenter seg(o.segmentation, g_cm);
  std::vector<Pt> track;
  auto apply = [&](const Segmenter::Step& st) {
    if (st.closed) {
      if (st.closed_points >= o.segmentation.min_points) process(track);
      track.clear();
    }
    if (st.started) track.clear();
    for (int k = 0; k < st.count; ++k)
      track.push_back({st.ids[k], st.points[k].t_ms, Vector3d(st.points[k].x_cm, st.points[k].y_cm, st.points[k].z_cm)});
  };
  LogSample sample;
  while (true) {
    auto more = source.Next(&sample);
    if (!more) return more.error();
    if (!*more) break;
    apply(seg.Add({sample.t_ms, sample.p_cm.x(), sample.p_cm.y(), sample.p_cm.z()}, sample.valid, sample.frame));
    if (progress && (source.stats().frames & 4095) == 0) progress(source.stats().frames);
  }
  apply(seg.Finish());
  sum.outliers = seg.outliers();
  sum.fragments = seg.fragments();
  sum.source = source.stats();
  if (sum.kept == 0) {
    std::string why = sum.found == 0 ? "no throws found" : "no throw kept";
    return Error{source.name() + ": " + why + " (" + sum.BriefReport() + ")"};
  }
  return result;
}

}  // namespace spinstrike

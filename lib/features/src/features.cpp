#include "spinstrike/features.hpp"

#include "rk4_lanes.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace spinstrike {
namespace {

using Eigen::Vector3d;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

constexpr double kMaxStepMs = 5.0;        // RK4 step: the drag time constant is ~1 s
constexpr double kSigmaFloorCm = 1e-4;    // keeps weights finite on noise-free data
constexpr int kGaussNewtonIterations = 8;

double KPerCm(const DragModel& m) { return m.k_drag_per_m * 0.01; }

// One RK4 step of length h_s of dp = v, dv = drag(v) + a |v| / ref_speed (a alone when
// ref_speed is 0).
void Rk4(const DragModel& m, const Vector3d& a, double ref_speed, double h, Vector3d& p, Vector3d& v) {
  const double k = KPerCm(m), g = MToCm(m.gravity_m_s2);
  const double inv_ref = ref_speed > 0 ? 1.0 / ref_speed : 0.0;
  auto acc = [&](const Vector3d& u) {
    const double speed = u.norm();
    Vector3d r = -k * speed * u + (inv_ref > 0 ? speed * inv_ref : 1.0) * a;
    r.z() -= g;
    return r;
  };
  const Vector3d a1 = acc(v);
  const Vector3d v2 = v + 0.5 * h * a1;
  const Vector3d a2 = acc(v2);
  const Vector3d v3 = v + 0.5 * h * a2;
  const Vector3d a3 = acc(v3);
  const Vector3d v4 = v + h * a3;
  const Vector3d a4 = acc(v4);
  p += h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
  v += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

void Advance(const DragModel& m, const Vector3d& a, double ref_speed, double dt_ms, Vector3d& p, Vector3d& v) {
  if (dt_ms == 0.0) return;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(dt_ms) / kMaxStepMs)));
  const double h = MsToS(dt_ms) / steps;
  for (int i = 0; i < steps; ++i) Rk4(m, a, ref_speed, h, p, v);
}

// LDL^T of a symmetric 9x9 matrix with Eigen::LDLT's pivoting (at step k the largest
// |diagonal| among the remaining original diagonal entries, the first one on ties), so the
// same pivots and the same D up to rounding, without Eigen's dynamic-size blocks (most of
// its cost at this size). Factor() is false unless every pivot D_k > 1e-12 (the fit's
// "singular" test on the unit-diagonal scaled matrix).
struct Ldlt9 {
  int idx[9];       // row k of the factored matrix is row idx[k] of the input
  double L[9][9];   // unit lower triangle (below the diagonal)
  double D[9];

  bool Factor(const Mat9& a) noexcept {
    for (int i = 0; i < 9; ++i) idx[i] = i;
    for (int k = 0; k < 9; ++k) {
      int p = k;
      for (int i = k + 1; i < 9; ++i)
        if (std::abs(a(idx[i], idx[i])) > std::abs(a(idx[p], idx[p]))) p = i;
      std::swap(idx[k], idx[p]);
    }
    double ld[9];  // L(k, j) D_j for the current row k
    for (int k = 0; k < 9; ++k) {
      double dk = a(idx[k], idx[k]);
      for (int j = 0; j < k; ++j) {
        ld[j] = L[k][j] * D[j];
        dk -= L[k][j] * ld[j];
      }
      if (!(dk > 1e-12)) return false;
      D[k] = dk;
      for (int i = k + 1; i < 9; ++i) {
        const int r = idx[i], c = idx[k];
        double v = r >= c ? a(r, c) : a(c, r);  // the lower triangle, as Eigen reads it
        for (int j = 0; j < k; ++j) v -= L[i][j] * ld[j];
        L[i][k] = v / dk;
      }
    }
    return true;
  }

  Vec9 Solve(const Vec9& b) const noexcept {
    double y[9];
    for (int k = 0; k < 9; ++k) {
      double v = b(idx[k]);
      for (int j = 0; j < k; ++j) v -= L[k][j] * y[j];
      y[k] = v;
    }
    for (int k = 0; k < 9; ++k) y[k] /= D[k];
    for (int k = 8; k >= 0; --k)
      for (int i = k + 1; i < 9; ++i) y[k] -= L[i][k] * y[i];
    Vec9 x;
    for (int k = 0; k < 9; ++k) x(idx[k]) = y[k];
    return x;
  }
};

using detail::kLanes;
using detail::Lanes;

void AdvanceLanes(const DragModel& m, double ref_speed, double dt_ms, Lanes& s) {
  if (dt_ms == 0.0) return;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(dt_ms) / kMaxStepMs)));
  const double k = KPerCm(m), g = MToCm(m.gravity_m_s2), inv_ref = 1.0 / ref_speed, h = MsToS(dt_ms) / steps;
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return detail::Rk4LanesAvx2(k, g, inv_ref, h, steps, s);
#endif
  detail::Rk4Lanes(k, g, inv_ref, h, steps, s);
}

FitStatus CheckPoints(const WorldPoint* pts, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(pts[i].t_ms)) return FitStatus::kBadTimes;
    if (!std::isfinite(pts[i].x_cm) || !std::isfinite(pts[i].y_cm) || !std::isfinite(pts[i].z_cm))
      return FitStatus::kNotFinite;
    if (i > 0 && !(pts[i].t_ms > pts[i - 1].t_ms)) return FitStatus::kBadTimes;
  }
  return FitStatus::kOk;
}

Vector3d Pos(const WorldPoint& p) { return {p.x_cm, p.y_cm, p.z_cm}; }

// Per-axis polynomial of `order` in tau = (t - t_ref) / scale. Fills p, v, a at t_ref and
// the standard error of a per axis, and the residual rms per axis.
struct PolyFit {
  Vector3d p, v, a, a_sd, rms;
};
bool FitPolynomial(const WorldPoint* pts, int n, double t_ref_ms, int order, PolyFit* out) {
  using MatP = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using VecP = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  const int m = order + 1;
  if (n < m + 1) return false;
  const double scale_s = std::max(MsToS(pts[n - 1].t_ms - pts[0].t_ms), 1e-6);
  MatP A = MatP::Zero(m, m);
  VecP b[3] = {VecP::Zero(m), VecP::Zero(m), VecP::Zero(m)};
  VecP row(m);
  for (int i = 0; i < n; ++i) {
    const double tau = MsToS(pts[i].t_ms - t_ref_ms) / scale_s;
    double pw = 1.0;
    for (int j = 0; j < m; ++j, pw *= tau) row(j) = pw;
    A.noalias() += row * row.transpose();
    const Vector3d y = Pos(pts[i]);
    for (int k = 0; k < 3; ++k) b[k] += y(k) * row;
  }
  Eigen::LDLT<MatP> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * ldlt.vectorD().maxCoeff())) return false;
  MatP inv = ldlt.solve(MatP::Identity(m, m));
  for (int k = 0; k < 3; ++k) {
    const VecP c = ldlt.solve(b[k]);
    double rss = 0;
    for (int i = 0; i < n; ++i) {
      const double tau = MsToS(pts[i].t_ms - t_ref_ms) / scale_s;
      double pw = 1.0, f = 0.0;
      for (int j = 0; j < m; ++j, pw *= tau) f += c(j) * pw;
      const double r = Pos(pts[i])(k) - f;
      rss += r * r;
    }
    const double var = rss / std::max(1, n - m);
    out->p(k) = c(0);
    out->v(k) = c(1) / scale_s;
    out->a(k) = 2.0 * c(2) / (scale_s * scale_s);
    out->a_sd(k) = 2.0 / (scale_s * scale_s) * std::sqrt(std::max(0.0, var * inv(2, 2)));
    out->rms(k) = std::sqrt(rss / n);
  }
  return out->p.allFinite() && out->v.allFinite() && out->a.allFinite();
}

}  // namespace

namespace detail {
namespace {
typedef double V2 __attribute__((vector_size(16)));
struct Sqrt2 {  // two scalar sqrts: GCC emits sqrtpd for them (x86-64) without errno
  V2 operator()(V2 x) const { return V2{std::sqrt(x[0]), std::sqrt(x[1])}; }
};
}  // namespace
void Rk4Lanes(double k, double g, double inv_ref, double h, int steps, Lanes& s) noexcept {
  Rk4LanesImpl<V2, Sqrt2>(k, g, inv_ref, h, steps, s);
}
}  // namespace detail

Vector3d DragAcceleration(const DragModel& model, const Vector3d& v_cm_s) noexcept {
  Vector3d a = -KPerCm(model) * v_cm_s.norm() * v_cm_s;
  a.z() -= MToCm(model.gravity_m_s2);
  return a;
}

ModelState Propagate(const DragModel& model, const ModelState& state, double t_ms, const Vector3d& a_extra_cm_s2,
                     bool scale_with_speed) noexcept {
  ModelState s = state;
  const double ref = scale_with_speed ? state.v_cm_s.norm() : 0.0;
  Advance(model, a_extra_cm_s2, ref, t_ms - state.t_ms, s.p_cm, s.v_cm_s);
  s.t_ms = t_ms;
  return s;
}

const char* ToString(FitStatus status) {
  switch (status) {
    case FitStatus::kOk: return "ok";
    case FitStatus::kTooFewPoints: return "too_few_points";
    case FitStatus::kBadTimes: return "bad_times";
    case FitStatus::kNotFinite: return "not_finite";
    case FitStatus::kSingular: return "singular_fit";
  }
  return "?";
}

DragFit FitDragModel(const DragModel& model, const WorldPoint* pts, int n, double t_ref_ms) noexcept {
  DragFit fit;
  fit.points = n;
  if (n < 5 || n > kMaxFitPoints) return fit;
  if (FitStatus s = CheckPoints(pts, n); s != FitStatus::kOk) {
    fit.status = s;
    return fit;
  }
  if (!std::isfinite(t_ref_ms)) {
    fit.status = FitStatus::kBadTimes;
    return fit;
  }
  // Start from a quadratic fit: a_extra = (fitted acceleration) - (drag-only acceleration).
  PolyFit poly;
  if (!FitPolynomial(pts, n, t_ref_ms, 2, &poly)) {
    fit.status = FitStatus::kSingular;
    return fit;
  }
  Vec9 theta;
  theta << poly.p, poly.v, poly.a - DragAcceleration(model, poly.v);

  // Split: points before t_ref are reached by integrating backward, the others forward.
  int split = 0;
  while (split < n && pts[split].t_ms < t_ref_ms) ++split;

  Vector3d weight = Vector3d::Ones();
  // v (3) and a (3) by finite differences (p is exactly linear), walked together with the
  // base trajectory as the 8 lanes of Lanes (lane 0 the base, lane 7 a copy of it).
  constexpr int kPerturbed = 6;
  const double step[kPerturbed] = {1e-2, 1e-2, 1e-2, 1e-1, 1e-1, 1e-1};
  double inv_step[kPerturbed];
  for (int k = 0; k < kPerturbed; ++k) inv_step[k] = 1.0 / step[k];
  Mat9 JtWJ;
  Vector3d rss;
  Vec9 d;
  Ldlt9 ldlt;
  for (int iter = 0; iter < kGaussNewtonIterations; ++iter) {
    // The extra acceleration scales with |v| (as Magnus does), theta's a being its value at
    // t_ref; the reference speed is frozen per iteration so the finite differences agree.
    const double ref_speed = std::max(theta.segment<3>(3).norm(), 1e-6);
    JtWJ.setZero();
    Vec9 JtWr = Vec9::Zero();
    rss.setZero();
    // Walk each direction once, carrying the base and the perturbed states along.
    for (int dir = 0; dir < 2; ++dir) {
      Lanes s;
      for (int c = 0; c < 3; ++c) {
        for (int l = 0; l < kLanes; ++l) {
          s.p[c][l] = theta(c);
          s.v[c][l] = theta(3 + c);
          s.a[c][l] = theta(6 + c);
        }
        s.v[c][1 + c] += step[c];
        s.a[c][4 + c] += step[3 + c];
      }
      double t = t_ref_ms;
      const int begin = dir == 0 ? split : split - 1, end = dir == 0 ? n : -1, inc = dir == 0 ? 1 : -1;
      for (int i = begin; i != end; i += inc) {
        AdvanceLanes(model, ref_speed, pts[i].t_ms - t, s);
        t = pts[i].t_ms;
        // J = [I | D] with D = (dp/dv, dp/da) (3 x 6); accumulate the upper triangle of
        // J^T W J and J^T W r (W = diag(weight)).
        double D[3][kPerturbed], WD[3][kPerturbed];
        for (int c = 0; c < 3; ++c) {
          const double r = Pos(pts[i])(c) - s.p[c][0];
          const double wr = weight(c) * r;
          rss(c) += r * r;
          JtWJ(c, c) += weight(c);
          JtWr(c) += wr;
          for (int k = 0; k < kPerturbed; ++k) {
            D[c][k] = (s.p[c][1 + k] - s.p[c][0]) * inv_step[k];
            WD[c][k] = weight(c) * D[c][k];
            JtWJ(c, 3 + k) += WD[c][k];
            JtWr(3 + k) += D[c][k] * wr;
          }
        }
        for (int k = 0; k < kPerturbed; ++k)
          for (int l = k; l < kPerturbed; ++l)
            JtWJ(3 + k, 3 + l) += D[0][k] * WD[0][l] + D[1][k] * WD[1][l] + D[2][k] * WD[2][l];
      }
    }
    for (int k = 0; k < 9; ++k)
      for (int l = k + 1; l < 9; ++l) JtWJ(l, k) = JtWJ(k, l);
    // Jacobi-scaled solve (positions, velocities and accelerations differ in scale).
    d = JtWJ.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Mat9 S = d.asDiagonal() * JtWJ * d.asDiagonal();
    if (!ldlt.Factor(S)) {
      fit.status = FitStatus::kSingular;
      return fit;
    }
    const Vec9 delta = d.asDiagonal() * ldlt.Solve(d.asDiagonal() * JtWr);
    if (!delta.allFinite()) {
      fit.status = FitStatus::kSingular;
      return fit;
    }
    // After a few unweighted steps, weight each axis by its residual variance.
    if (iter >= 2) {
      const double dof = std::max(1.0, n - 3.0);
      for (int k = 0; k < 3; ++k) weight(k) = 1.0 / std::max(rss(k) / dof, kSigmaFloorCm * kSigmaFloorCm);
    }
    if (iter == kGaussNewtonIterations - 1) break;  // last pass: only the covariance
    theta += delta;
  }
  // Covariance of theta: (J^T W J)^-1 with W from the residuals of the last pass (its
  // factorization); only the velocity and acceleration variances are needed.
  Vec9 var = Vec9::Zero();
  for (int j = 3; j < 9; ++j) var(j) = d(j) * ldlt.Solve(Vec9::Unit(j))(j) * d(j);
  fit.state.t_ms = t_ref_ms;
  fit.state.p_cm = theta.segment<3>(0);
  fit.state.v_cm_s = theta.segment<3>(3);
  fit.a_extra_cm_s2 = theta.segment<3>(6);
  for (int k = 0; k < 3; ++k) {
    fit.v_sd_cm_s(k) = std::sqrt(std::max(0.0, var(3 + k)));
    fit.a_extra_sd_cm_s2(k) = std::sqrt(std::max(0.0, var(6 + k)));
    fit.rms_cm(k) = std::sqrt(rss(k) / n);
  }
  fit.status = theta.allFinite() ? FitStatus::kOk : FitStatus::kSingular;
  return fit;
}

// ---------------------------------------------------------------------------------------

const char* ToString(AccelerationFit fit) {
  return fit == AccelerationFit::kDragModel ? "drag_model" : "polynomial";
}

bool FromString(const std::string& text, AccelerationFit* fit) {
  if (text == "drag_model") *fit = AccelerationFit::kDragModel;
  else if (text == "polynomial") *fit = AccelerationFit::kPolynomial;
  else return false;
  return true;
}

Violations FeatureOptions::Validate() const {
  Violations v;
  if (point < 2 || point > kMaxFitPoints) v.push_back("point: expected 2.." + std::to_string(kMaxFitPoints));
  if (window > point) v.push_back("window: expected <= point (" + std::to_string(point) + "): only points 1..point may be used");
  if (method == AccelerationFit::kPolynomial) {
    if (order < 2 || order > 5) v.push_back("order: expected 2..5");
    if (window < order + 2) v.push_back("window: expected >= order + 2 (" + std::to_string(order + 2) + ")");
  } else if (window < 5) {
    v.push_back("window: expected >= 5 for the drag_model fit");
  }
  if (!(model.k_drag_per_m >= 0.0) || !std::isfinite(model.k_drag_per_m)) v.push_back("k_drag_per_m: expected >= 0");
  if (!(model.gravity_m_s2 > 0.0) || !std::isfinite(model.gravity_m_s2)) v.push_back("gravity_m_s2: expected > 0");
  return v;
}

FitStatus ComputeFeatures(const WorldPoint* pts, int count, const FeatureOptions& o, PointFeatures* out,
                          DragFit* fit_out) noexcept {
  if (count < o.point || o.point < 2 || o.window > o.point || o.window < 3) return FitStatus::kTooFewPoints;
  if (FitStatus s = CheckPoints(pts, o.point); s != FitStatus::kOk) return s;
  const WorldPoint* w = pts + (o.point - o.window);
  const double t11 = pts[o.point - 1].t_ms;
  PointFeatures f;
  f.t11_ms = t11;
  f.points_used = o.window;
  Vector3d p11, v11, p2 = Pos(pts[1]);
  const bool p2_in_window = o.point - o.window <= 1;
  if (o.method == AccelerationFit::kDragModel) {
    const DragFit fit = FitDragModel(o.model, w, o.window, t11);
    if (fit_out != nullptr) *fit_out = fit;
    if (!fit.ok()) return fit.status;
    p11 = fit.state.p_cm;
    v11 = fit.state.v_cm_s;
    f.az11 = fit.a_extra_cm_s2.z();
    f.az11_sd = fit.a_extra_sd_cm_s2.z();
    f.fit_rms_cm = fit.rms_cm.norm();
    if (p2_in_window) p2 = Propagate(o.model, fit.state, pts[1].t_ms, fit.a_extra_cm_s2, true).p_cm;
  } else {
    PolyFit poly;
    if (!FitPolynomial(w, o.window, t11, o.order, &poly)) return FitStatus::kSingular;
    p11 = poly.p;
    v11 = poly.v;
    f.az11 = poly.a.z() - DragAcceleration(o.model, poly.v).z();
    f.az11_sd = poly.a_sd.z();
    f.fit_rms_cm = poly.rms.norm();
    // Point 2 stays as measured: a polynomial of higher order is poor at the window's end.
  }
  f.x2 = p2.x(), f.y2 = p2.y(), f.z2 = p2.z();
  f.x11 = p11.x(), f.y11 = p11.y(), f.z11 = p11.z();
  f.vx11 = v11.x(), f.vy11 = v11.y(), f.vz11 = v11.z();
  f.az_vy11 = v11.y() != 0.0 ? f.az11 / v11.y() : 0.0;
  if (!std::isfinite(f.az11) || !std::isfinite(f.az_vy11) || !v11.allFinite()) return FitStatus::kSingular;
  *out = f;
  return FitStatus::kOk;
}

// ---------------------------------------------------------------------------------------


Violations SpinOptions::Validate() const {
  Violations v;
  if (!(threshold_sigmas > 0.0) || !std::isfinite(threshold_sigmas)) v.push_back("threshold_sigmas: expected > 0");
  if (!(min_abs_cm_s2 >= 0.0) || !std::isfinite(min_abs_cm_s2)) v.push_back("min_abs_cm_s2: expected >= 0");
  if (min_points < 5 || min_points > kMaxFitPoints) v.push_back("min_points: expected 5.." + std::to_string(kMaxFitPoints));
  if (!(model.k_drag_per_m >= 0.0) || !std::isfinite(model.k_drag_per_m)) v.push_back("k_drag_per_m: expected >= 0");
  return v;
}

SpinResult ClassifySpin(const WorldPoint* pts, int count, const SpinOptions& o) noexcept {
  if (count < o.min_points || count < 5) {
    SpinResult r;
    r.points = count;
    return r;
  }
  const int n = std::min(count, kMaxFitPoints);
  return ClassifySpin(FitDragModel(o.model, pts, n, pts[n - 1].t_ms), o);
}

SpinResult ClassifySpin(const DragFit& fit, const SpinOptions& o) noexcept {
  SpinResult r;
  r.points = fit.points;
  r.fit = fit;
  r.status = fit.points < o.min_points ? FitStatus::kTooFewPoints : fit.status;
  if (r.status != FitStatus::kOk) return r;
  r.az_cm_s2 = fit.a_extra_cm_s2.z();
  r.az_sd_cm_s2 = fit.a_extra_sd_cm_s2.z();
  r.score = r.az_cm_s2 / std::max(r.az_sd_cm_s2, 1e-9);
  r.rms_cm = fit.rms_cm.norm();
  if (std::abs(r.score) >= o.threshold_sigmas && std::abs(r.az_cm_s2) >= o.min_abs_cm_s2)
    r.spin = r.az_cm_s2 < 0 ? SpinClass::kTop : SpinClass::kBack;
  return r;
}

}  // namespace spinstrike

// ---------------------------------------------------------------------------------------
// Segmenter

namespace spinstrike {

Violations SegmentOptions::Validate() const {
  Violations v;
  auto positive = [](double x) { return x > 0 && std::isfinite(x); };
  if (!positive(max_gap_ms)) v.push_back("max_gap_ms: expected > 0");
  if (!positive(gate_cm)) v.push_back("gate_cm: expected > 0");
  if (!(gate_cm_per_s >= 0) || !std::isfinite(gate_cm_per_s)) v.push_back("gate_cm_per_s: expected >= 0");
  if (!positive(max_speed_cm_s)) v.push_back("max_speed_cm_s: expected > 0");
  if (!positive(new_launch_dy_cm)) v.push_back("new_launch_dy_cm: expected > 0");
  if (min_points < 3) v.push_back("min_points: expected >= 3");
  if (max_points < min_points) v.push_back("max_points: expected >= min_points");
  if (!positive(ball_radius_cm)) v.push_back("ball_radius_cm: expected > 0");
  if (!positive(bounce_max_z_cm)) v.push_back("bounce_max_z_cm: expected > 0");
  return v;
}

int PreBounceCount(const WorldPoint* pts, int n, double bounce_max_z_cm) noexcept {
  for (int i = 1; i + 1 < n; ++i)
    if (pts[i].z_cm <= pts[i - 1].z_cm && pts[i].z_cm < pts[i + 1].z_cm && pts[i].z_cm < bounce_max_z_cm) return i;
  return n;
}

Segmenter::Segmenter(const SegmentOptions& options, double gravity_cm_s2) noexcept
    : o_(options), g_cm_s2_(gravity_cm_s2) {}

void Segmenter::Reset() noexcept {
  n_ = 0;
  pool_n_ = 0;
  close_pending_ = false;
  outliers_ = fragments_ = 0;
}

const WorldPoint& Segmenter::Recent(int back) const noexcept { return recent_[(n_ - 1 - back) & 3]; }

void Segmenter::Push(const WorldPoint& p) noexcept {
  recent_[n_ & 3] = p;
  ++n_;
}

void Segmenter::PopPool() noexcept {
  for (int i = 1; i < pool_n_; ++i) pool_[i - 1] = pool_[i];
  --pool_n_;
}

// Prediction from the last few points: mean velocity, corrected to the last point's time
// with gravity, plus the gravity arc.
bool Segmenter::Consistent(const WorldPoint& p) const noexcept {
  const WorldPoint& last = Recent(0);
  const double dt = MsToS(p.t_ms - last.t_ms);
  const Vector3d a(0, 0, -g_cm_s2_);
  Vector3d pred = Pos(last);
  if (n_ >= 2) {
    const WorldPoint& first = Recent(std::min(n_, 4) - 1);
    const double span = MsToS(last.t_ms - first.t_ms);
    const Vector3d v = (Pos(last) - Pos(first)) / span + a * (0.5 * span);
    pred += v * dt + 0.5 * a * dt * dt;
    // Through the table: reflect (a bounce between the frames; restitution ~0.9).
    if (pred.z() < o_.ball_radius_cm) pred.z() = o_.ball_radius_cm + 0.9 * (o_.ball_radius_cm - pred.z());
  }
  const double gate = n_ >= 2 ? o_.gate_cm + o_.gate_cm_per_s * MsToS(p.t_ms - last.t_ms)
                              : o_.max_speed_cm_s * dt + o_.gate_cm;
  return (Pos(p) - pred).norm() <= gate;
}

bool Segmenter::Triple(const WorldPoint& a, const WorldPoint& b, const WorldPoint& c) const noexcept {
  const double dab = MsToS(b.t_ms - a.t_ms), dbc = MsToS(c.t_ms - b.t_ms);
  if (!(dab > 0) || !(dbc > 0)) return false;
  const Vector3d v = (Pos(b) - Pos(a)) / dab;
  if (v.norm() > o_.max_speed_cm_s) return false;
  const Vector3d g(0, 0, -g_cm_s2_);
  const Vector3d pred = Pos(b) + (v + g * (0.5 * dab)) * dbc + 0.5 * g * dbc * dbc;
  return (Pos(c) - pred).norm() <= o_.gate_cm + o_.gate_cm_per_s * dbc;
}

void Segmenter::Close(Step* step) noexcept {
  if (n_ == 0) return;
  step->closed = true;
  step->closed_points = n_;
  if (n_ < o_.min_points) {
    ++fragments_;
    outliers_ += n_;
  }
  n_ = 0;
}

// Starts a track from three consistent pool points ending with the newest. While a track
// is active, only a new launch (this far back toward the launcher) replaces it; otherwise
// the active ball is re-acquired after the gating lost it (a bounce or a dropout it did
// not predict well), if it could have got there.
void Segmenter::TryStart(Step* step) noexcept {
  const int m = pool_n_;
  if (m < 3) return;
  const Candidate c = pool_[m - 1];
  for (int j = m - 1; j-- > 1;) {
    for (int i = j; i-- > 0;) {
      const Candidate a = pool_[i], b = pool_[j];
      if (!Triple(a.p, b.p, c.p)) continue;
      if (n_ > 0 && !(a.p.y_cm > Recent(0).y_cm + o_.new_launch_dy_cm)) {
        const WorldPoint& last = Recent(0);
        const double dt = MsToS(a.p.t_ms - last.t_ms);
        if (!(dt > 0) || (Pos(a.p) - Pos(last)).norm() > o_.max_speed_cm_s * dt + o_.gate_cm) continue;
      } else {
        Close(step);
        step->started = true;
      }
      outliers_ += m - 3;
      pool_n_ = 0;
      const Candidate joined[3] = {a, b, c};
      step->count = 3;
      for (int k = 0; k < 3; ++k) {
        step->points[k] = joined[k].p;
        step->ids[k] = joined[k].id;
        Push(joined[k].p);
      }
      return;
    }
  }
}

Segmenter::Step Segmenter::Add(const WorldPoint& p, bool valid, long long id) noexcept {
  Step step;
  if (close_pending_) {
    close_pending_ = false;
    Close(&step);
  }
  // Expire pool points older than the gap: they joined nothing.
  while (pool_n_ > 0 && p.t_ms - pool_[0].p.t_ms > o_.max_gap_ms) {
    PopPool();
    ++outliers_;
  }
  if (n_ > 0 && p.t_ms - Recent(0).t_ms > o_.max_gap_ms) Close(&step);
  if (!valid) return step;
  if (n_ > 0 && Consistent(p)) {
    Push(p);
    step.count = 1;
    step.points[0] = p;
    step.ids[0] = id;
    if (n_ >= o_.max_points) close_pending_ = true;
    return step;
  }
  step.rejected = n_ > 0;
  if (pool_n_ == kPoolSize) {
    PopPool();
    ++outliers_;
  }
  pool_[pool_n_++] = {p, id};
  TryStart(&step);
  if (step.count > 0) step.rejected = false;
  return step;
}

Segmenter::Step Segmenter::Finish() noexcept {
  Step step;
  close_pending_ = false;
  Close(&step);
  outliers_ += pool_n_;
  pool_n_ = 0;
  return step;
}

}  // namespace spinstrike

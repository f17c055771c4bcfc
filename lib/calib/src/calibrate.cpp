// The calibration pipeline: mono initialisation, pair consistency checks (swapped pairs,
// reversed corner orders, an exchanged rig), the joint refinement, outlier views,
// uncertainty (covariance, cross-validation) and the stereo.yml values.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <sstream>
#include <thread>

#include "model.hpp"
#include "refine.hpp"
#include "spinstrike/calib.hpp"

namespace spinstrike::calib {

using internal::Pose;
using internal::RigParams;
using internal::RigSigmas;

Violations CalibrationOptions::Validate() const {
  Violations v;
  if (!(robust_scale_px > 0.0)) v.push_back("robust_scale_px: expected > 0 px");
  if (!(outlier_k > 0.0)) v.push_back("outlier_k: expected > 0");
  if (min_views < 3) v.push_back("min_views: expected >= 3 views");
  if (max_iterations < 1) v.push_back("max_iterations: expected >= 1");
  if (threads < 0) v.push_back("threads: expected >= 0");
  return v;
}

namespace {

cv::Matx33d Rot(const double* aa) {
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(aa[0], aa[1], aa[2]), R);
  return R;
}
cv::Vec3d Trans(const Pose& p) { return {p[3], p[4], p[5]}; }
Pose MakePose(const cv::Matx33d& R, const cv::Vec3d& t) {
  cv::Vec3d r;
  cv::Rodrigues(R, r);
  return {r[0], r[1], r[2], t[0], t[1], t[2]};
}
double AngleDeg(const cv::Matx33d& A, const cv::Matx33d& B) {
  cv::Vec3d r;
  cv::Rodrigues(A * B.t(), r);
  return RadToDeg(cv::norm(r));
}
double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Mono {
  cv::Matx33d K;
  std::vector<double> D;
  std::vector<Pose> poses;
  double rms = 0.0;
};

Result<Mono> CalibrateMono(const std::vector<std::vector<cv::Point2f>>& points, const std::vector<cv::Point3f>& object,
                           cv::Size size, DistortionModel model, const char* which) {
  const int n = DistortionCount(model);
  std::vector<std::vector<cv::Point3f>> objects(points.size(), object);
  cv::Mat K, D = cv::Mat::zeros(1, n, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  const int flags = model == DistortionModel::kRational ? cv::CALIB_RATIONAL_MODEL : 0;
  Mono mono;
  try {
    mono.rms = cv::calibrateCamera(objects, points, size, K, D, rvecs, tvecs, flags);
  } catch (const cv::Exception& e) {
    return Error{std::string(which) + " camera: cv::calibrateCamera failed: " + e.msg};
  }
  D = D.reshape(1, 1);
  // OpenCV may hand back a longer vector (e.g. 14 for the rational model) whose extra
  // terms were held at zero by the flags; anything else would be a different model.
  if (D.cols > n && cv::countNonZero(D.colRange(n, D.cols) != 0.0) == 0) D = D.colRange(0, n).clone();
  if (D.cols != n)  // never let a stage silently change the model
    return Error{std::string(which) + " camera: initialisation returned " + std::to_string(D.cols) +
                 " distortion coefficients, expected " + std::to_string(n)};
  mono.K = cv::Matx33d(K);
  mono.D.assign(D.ptr<double>(), D.ptr<double>() + n);
  for (size_t i = 0; i < rvecs.size(); ++i) {
    const cv::Vec3d r(rvecs[i]), t(tvecs[i]);
    mono.poses.push_back({r[0], r[1], r[2], t[0], t[1], t[2]});
  }
  if (!std::isfinite(mono.rms)) return Error{std::string(which) + " camera: initialisation diverged"};
  return mono;
}

Pose SolvePose(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& corners, const cv::Matx33d& K,
               const std::vector<double>& D) {
  cv::Vec3d r, t;
  cv::solvePnP(object, corners, K, D, r, t, false, cv::SOLVEPNP_ITERATIVE);
  return {r[0], r[1], r[2], t[0], t[1], t[2]};
}

// Index maps of the grid symmetries a detector may return: corner k of the new order is
// corner map[k] of the old one. Rectangular boards: 180 deg; square boards: 90, 180, 270.
std::vector<std::vector<int>> GridRotations(int cols, int rows) {
  std::vector<std::vector<int>> maps;
  const int n = cols * rows;
  std::vector<int> rot180(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) rot180[static_cast<size_t>(k)] = n - 1 - k;
  if (cols == rows) {
    std::vector<int> rot90(static_cast<size_t>(n)), rot270(static_cast<size_t>(n));
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        rot90[static_cast<size_t>(r * cols + c)] = c * cols + (cols - 1 - r);
        rot270[static_cast<size_t>(r * cols + c)] = (rows - 1 - c) * cols + r;
      }
    maps.push_back(rot90);
    maps.push_back(rot180);
    maps.push_back(rot270);
  } else {
    maps.push_back(rot180);
  }
  return maps;
}

std::vector<cv::Point2f> Reordered(const std::vector<cv::Point2f>& c, const std::vector<int>& map) {
  std::vector<cv::Point2f> out(c.size());
  for (size_t k = 0; k < c.size(); ++k) out[k] = c[static_cast<size_t>(map[k])];
  return out;
}

struct Relative {
  cv::Matx33d R;
  cv::Vec3d T;
};
Relative RelativeOf(const Pose& left, const Pose& right) {
  const cv::Matx33d Rl = Rot(left.data()), Rr = Rot(right.data());
  const cv::Matx33d R = Rr * Rl.t();
  return {R, Trans(right) - R * Trans(left)};
}
bool Consistent(const Relative& a, const Relative& ref) {
  const double baseline = cv::norm(ref.T);
  return AngleDeg(a.R, ref.R) < 5.0 && cv::norm(a.T - ref.T) < 0.25 * baseline;
}

// The relative pose most views agree with (consensus over the views' own estimates),
// averaged over those views.
Relative Consensus(const std::vector<Relative>& rel, std::vector<bool>* agree) {
  size_t best = 0;
  int best_count = -1;
  for (size_t i = 0; i < rel.size(); ++i) {
    int count = 0;
    for (const auto& r : rel) count += Consistent(r, rel[i]) ? 1 : 0;
    if (count > best_count) best_count = count, best = i;
  }
  agree->assign(rel.size(), false);
  cv::Vec3d rsum(0, 0, 0), tsum(0, 0, 0);
  int n = 0;
  for (size_t i = 0; i < rel.size(); ++i) {
    if (!Consistent(rel[i], rel[best])) continue;
    (*agree)[i] = true;
    cv::Vec3d r;
    cv::Rodrigues(rel[i].R * rel[best].R.t(), r);
    rsum += r;
    tsum += rel[i].T;
    ++n;
  }
  cv::Matx33d dR;
  cv::Rodrigues(rsum / n, dR);
  return {dR * rel[best].R, tsum / n};
}

double Rms(const std::vector<cv::Point2d>& e) {
  double s = 0.0;
  for (const auto& p : e) s += p.dot(p);
  return e.empty() ? 0.0 : std::sqrt(s / static_cast<double>(e.size()));
}

RigParams Subset(const RigParams& p, const std::vector<size_t>& keep) {
  RigParams s = p;
  s.left_from_board.clear();
  for (size_t i : keep) s.left_from_board.push_back(p.left_from_board[i]);
  return s;
}

template <typename T>
std::vector<T> Pick(const std::vector<T>& v, const std::vector<size_t>& keep) {
  std::vector<T> out;
  for (size_t i : keep) out.push_back(v[i]);
  return out;
}

cv::Mat ToK(const std::array<double, 4>& in) {
  return (cv::Mat_<double>(3, 3) << in[0], 0, in[2], 0, in[1], in[3], 0, 0, 1);
}
cv::Mat ToRow(const std::vector<double>& v) {
  cv::Mat m(1, static_cast<int>(v.size()), CV_64F);
  for (size_t i = 0; i < v.size(); ++i) m.at<double>(0, static_cast<int>(i)) = v[i];
  return m;
}

Spread SpreadOf(const std::vector<double>& values, bool jackknife) {
  Spread s;
  if (values.size() < 2) return s;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  s.range = *hi - *lo;
  const double n = static_cast<double>(values.size());
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double ss = 0.0;
  for (double v : values) ss += (v - mean) * (v - mean);
  s.sd = jackknife ? std::sqrt((n - 1.0) / n * ss) : 0.5 * s.range;
  return s;
}

}  // namespace

Result<CalibrationSummary> CalibrateStereo(const std::vector<StereoView>& input_views, const Board& board,
                                           cv::Size image_size, const CalibrationOptions& options) {
  if (Violations v = board.Validate(); !v.empty()) return ViolationError("board", v);
  if (Violations v = options.Validate(); !v.empty()) return ViolationError("calibration", v);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<cv::Point3f> object = board.ObjectPoints();
  const size_t n_corners = object.size();
  if (static_cast<int>(input_views.size()) < options.min_views)
    return Error{"only " + std::to_string(input_views.size()) + " usable pairs (board found in both images); at least " +
                 std::to_string(options.min_views) + " are needed"};
  for (const auto& v : input_views)
    if (v.left.size() != n_corners || v.right.size() != n_corners)
      return Error{v.name + ": expected " + std::to_string(n_corners) + " corners in each image"};
  const int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());

  CalibrationSummary summary;
  std::vector<StereoView> views = input_views;
  summary.views.resize(views.size());
  for (size_t i = 0; i < views.size(); ++i) summary.views[i].name = views[i].name;

  auto mono_all = [&](std::vector<Mono>* mono) -> Status {
    std::vector<std::vector<cv::Point2f>> l, r;
    for (const auto& v : views) l.push_back(v.left), r.push_back(v.right);
    auto ml = CalibrateMono(l, object, image_size, options.model, "left");
    if (!ml) return ml.error();
    auto mr = CalibrateMono(r, object, image_size, options.model, "right");
    if (!mr) return mr.error();
    *mono = {*ml, *mr};
    return {};
  };
  std::vector<Mono> mono;
  if (auto s = mono_all(&mono); !s) return s.error();

  // Pair consistency: each view's own left->right pose against the consensus.
  std::vector<Relative> rel;
  for (size_t i = 0; i < views.size(); ++i) rel.push_back(RelativeOf(mono[0].poses[i], mono[1].poses[i]));
  std::vector<bool> agree;
  Relative ref = Consensus(rel, &agree);
  std::vector<bool> suspect(views.size(), false);
  bool swapped_any = false;
  const auto rotations = GridRotations(board.cols, board.rows);
  for (size_t i = 0; i < views.size(); ++i) {
    if (agree[i]) continue;
    StereoView& v = views[i];
    bool fixed = false;
    for (int swap = 0; swap < 2 && !fixed; ++swap) {
      std::vector<cv::Point2f> l = swap ? v.right : v.left, r = swap ? v.left : v.right;
      for (size_t m = 0; m <= rotations.size() && !fixed; ++m) {
        if (swap == 0 && m == 0) continue;  // the order as detected is already known to disagree
        const std::vector<cv::Point2f> rr = m == 0 ? r : Reordered(r, rotations[m - 1]);
        const Pose pl = SolvePose(object, l, mono[0].K, mono[0].D);
        const Pose pr = SolvePose(object, rr, mono[1].K, mono[1].D);
        if (!Consistent(RelativeOf(pl, pr), ref)) continue;
        fixed = true;
        std::string note;
        if (swap) note = "left/right images exchanged: swapped back";
        if (m) note += std::string(note.empty() ? "" : "; ") + "right corners in a rotated order (" +
                       (rotations.size() == 1 ? "reversed" : std::to_string(90 * int(m)) + " deg") +
                       "): reordered to match the left image";
        summary.views[i].note = note;
        summary.warnings.push_back(v.name + ": " + note);
        v.left = l;
        v.right = rr;
        swapped_any = swapped_any || swap;
      }
    }
    if (!fixed) {
      suspect[i] = true;
      summary.views[i].note = "stereo pose disagrees with the other views (not a swap or reordering)";
    }
  }
  // An exchanged rig: by our convention the left camera is on the left, so the right
  // camera's centre (-R^T T in left-camera coordinates) has x > 0.
  const cv::Vec3d centre = -(ref.R.t() * ref.T);
  if (centre[0] < 0.0) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "the right camera's centre is at x = " << centre[0]
        << " (square units: cm) in the left camera's frame, i.e. to its left: the left and right images look "
           "exchanged for the whole set (swap --left and --right, or the list's order)";
    return Error{msg.str()};
  }
  if (swapped_any)
    if (auto s = mono_all(&mono); !s) return s.error();  // the swapped images spoiled the first init
  summary.mono_rms_left_px = mono[0].rms;
  summary.mono_rms_right_px = mono[1].rms;

  RigParams all;
  for (int c = 0; c < 2; ++c) {
    all.intr[c] = {mono[c].K(0, 0), mono[c].K(1, 1), mono[c].K(0, 2), mono[c].K(1, 2)};
    all.dist[c] = mono[c].D;
  }
  all.right_from_left = MakePose(ref.R, ref.T);
  all.left_from_board = mono[0].poses;

  internal::RefineSettings settings;
  settings.loss = options.loss;
  settings.robust_scale_px = options.robust_scale_px;
  settings.max_iterations = options.max_iterations;
  settings.threads = threads;

  std::vector<size_t> used;
  for (size_t i = 0; i < views.size(); ++i)
    if (!suspect[i] || options.keep_outliers) used.push_back(i);
  auto fit = [&](const std::vector<size_t>& keep, RigParams& params, bool covariance, RigSigmas* sigmas) {
    internal::RefineSettings s = settings;
    s.covariance = covariance;
    return internal::RefineRig(Pick(views, keep), object, params, s, sigmas);
  };
  RigParams params = Subset(all, used);
  auto first = fit(used, params, false, nullptr);
  summary.linear_solver = first.linear_solver;
  for (size_t k = 0; k < used.size(); ++k) all.left_from_board[used[k]] = params.left_from_board[k];

  // Per-view RMS of every view (also the ones left out) under the current rig.
  auto view_rms = [&](const RigParams& rig_all) {
    for (size_t i = 0; i < views.size(); ++i) {
      RigParams p = rig_all;
      if (std::find(used.begin(), used.end(), i) == used.end())  // a view not in the fit: its own pose
        p.left_from_board[i] = SolvePose(object, views[i].left, ToK(p.intr[0]), p.dist[0]);
      std::vector<cv::Point2d> l, r;
      internal::ViewResiduals(views[i], object, p, i, &l, &r);
      auto& vr = summary.views[i];
      vr.rms_left_px = Rms(l);
      vr.rms_right_px = Rms(r);
      vr.rms_px = std::sqrt(0.5 * (vr.rms_left_px * vr.rms_left_px + vr.rms_right_px * vr.rms_right_px));
    }
  };
  auto copy_shared = [](const RigParams& from, RigParams& to) {
    for (int c = 0; c < 2; ++c) to.intr[c] = from.intr[c], to.dist[c] = from.dist[c];
    to.right_from_left = from.right_from_left;
  };
  copy_shared(params, all);
  view_rms(all);

  // Outlier views: robust threshold over the views in the fit.
  std::vector<double> rms_used;
  for (size_t i : used) rms_used.push_back(summary.views[i].rms_px);
  const double med = Median(rms_used);
  std::vector<double> dev;
  for (double r : rms_used) dev.push_back(std::abs(r - med));
  const double mad = Median(dev);
  summary.outlier_threshold_px = std::max(med + options.outlier_k * 1.4826 * mad, 1.5 * med);
  std::vector<size_t> kept;
  for (size_t i = 0; i < views.size(); ++i) {
    auto& vr = summary.views[i];
    vr.outlier = suspect[i] || vr.rms_px > summary.outlier_threshold_px;
    vr.dropped = vr.outlier && !options.keep_outliers;
    if (!vr.dropped) kept.push_back(i);
  }
  if (static_cast<int>(kept.size()) < options.min_views)
    return Error{"only " + std::to_string(kept.size()) + " pairs left after dropping outlier views; at least " +
                 std::to_string(options.min_views) + " are needed"};

  used = kept;
  params = Subset(all, used);
  RigSigmas sigmas;
  auto final_fit = fit(used, params, options.covariance, &sigmas);
  if (!std::isfinite(final_fit.cost) || final_fit.iterations == 0)
    return Error{"joint refinement failed: " + final_fit.message};
  summary.iterations = final_fit.iterations + first.iterations;
  for (size_t k = 0; k < used.size(); ++k) all.left_from_board[used[k]] = params.left_from_board[k];
  copy_shared(params, all);
  view_rms(all);
  summary.views_used = static_cast<int>(used.size());

  double sum_l = 0.0, sum_r = 0.0;
  for (size_t k = 0; k < used.size(); ++k) {
    std::vector<cv::Point2d> l, r;
    internal::ViewResiduals(views[used[k]], object, params, k, &l, &r);
    for (const auto& e : l) sum_l += e.dot(e);
    for (const auto& e : r) sum_r += e.dot(e);
    summary.residuals_left.insert(summary.residuals_left.end(), l.begin(), l.end());
    summary.residuals_right.insert(summary.residuals_right.end(), r.begin(), r.end());
  }
  const double n_pts = static_cast<double>(used.size() * n_corners);
  summary.rms_left_px = std::sqrt(sum_l / n_pts);
  summary.rms_right_px = std::sqrt(sum_r / n_pts);

  StereoCalibration& cal = summary.calibration;
  cal.image_width = image_size.width;
  cal.image_height = image_size.height;
  cal.K1 = ToK(params.intr[0]);
  cal.K2 = ToK(params.intr[1]);
  cal.D1 = ToRow(params.dist[0]);
  cal.D2 = ToRow(params.dist[1]);
  cal.R = cv::Mat(Rot(params.right_from_left.data()));
  cal.T = (cv::Mat_<double>(3, 1) << params.right_from_left[3], params.right_from_left[4], params.right_from_left[5]);
  cal.rms_px = std::sqrt((sum_l + sum_r) / (2.0 * n_pts));
  cal.R_world = cv::Mat::eye(3, 3, CV_64F);
  cal.t_world_cm = cv::Mat::zeros(3, 1, CV_64F);
  CompleteStereoCalibration(cal);
  summary.baseline_cm = cv::norm(cal.T);
  if (sigmas.ok) {
    auto ksd = [](const std::array<double, 4>& s) {
      return cv::Mat((cv::Mat_<double>(3, 3) << s[0], 0, s[2], 0, s[1], s[3], 0, 0, 0));
    };
    cal.K1_sd = ksd(sigmas.intr[0]);
    cal.K2_sd = ksd(sigmas.intr[1]);
    cal.D1_sd = ToRow(sigmas.dist[0]);
    cal.D2_sd = ToRow(sigmas.dist[1]);
    const auto& s = sigmas.right_from_left;
    cal.rvec_sd_deg = (cv::Mat_<double>(3, 1) << RadToDeg(s[0]), RadToDeg(s[1]), RadToDeg(s[2]));
    cal.T_sd_cm = (cv::Mat_<double>(3, 1) << s[3], s[4], s[5]);
    // sd of |T| to first order (the translation's cross terms are ignored).
    double v = 0.0;
    for (int k = 0; k < 3; ++k) v += std::pow(cal.T.at<double>(k) / summary.baseline_cm * s[3 + k], 2);
    summary.baseline_sd_cm = std::sqrt(v);
  }

  // Rectified row error of the corners in the fit.
  {
    std::vector<cv::Point2f> l, r, lu, ru;
    for (size_t i : used) l.insert(l.end(), views[i].left.begin(), views[i].left.end()),
                          r.insert(r.end(), views[i].right.begin(), views[i].right.end());
    cv::undistortPoints(l, lu, cal.K1, cal.D1, cal.R1, cal.P1);
    cv::undistortPoints(r, ru, cal.K2, cal.D2, cal.R2, cal.P2);
    double s = 0.0;
    for (size_t k = 0; k < lu.size(); ++k) s += std::abs(lu[k].y - ru[k].y);
    summary.rectified_row_error_px = s / static_cast<double>(lu.size());
  }

  // Cross-validation: refits without some views, from the final solution.
  if (options.cross_validate && used.size() >= 4) {
    std::vector<std::vector<size_t>> subsets;
    const bool loo = static_cast<int>(used.size()) <= options.max_leave_one_out;
    if (loo) {
      for (size_t k = 0; k < used.size(); ++k) {
        std::vector<size_t> s;
        for (size_t j = 0; j < used.size(); ++j)
          if (j != k) s.push_back(j);
        subsets.push_back(s);
      }
      summary.cross_validation = "leave-one-out (" + std::to_string(subsets.size()) + " refits)";
    } else {
      subsets.resize(2);
      for (size_t j = 0; j < used.size(); ++j) subsets[j % 2].push_back(j);
      summary.cross_validation = "odd/even halves (2 refits)";
    }
    std::vector<double> fxl, fyl, fxr, fyr, base, rot;
    const cv::Matx33d R_full = Rot(params.right_from_left.data());
    // The refits in parallel (each solve single-threaded: deterministic), in subset order.
    std::vector<RigParams> refits(subsets.size());
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t i; (i = next++) < subsets.size();) {
        RigParams p = Subset(params, subsets[i]);
        std::vector<size_t> views_idx;
        for (size_t j : subsets[i]) views_idx.push_back(used[j]);
        fit(views_idx, p, false, nullptr);
        refits[i] = std::move(p);
      }
    };
    std::vector<std::thread> workers;
    for (int t = 0; t < std::clamp(threads, 1, static_cast<int>(subsets.size())); ++t) workers.emplace_back(work);
    for (std::thread& w : workers) w.join();
    for (const RigParams& p : refits) {
      fxl.push_back(p.intr[0][0]), fyl.push_back(p.intr[0][1]);
      fxr.push_back(p.intr[1][0]), fyr.push_back(p.intr[1][1]);
      base.push_back(std::sqrt(p.right_from_left[3] * p.right_from_left[3] + p.right_from_left[4] * p.right_from_left[4] +
                               p.right_from_left[5] * p.right_from_left[5]));
      rot.push_back(AngleDeg(Rot(p.right_from_left.data()), R_full));
    }
    summary.fx_left = SpreadOf(fxl, loo);
    summary.fy_left = SpreadOf(fyl, loo);
    summary.fx_right = SpreadOf(fxr, loo);
    summary.fy_right = SpreadOf(fyr, loo);
    summary.baseline = SpreadOf(base, loo);
    // Rotation: angles to the full fit; range = the largest, sd from their spread.
    summary.rotation_deg.range = *std::max_element(rot.begin(), rot.end());
    double ss = 0.0;
    for (double a : rot) ss += a * a;
    const double n = static_cast<double>(rot.size());
    summary.rotation_deg.sd = loo ? std::sqrt((n - 1.0) / n * ss) : 0.5 * summary.rotation_deg.range;
  }

  // When a small RMS deceives: thresholds in docs/calibration.md.
  auto pct = [](double sd, double value) { return 100.0 * sd / std::abs(value); };
  auto fmt = [](double v, int d) {
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(d);
    o << v;
    return o.str();
  };
  if (sigmas.ok) {
    for (int c = 0; c < 2; ++c)
      for (int k = 0; k < 2; ++k) {
        const double p = pct(sigmas.intr[c][k], params.intr[c][k]);
        if (p > 0.5)
          summary.warnings.push_back(std::string("RMS ") + fmt(cal.rms_px, 3) + " px but " + (c ? "right " : "left ") +
                                     (k ? "fy" : "fx") + " is only known to +-" + fmt(p, 2) +
                                     " % (1 sd): add views with the board tilted and near the image corners");
      }
    if (pct(summary.baseline_sd_cm, summary.baseline_cm) > 1.0)
      summary.warnings.push_back("RMS " + fmt(cal.rms_px, 3) + " px but the baseline is only known to +-" +
                                 fmt(pct(summary.baseline_sd_cm, summary.baseline_cm), 2) + " % (1 sd)");
    if (!summary.cross_validation.empty() && summary.fx_left.sd > 3.0 * sigmas.intr[0][0] + 0.05)
      summary.warnings.push_back("cross-validation moves left fx by " + fmt(summary.fx_left.sd, 2) +
                                 " px (sd), more than 3x the covariance sd " + fmt(sigmas.intr[0][0], 2) +
                                 " px: views disagree beyond the noise (model or detection problem)");
  }
  if (sigmas.ok && sigmas.truncated)
    summary.warnings.push_back("the fit is nearly degenerate (typical of the rational model): sd's come from a "
                               "pseudo-inverse and understate the uncertainty of the undetermined directions");
  if (options.covariance && !sigmas.ok)
    summary.warnings.push_back("covariance unavailable (the problem is rank deficient): no sd's written");
  const double redundancy = 1.0 - (2.0 * 9.0 + 6.0 + 6.0 * used.size()) / (4.0 * n_pts);
  if (redundancy < 0.5) summary.warnings.push_back("few corners per parameter: the RMS underestimates the true error");
  for (size_t i = 0; i < views.size(); ++i)
    if (summary.views[i].outlier)
      summary.warnings.push_back(views[i].name + ": outlier view (RMS " + fmt(summary.views[i].rms_px, 3) +
                                 " px > threshold " + fmt(summary.outlier_threshold_px, 3) + " px)" +
                                 (summary.views[i].dropped ? ", dropped" : ", kept (--keep-outliers)"));
  summary.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

std::string CalibrationSummary::BriefReport() const {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(4);
  o << "stereo RMS " << calibration.rms_px << " px (left " << rms_left_px << ", right " << rms_right_px << "), "
    << views_used << "/" << views.size() << " views, |T| " << baseline_cm << " cm";
  return o.str();
}

std::string CalibrationSummary::FullReport() const {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(4);
  o << BriefReport() << "\n";
  const auto& c = calibration;
  auto sd = [](const cv::Mat& m, int r, int col) { return m.empty() ? NAN : m.at<double>(r, col); };
  o << "left  fx " << c.K1.at<double>(0, 0) << " +- " << sd(c.K1_sd, 0, 0) << "  fy " << c.K1.at<double>(1, 1)
    << " +- " << sd(c.K1_sd, 1, 1) << "  cx " << c.K1.at<double>(0, 2) << "  cy " << c.K1.at<double>(1, 2) << "\n";
  o << "right fx " << c.K2.at<double>(0, 0) << " +- " << sd(c.K2_sd, 0, 0) << "  fy " << c.K2.at<double>(1, 1)
    << " +- " << sd(c.K2_sd, 1, 1) << "  cx " << c.K2.at<double>(0, 2) << "  cy " << c.K2.at<double>(1, 2) << "\n";
  o << "T (cm) " << c.T.at<double>(0) << " " << c.T.at<double>(1) << " " << c.T.at<double>(2) << "  |T| "
    << baseline_cm << " +- " << baseline_sd_cm << "\n";
  o << "mono RMS (cv::calibrateCamera) left " << mono_rms_left_px << ", right " << mono_rms_right_px
    << "; rectified row error " << rectified_row_error_px << " px\n";
  if (!cross_validation.empty())
    o << cross_validation << " spreads (range / sd): fx_left " << fx_left.range << " / " << fx_left.sd << " px, fy_left "
      << fy_left.range << " / " << fy_left.sd << " px, fx_right " << fx_right.range << " / " << fx_right.sd
      << " px, baseline " << baseline.range << " / " << baseline.sd << " cm, rotation " << rotation_deg.range << " / "
      << rotation_deg.sd << " deg\n";
  int flagged = 0;
  for (const auto& v : views) flagged += v.outlier ? 1 : 0;
  o << "outlier threshold " << outlier_threshold_px << " px, flagged " << flagged << "\n";
  for (const auto& w : warnings) o << "warning: " << w << "\n";
  return o.str();
}

cv::Point2d ProjectPoint(const cv::Matx33d& K, const std::vector<double>& distortion, const cv::Point3d& p_cam) {
  const double intr[4] = {K(0, 0), K(1, 1), K(0, 2), K(1, 2)};
  const double p[3] = {p_cam.x, p_cam.y, p_cam.z};
  double uv[2];
  internal::ProjectCam(intr, distortion.data(), static_cast<int>(distortion.size()), p, uv);
  return {uv[0], uv[1]};
}

double StereoRms(const StereoCalibration& calib, const Board& board, const std::vector<StereoView>& views,
                 const std::vector<cv::Vec3d>& rvecs_left, const std::vector<cv::Vec3d>& tvecs_left) {
  const auto object = board.ObjectPoints();
  RigParams p;
  const cv::Mat K[2] = {calib.K1, calib.K2};
  const cv::Mat D[2] = {calib.D1.reshape(1, 1), calib.D2.reshape(1, 1)};
  for (int c = 0; c < 2; ++c) {
    p.intr[c] = {K[c].at<double>(0, 0), K[c].at<double>(1, 1), K[c].at<double>(0, 2), K[c].at<double>(1, 2)};
    p.dist[c].assign(D[c].ptr<double>(), D[c].ptr<double>() + D[c].cols);
  }
  p.right_from_left = MakePose(cv::Matx33d(calib.R), cv::Vec3d(calib.T.reshape(1, 3)));
  for (size_t i = 0; i < views.size(); ++i)
    p.left_from_board.push_back({rvecs_left[i][0], rvecs_left[i][1], rvecs_left[i][2], tvecs_left[i][0],
                                 tvecs_left[i][1], tvecs_left[i][2]});
  double s = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    std::vector<cv::Point2d> l, r;
    internal::ViewResiduals(views[i], object, p, i, &l, &r);
    for (const auto& e : l) s += e.dot(e);
    for (const auto& e : r) s += e.dot(e);
    n += l.size() + r.size();
  }
  return n ? std::sqrt(s / static_cast<double>(n)) : 0.0;
}

}  // namespace spinstrike::calib

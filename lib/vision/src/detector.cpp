#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "spinstrike/vision.hpp"

namespace spinstrike {
namespace vision_detail {

// Shape of a blob, modelled as a disc swept along a segment (a "stadium").
struct StadiumFit {
  double k = 0.0;          // half length over radius
  double radius = 0.0;
  double half_length = 0.0;
  double cos_a = 1.0, sin_a = 0.0;  // axis direction
};

}  // namespace vision_detail
namespace {

using vision_detail::StadiumFit;

// Second moments of a disc of radius r swept along a segment of half length h = k r
// (a "stadium"), divided by r^2: across the segment (f_across) and along it (f_along).
double StadiumAcross(double k) { return (4.0 * k / 3.0 + kPi / 4.0) / (kPi + 4.0 * k); }
double StadiumAlong(double k) {
  return (4.0 * k * k * k / 3.0 + kPi * k * k + 8.0 * k / 3.0 + kPi / 4.0) / (kPi + 4.0 * k);
}

// Stadium of a uniform blob from its area and central second moments: the ratio of the
// moments gives k, the area A = r^2 (pi + 4k) the radius.

StadiumFit FitStadium(double area, double cxx, double cyy, double cxy) {
  StadiumFit f;
  const double mean = 0.5 * (cxx + cyy);
  const double diff = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  const double l_major = mean + diff, l_minor = std::max(mean - diff, 1e-9);
  const double angle = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
  f.cos_a = std::cos(angle);
  f.sin_a = std::sin(angle);
  const double ratio = l_major / l_minor;
  // StadiumAlong/StadiumAcross rises monotonically from 1 at k = 0.
  double lo = 0.0, hi = 40.0;
  if (ratio <= 1.0) {
    hi = 0.0;
  } else {
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (StadiumAlong(mid) / StadiumAcross(mid) < ratio ? lo : hi) = mid;
    }
  }
  f.k = 0.5 * (lo + hi);
  f.radius = std::sqrt(std::max(area, 0.0) / (kPi + 4.0 * f.k));
  f.half_length = f.k * f.radius;
  return f;
}

// Angular sector (of kSectors) of an offset from a blob's centre, for the local background.
// A polynomial atan2 (error < 0.005 rad): the sectors are 30 degrees wide.
constexpr int kSectors = 12;
constexpr int kRingCapacity = 4096;  // background ring pixels kept per blob
inline int Sector(double dx, double dy) {
  const double ax = std::abs(dx), ay = std::abs(dy);
  if (ax + ay < 1e-12) return 0;
  const double z = std::min(ax, ay) / std::max(ax, ay);
  double a = z * (0.25 * kPi + 0.273 * (1.0 - z));  // atan(z) on [0, 1]
  if (ay > ax) a = 0.5 * kPi - a;
  if (dx < 0) a = kPi - a;
  if (dy < 0) a = 2.0 * kPi - a;
  const int k = static_cast<int>(a * (kSectors / (2.0 * kPi)));
  return std::clamp(k, 0, kSectors - 1);
}

// Weighted first and second moments of pixel offsets (dx, dy) from a reference point.
struct WeightedMoments {
  double sw = 0, swx = 0, swy = 0, swxx = 0, swyy = 0, swxy = 0;
  void Add(double w, double dx, double dy) {
    sw += w;
    swx += w * dx;
    swy += w * dy;
    swxx += w * dx * dx;
    swyy += w * dy * dy;
    swxy += w * dx * dy;
  }
};

}  // namespace

void vision_detail::DifferenceMaskRun(const std::uint8_t* f, const std::uint8_t* b, const std::uint8_t* limit,
                                      std::uint8_t* mask, int n, int g128) noexcept {
  int i = 0;
#if CV_SIMD128
  const cv::v_uint16x8 vg = cv::v_setall_u16(static_cast<ushort>(g128)), round = cv::v_setall_u16(64);
  const cv::v_uint8x16 v250 = cv::v_setall_u8(250), v255 = cv::v_setall_u8(255), one = cv::v_setall_u8(1);
  for (; i + 16 <= n; i += 16) {
    cv::v_uint8x16 fc[3], bc[3];
    cv::v_load_deinterleave(f + 3 * i, fc[0], fc[1], fc[2]);
    cv::v_load_deinterleave(b + 3 * i, bc[0], bc[1], bc[2]);
    cv::v_uint8x16 d = cv::v_setzero_u8();
    for (int c = 0; c < 3; ++c) {
      cv::v_uint16x8 low, high;
      cv::v_expand(cv::v_min(bc[c], v250), low, high);
      low = cv::v_shr<7>(low * vg + round);  // <= 250 x 256 + 64: no overflow
      high = cv::v_shr<7>(high * vg + round);
      const cv::v_uint8x16 expected = cv::v_pack(low, high);  // saturates at 255
      const cv::v_uint8x16 lo = cv::v_min(expected, v250);
      const cv::v_uint8x16 hi = cv::v_select(bc[c] >= v250, v255, expected);
      d = cv::v_max(d, cv::v_max(fc[c] - hi, lo - fc[c]));  // saturating: 0 inside [lo, hi]
    }
    cv::v_store(mask + i, (d > cv::v_load(limit + i)) & one);
  }
#endif
  for (; i < n; ++i) mask[i] = vision_detail::BackgroundDifference(f + 3 * i, b + 3 * i, g128) > limit[i];
}

namespace {

// Distance of (x, y) from the segment of half length h along (ca, sa) through (cx, cy).
inline double SegmentDistance(double x, double y, double cx, double cy, const StadiumFit& f) {
  const double dx = x - cx, dy = y - cy;
  const double a = dx * f.cos_a + dy * f.sin_a;
  const double b = -dx * f.sin_a + dy * f.cos_a;
  const double over = std::max(std::abs(a) - f.half_length, 0.0);
  return std::sqrt(over * over + b * b);
}

}  // namespace

BallDetector::BallDetector(const DetectorOptions& config) : config_(config) {
  config_ok_ = config_.Validate().empty();
  for (int h = 0; h < 180; ++h) {
    const double deg = 2.0 * h;
    hue_ok_[static_cast<size_t>(h)] = config_.hue_min_deg <= config_.hue_max_deg
                                          ? deg >= config_.hue_min_deg && deg <= config_.hue_max_deg
                                          : deg >= config_.hue_min_deg || deg <= config_.hue_max_deg;
  }
  // A box that holds every colour (what tune-detector writes for white and orange balls):
  // with a background the HSV conversion is skipped.
  any_colour_ = std::all_of(hue_ok_.begin(), hue_ok_.end(), [](bool b) { return b; }) && config_.sat_min == 0 &&
                config_.sat_max == 255 && config_.val_min == 0 && config_.val_max == 255;
  if (!config_ok_) return;
  // The largest window: a tracked one around the largest ball with the largest margin, or
  // a full-frame refinement around the longest accepted streak.
  const double r = config_.max_radius_px;
  const double half = config_.roi_radius_factor * r + r * config_.max_elongation + config_.roi_margin_px +
                      config_.roi_max_margin_px + 2.0 * config_.SearchStep() + 8.0;
  max_window_ = 2 * static_cast<int>(std::ceil(half)) + 1;
  EnsureCapacity(static_cast<size_t>(max_window_) * static_cast<size_t>(max_window_));
  blobs_.reserve(kMaxBlobs + 1);
}

void BallDetector::EnsureCapacity(size_t pixels) {
  if (mask_buf_.size() >= pixels) return;
  hsv_buf_.resize(3 * pixels);
  mask_buf_.resize(pixels);
  label_buf_.resize(pixels);
  weight_buf_.resize(pixels);
  weight_gen_.resize(pixels, 0u);
  pixels_.resize(pixels);
  points_.reserve(pixels);
}

Detection BallDetector::Fail(DetectStatus s) const {
  Detection d;
  d.status = s;
  return d;
}

DetectStatus BallDetector::CheckImage(const cv::Mat& bgr) const {
  if (!config_ok_) return DetectStatus::kInvalidConfig;
  if (bgr.empty() || bgr.dims != 2) return DetectStatus::kEmptyImage;
  if (bgr.type() != CV_8UC3) return DetectStatus::kWrongImageType;
  if (use_background() && background_.size() != bgr.size()) return DetectStatus::kBackgroundMismatch;
  return DetectStatus::kFound;
}

cv::Rect BallDetector::WindowAround(double u, double v, double half, const cv::Size& image) const {
  if (!std::isfinite(u) || !std::isfinite(v) || !std::isfinite(half)) return {};
  half = std::min(half, 0.5 * (max_window_ - 1));
  const double x0 = std::floor(u - half), y0 = std::floor(v - half);
  const double x1 = std::ceil(u + half) + 1, y1 = std::ceil(v + half) + 1;
  const int ix0 = static_cast<int>(std::clamp(x0, 0.0, static_cast<double>(image.width)));
  const int iy0 = static_cast<int>(std::clamp(y0, 0.0, static_cast<double>(image.height)));
  const int ix1 = static_cast<int>(std::clamp(x1, 0.0, static_cast<double>(image.width)));
  const int iy1 = static_cast<int>(std::clamp(y1, 0.0, static_cast<double>(image.height)));
  if (ix1 - ix0 < 3 || iy1 - iy0 < 3) return {};
  return {ix0, iy0, std::min(ix1 - ix0, max_window_), std::min(iy1 - iy0, max_window_)};
}

void BallDetector::SetBackground(const Background& background) {
  if (background.empty() || background.median.type() != CV_8UC3 || background.spread.type() != CV_8UC1 ||
      background.spread.size() != background.median.size()) {
    background_.release();
    background_limit_.release();
    background_small_.release();
    limit_small_.release();
    return;
  }
  background.median.copyTo(background_);
  // limit = threshold + spread_factor * spread, saturated to 8 bits.
  background.spread.convertTo(background_limit_, CV_8U, config_.background_spread_factor,
                              config_.background_threshold);
  // Sampled as the full-frame search samples the frame (every SearchStep() pixels).
  const int step = config_.SearchStep();
  const int sw = (background_.cols + step - 1) / step, sh = (background_.rows + step - 1) / step;
  background_small_.create(sh, sw, CV_8UC3);
  limit_small_.create(sh, sw, CV_8UC1);
  for (int y = 0; y < sh; ++y)
    for (int x = 0; x < sw; ++x) {
      background_small_.at<cv::Vec3b>(y, x) = background_.at<cv::Vec3b>(y * step, x * step);
      limit_small_.at<std::uint8_t>(y, x) = background_limit_.at<std::uint8_t>(y * step, x * step);
    }
}

// The mask: in the HSV box and, with a background, unlike it (largest channel difference
// above the pixel's limit). The view's pixel (x, y) is the frame's (rect.x + step x,
// rect.y + step y).
void BallDetector::ThresholdHsv(View& view, const cv::Mat& bgr) const {
  const std::uint8_t* p = view.hsv;
  const int smin = config_.sat_min, smax = config_.sat_max, vmin = config_.val_min, vmax = config_.val_max;
  const bool subtract = use_background();
  const bool skip_colour = subtract && any_colour_;  // the HSV buffer was not filled
  // This frame's light against the background's: one gain for a window, a grid of cells
  // (nearest cell) for the sampled full frame; candidates are then refined in windows with
  // their own gain.
  const int cell = vision_detail::kGainCellPx;
  const int grid_cols = (bgr.cols + cell - 1) / cell, grid_rows = (bgr.rows + cell - 1) / cell;
  const bool sampled = view.step > 1;
  int window_gain_fixed = 128;
  if (subtract) {
    if (sampled) {
      vision_detail::GainGrid(bgr, background_, view.rect, cell, 8, gain_grid_.data(), grid_cols, grid_rows);
      for (size_t i = 0; i < gain_grid_.size(); ++i) gain_fixed_[i] = vision_detail::GainToFixed(gain_grid_[i]);
    } else {
      vision_detail::GainGrid(bgr, background_, view.rect, std::max(view.rect.width, view.rect.height), 2,
                              &window_gain_, 1, 1);
      window_gain_fixed = vision_detail::GainToFixed(window_gain_);
    }
  }
  if (skip_colour) {
    // Any colour: the mask is the difference alone, over contiguous rows (the sampled frame
    // against the background sampled alike), in runs of one gain: a loop the compiler
    // vectorises, since it visits every pixel of a full-frame search.
    for (int y = 0; y < view.height; ++y) {
      const int fy = view.rect.y + view.step * y;
      const bool small = sampled && background_small_.rows == view.height && background_small_.cols == view.width;
      const std::uint8_t* frame = small ? small_bgr_.ptr<std::uint8_t>(y) : bgr.ptr<std::uint8_t>(fy) + 3 * view.rect.x;
      const std::uint8_t* back =
          small ? background_small_.ptr<std::uint8_t>(y) : background_.ptr<std::uint8_t>(fy) + 3 * view.rect.x;
      const std::uint8_t* limit =
          small ? limit_small_.ptr<std::uint8_t>(y) : background_limit_.ptr<std::uint8_t>(fy) + view.rect.x;
      std::uint8_t* mask = view.mask + y * view.width;
      if (sampled && !small) {  // no sampled background (another step): pixel by pixel
        for (int x = 0; x < view.width; ++x) {
          const int o = view.step * x;
          const int g128 = gain_fixed_[static_cast<size_t>((fy / cell) * grid_cols + (view.rect.x + o) / cell)];
          mask[x] = vision_detail::BackgroundDifference(frame + 3 * o, back + 3 * o, g128) > limit[o];
        }
        continue;
      }
      for (int x = 0; x < view.width;) {
        const int fx = view.rect.x + view.step * x;
        const int end = sampled ? std::min(view.width, ((fx / cell + 1) * cell - view.rect.x + view.step - 1) / view.step)
                                : view.width;
        const int g128 = sampled ? gain_fixed_[static_cast<size_t>((fy / cell) * grid_cols + fx / cell)] : window_gain_fixed;
        vision_detail::DifferenceMaskRun(frame + 3 * x, back + 3 * x, limit + x, mask + x, end - x, g128);
        x = end;
      }
    }
    return;
  }
  for (int y = 0; y < view.height; ++y) {
    const int fy = view.rect.y + view.step * y;
    const std::uint8_t* frame = bgr.ptr<std::uint8_t>(fy) + 3 * view.rect.x;
    const std::uint8_t* back = subtract ? background_.ptr<std::uint8_t>(fy) + 3 * view.rect.x : nullptr;
    const std::uint8_t* limit = subtract ? background_limit_.ptr<std::uint8_t>(fy) + view.rect.x : nullptr;
    std::uint8_t* mask = view.mask + y * view.width;
    for (int x = 0; x < view.width; ++x, p += 3) {
      bool in = skip_colour ||
                (p[0] < 180 && hue_ok_[p[0]] && p[1] >= smin && p[1] <= smax && p[2] >= vmin && p[2] <= vmax);
      if (in && subtract) {
        const int o = view.step * x;
        const std::uint8_t* f = frame + 3 * o;
        const std::uint8_t* b = back + 3 * o;
        const int g128 = sampled ? gain_fixed_[static_cast<size_t>((fy / cell) * grid_cols + (view.rect.x + o) / cell)]
                                 : window_gain_fixed;
        in = vision_detail::BackgroundDifference(f, b, g128) > limit[o];
      }
      mask[x] = in ? 1 : 0;
    }
  }
}

// 8-connected flood fill; keeps the kMaxBlobs largest blobs. Allocation-free: pixels_ and
// blobs_ have their capacity.
void BallDetector::LabelBlobs(const View& view) {
  const int w = view.width, h = view.height, n = w * h;
  std::fill(view.labels, view.labels + n, 0);
  blobs_.clear();
  int used = 0;  // pixels_ filled so far
  int next_label = 1;
  for (int seed = 0; seed < n; ++seed) {
    if (!view.mask[seed] || view.labels[seed]) continue;
    const int label = next_label++;
    Blob b;
    b.begin = used;
    b.min_x = b.max_x = seed % w;
    b.min_y = b.max_y = seed / w;
    view.labels[seed] = label;
    pixels_[static_cast<size_t>(used++)] = seed;
    for (int q = b.begin; q < used; ++q) {
      const int idx = pixels_[static_cast<size_t>(q)];
      const int x = idx % w, y = idx / w;
      b.min_x = std::min(b.min_x, x);
      b.max_x = std::max(b.max_x, x);
      b.min_y = std::min(b.min_y, y);
      b.max_y = std::max(b.max_y, y);
      b.sx += x;
      b.sy += y;
      b.sxx += static_cast<double>(x) * x;
      b.syy += static_cast<double>(y) * y;
      b.sxy += static_cast<double>(x) * y;
      for (int dy = -1; dy <= 1; ++dy) {
        const int yy = y + dy;
        if (yy < 0 || yy >= h) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx;
          if (xx < 0 || xx >= w) continue;
          const int j = yy * w + xx;
          if (view.mask[j] && !view.labels[j]) {
            view.labels[j] = label;
            pixels_[static_cast<size_t>(used++)] = j;
          }
        }
      }
    }
    b.end = used;
    if (static_cast<int>(blobs_.size()) < kMaxBlobs) {
      blobs_.push_back(b);
    } else {
      auto smallest = std::min_element(blobs_.begin(), blobs_.end(),
                                       [](const Blob& a, const Blob& c) { return a.area() < c.area(); });
      if (smallest->area() < b.area()) *smallest = b;
    }
  }
  std::sort(blobs_.begin(), blobs_.end(), [](const Blob& a, const Blob& c) { return a.area() > c.area(); });
}

// Checks one blob of a full-resolution window and measures it. False with `why` set when
// it is not an acceptable ball.
bool BallDetector::Measure(const cv::Mat& bgr, const View& view, const Blob& blob, int label, Detection& out,
                           DetectStatus& why) {
  const int w = view.width;
  const double n = blob.area();
  if (blob.min_x + view.rect.x == 0 || blob.min_y + view.rect.y == 0 || blob.max_x + view.rect.x == bgr.cols - 1 ||
      blob.max_y + view.rect.y == bgr.rows - 1) {
    why = DetectStatus::kAtImageBorder;
    return false;
  }
  const double cx = blob.sx / n, cy = blob.sy / n;
  const StadiumFit mask_fit =
      FitStadium(n, blob.sxx / n - cx * cx, blob.syy / n - cy * cy, blob.sxy / n - cx * cy);
  if (mask_fit.radius < config_.min_radius_px) {
    why = DetectStatus::kTooSmall;
    return false;
  }
  if (mask_fit.radius > config_.max_radius_px) {
    why = DetectStatus::kTooLarge;
    return false;
  }
  if (1.0 + mask_fit.k > config_.max_elongation) {
    why = DetectStatus::kNotRound;
    return false;
  }
  // Fill: the blob's area over the smallest stadium on its axis that encloses it (pixel
  // centres, plus a quarter pixel for their extent).
  double r_enc = 0.0;
  for (int q = blob.begin; q < blob.end; ++q) {
    const int idx = pixels_[static_cast<size_t>(q)];
    r_enc = std::max(r_enc, SegmentDistance(idx % w, idx / w, cx, cy, mask_fit));
  }
  r_enc += 0.25;
  const double fill = n / (kPi * r_enc * r_enc + 4.0 * r_enc * mask_fit.half_length);
  if (fill < config_.min_fill) {
    why = DetectStatus::kNotRound;
    return false;
  }

  double u = cx, v = cy;
  StadiumFit fit = mask_fit;
  if (config_.centre_method == CentreMethod::kEnclosingCircle) {
    points_.clear();
    for (int q = blob.begin; q < blob.end; ++q) {
      const int idx = pixels_[static_cast<size_t>(q)];
      points_.emplace_back(idx % w, idx / w);
    }
    cv::Point2f c;
    float radius = 0.0f;
    cv::minEnclosingCircle(points_, c, radius);
    u = c.x;
    v = c.y;
    fit.radius = radius;
    fit.half_length = 0.0;
  } else if (config_.centre_method == CentreMethod::kSoftMoments) {
    SoftMoments(bgr, view, blob, label, cx, cy, mask_fit, u, v, fit);
  }
  out = Detection{};
  out.status = DetectStatus::kFound;
  out.found = true;
  out.u_px = u + view.rect.x;
  out.v_px = v + view.rect.y;
  out.radius_px = fit.radius;
  out.streak_px = 2.0 * fit.half_length;
  out.streak_angle_deg = RadToDeg(std::atan2(fit.sin_a, fit.cos_a));
  out.score = std::min(fill, 1.0);
  out.roi = view.rect;
  return true;
}

// Sub-pixel centre from the ball's coverage of each pixel near the blob: every pixel's
// colour is unmixed between the local background (median of a ring around the blob) and
// the local ball colour. The ball colour is a linear field fitted to the blob's core
// (per channel, c(x, y) = c0 + gx dx + gy dy), evaluated at the nearest point of the core:
// a lit ball is brighter on one side, and unmixing its dark side against the mean ball
// colour would count fully covered pixels there as partly covered and pull the centre
// toward the light. Pixels that are no mix of the two (a white line) weigh nothing. For a
// disc of radius r blurred along a segment of length L the coverage has area pi r^2 and
// second moments r^2/4 across and r^2/4 + L^2/12 along, whatever the threshold cut off;
// the region is re-fitted to the coverage twice so the blurred tails are inside it.
// Leaves u, v, fit unchanged when the colours do not separate.
void BallDetector::SoftMoments(const cv::Mat& bgr, const View& view, const Blob& blob, int label, double cx,
                               double cy, const StadiumFit& mask_fit, double& u, double& v, StadiumFit& fit) const {
  const int w = view.width;
  auto pixel = [&](int x, int y) { return bgr.ptr<std::uint8_t>(y + view.rect.y) + 3 * (x + view.rect.x); };
  const double r = mask_fit.radius;
  const int x0 = std::max(blob.min_x - 6, 0), x1 = std::min(blob.max_x + 6, view.width - 1);
  const int y0 = std::max(blob.min_y - 6, 0), y1 = std::min(blob.max_y + 6, view.height - 1);
  // Core sums about the mask centroid: colour, colour x offset, offset second moments.
  double core[3] = {0, 0, 0}, core_x[3] = {0, 0, 0}, core_y[3] = {0, 0, 0};
  double sxx = 0, syy = 0, sxy = 0, sx = 0, sy = 0;
  int n_core = 0;
  double core_r = 0.0;
  // Ring pixels (colour and angular sector about the mask centroid) for the background.
  std::array<std::array<std::uint8_t, 3>, kRingCapacity> ring;
  std::array<std::uint8_t, kRingCapacity> ring_sector;
  int n_bg = 0;
  for (int pass = 0; pass < 2 && n_core == 0; ++pass) {
    core_r = pass == 0 ? r - 1.5 : r + 1.0;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const int idx = y * w + x;
        const double d = SegmentDistance(x, y, cx, cy, mask_fit);
        const std::uint8_t* p = pixel(x, y);
        if (view.labels[idx] == label && d <= core_r) {
          const double dx = x - cx, dy = y - cy;
          for (int c = 0; c < 3; ++c) {
            core[c] += p[c];
            core_x[c] += p[c] * dx;
            core_y[c] += p[c] * dy;
          }
          sx += dx;
          sy += dy;
          sxx += dx * dx;
          syy += dy * dy;
          sxy += dx * dy;
          ++n_core;
        } else if (pass == 0 && !view.mask[idx] && d >= r + 2.5 && d <= r + 4.5) {
          if (n_bg < kRingCapacity) {  // enough for the largest accepted streak's ring
            ring[static_cast<size_t>(n_bg)] = {p[0], p[1], p[2]};
            ring_sector[static_cast<size_t>(n_bg)] = static_cast<std::uint8_t>(Sector(x - cx, y - cy));
            ++n_bg;
          }
        }
      }
    }
  }
  if (n_core == 0 || n_bg < 8) return;
  // Background: per-channel median of the whole ring, and of each angular sector that has
  // enough pixels (a ball in front of the table's edge has two backgrounds).
  double bg[3], sector_bg[kSectors][3], mean[3], gx[3] = {0, 0, 0}, gy[3] = {0, 0, 0}, dir2 = 0.0;
  {
    std::array<std::uint8_t, kRingCapacity> values;
    for (int c = 0; c < 3; ++c) {
      for (int i = 0; i < n_bg; ++i) values[static_cast<size_t>(i)] = ring[static_cast<size_t>(i)][static_cast<size_t>(c)];
      std::nth_element(values.begin(), values.begin() + n_bg / 2, values.begin() + n_bg);
      bg[c] = values[static_cast<size_t>(n_bg / 2)];
    }
    for (int k = 0; k < kSectors; ++k) {
      for (int c = 0; c < 3; ++c) {
        int m = 0;
        for (int i = 0; i < n_bg; ++i)
          if (ring_sector[static_cast<size_t>(i)] == k) values[static_cast<size_t>(m++)] = ring[static_cast<size_t>(i)][static_cast<size_t>(c)];
        if (m < 4) {
          sector_bg[k][c] = bg[c];
          continue;
        }
        std::nth_element(values.begin(), values.begin() + m / 2, values.begin() + m);
        sector_bg[k][c] = values[static_cast<size_t>(m / 2)];
      }
    }
  }
  // Linear colour field by least squares about the core's own centroid (mx, my).
  const double mx = sx / n_core, my = sy / n_core;
  const double cxx = sxx / n_core - mx * mx, cyy = syy / n_core - my * my, cxy_ = sxy / n_core - mx * my;
  const double det = cxx * cyy - cxy_ * cxy_;
  const bool gradient = n_core >= 12 && det > 0.25;  // core at least a few pixels across both ways
  for (int c = 0; c < 3; ++c) {
    mean[c] = core[c] / n_core;
    if (gradient) {
      const double bx = core_x[c] / n_core - mean[c] * mx, by = core_y[c] / n_core - mean[c] * my;
      gx[c] = (cyy * bx - cxy_ * by) / det;
      gy[c] = (cxx * by - cxy_ * bx) / det;
    }
    const double d = mean[c] - bg[c];
    dir2 += d * d;
  }
  if (dir2 < 900.0) return;  // ball and background colours closer than ~30 levels
  // A sector whose median lies on the line from the ring's median toward the ball colour
  // (within 10 % of the step) sees the ball's own blurred tail, not another background.
  for (int k = 0; k < kSectors; ++k) {
    double t = 0.0, diff[3];
    for (int c = 0; c < 3; ++c) {
      diff[c] = sector_bg[k][c] - bg[c];
      t += diff[c] * (mean[c] - bg[c]);
    }
    t /= dir2;
    double res2 = 0.0;
    for (int c = 0; c < 3; ++c) res2 += (diff[c] - t * (mean[c] - bg[c])) * (diff[c] - t * (mean[c] - bg[c]));
    if (t > 0.05 && res2 < 0.01 * dir2 + 100.0)
      for (int c = 0; c < 3; ++c) sector_bg[k][c] = bg[c];
  }
  // The core stadium the field is trusted in (about the mask centroid, the mask's axis).
  const double core_half = mask_fit.half_length, core_reach = std::max(core_r, 0.5);
  if (++generation_ == 0) {  // wrapped: forget every cached weight
    std::fill(weight_gen_.begin(), weight_gen_.end(), 0u);
    generation_ = 1;
  }
  double ru = cx, rv = cy;  // region: a stadium around the coverage
  StadiumFit region = mask_fit;
  double region_r = r + 2.0;
  for (int iter = 0; iter < 3; ++iter) {
    const double reach = region.half_length + region_r;
    const int bx0 = std::max(static_cast<int>(std::floor(ru - reach)), 0);
    const int bx1 = std::min(static_cast<int>(std::ceil(ru + reach)), view.width - 1);
    const int by0 = std::max(static_cast<int>(std::floor(rv - reach)), 0);
    const int by1 = std::min(static_cast<int>(std::ceil(rv + reach)), view.height - 1);
    WeightedMoments m;
    for (int y = by0; y <= by1; ++y) {
      for (int x = bx0; x <= bx1; ++x) {
        const int idx = y * w + x;
        if (view.mask[idx] && view.labels[idx] != label) continue;
        if (SegmentDistance(x, y, ru, rv, region) > region_r) continue;
        // A pixel's weight does not depend on the region: computed once per blob.
        if (weight_gen_[static_cast<size_t>(idx)] == generation_) {
          m.Add(weight_buf_[static_cast<size_t>(idx)], x - ru, y - rv);
          continue;
        }
        weight_gen_[static_cast<size_t>(idx)] = generation_;
        weight_buf_[static_cast<size_t>(idx)] = 0.0;
        // Nearest point of the core stadium, relative to the core centroid.
        const double ox = x - cx, oy = y - cy;
        double a = ox * mask_fit.cos_a + oy * mask_fit.sin_a, b = -ox * mask_fit.sin_a + oy * mask_fit.cos_a;
        const double a_seg = std::clamp(a, -core_half, core_half);
        const double off = std::sqrt((a - a_seg) * (a - a_seg) + b * b);
        if (off > core_reach) {
          const double k = core_reach / off;
          a = a_seg + (a - a_seg) * k;
          b *= k;
        }
        const double ex = a * mask_fit.cos_a - b * mask_fit.sin_a - mx, ey = a * mask_fit.sin_a + b * mask_fit.cos_a - my;
        const std::uint8_t* p = pixel(x, y);
        double known_bg[3];
        const double* local_bg = sector_bg[Sector(x - cx, y - cy)];
        if (use_background()) {  // the pixel's own background, not the ring's
          const std::uint8_t* back = background_.ptr<std::uint8_t>(y + view.rect.y) + 3 * (x + view.rect.x);
          for (int c = 0; c < 3; ++c) known_bg[c] = window_gain_ * back[c];
          local_bg = known_bg;
        }
        double diff[3], dir[3], t = 0.0, d2 = 0.0;
        for (int c = 0; c < 3; ++c) {
          dir[c] = mean[c] + gx[c] * ex + gy[c] * ey - local_bg[c];
          diff[c] = p[c] - local_bg[c];
          t += diff[c] * dir[c];
          d2 += dir[c] * dir[c];
        }
        if (d2 < 0.25 * dir2) d2 = 0.25 * dir2;  // a field gone dark near the background: keep the mean step
        t /= d2;
        double res2 = 0.0;
        for (int c = 0; c < 3; ++c) res2 += (diff[c] - t * dir[c]) * (diff[c] - t * dir[c]);
        if (res2 > 0.04 * d2 + 100.0 && view.labels[idx] != label) continue;  // 20 % of the step plus noise
        double wgt = std::clamp(t, 0.0, 1.0);
        // With a known background, a blob pixel whose four neighbours are in the blob too is
        // covered whatever its colour (the dark, unlit side of the ball unmixes as part-covered
        // against a colour field fitted to the lit core).
        if (use_background() && view.labels[idx] == label && x > 0 && y > 0 && x + 1 < w &&
            y + 1 < view.height && view.labels[idx - 1] == label && view.labels[idx + 1] == label &&
            view.labels[idx - w] == label && view.labels[idx + w] == label)
          wgt = 1.0;
        weight_buf_[static_cast<size_t>(idx)] = wgt;
        m.Add(wgt, x - ru, y - rv);  // about the region centre, for precision
      }
    }
    if (m.sw < 1.0) return;
    const double mu = m.swx / m.sw, mv = m.swy / m.sw;
    const double vxx = m.swxx / m.sw - mu * mu, vyy = m.swyy / m.sw - mv * mv, vxy = m.swxy / m.sw - mu * mv;
    ru += mu;
    rv += mv;
    const double spread = std::sqrt(0.25 * (vxx - vyy) * (vxx - vyy) + vxy * vxy);
    const double angle = 0.5 * std::atan2(2.0 * vxy, vxx - vyy);
    region.cos_a = std::cos(angle);
    region.sin_a = std::sin(angle);
    region.radius = std::sqrt(m.sw / kPi);
    region.half_length = 0.5 * std::sqrt(std::max(0.0, 12.0 * 2.0 * spread));  // L^2/12 = major - minor
    region.k = region.half_length / std::max(region.radius, 1e-9);
    region_r = region.radius + 2.0;
  }
  u = ru;
  v = rv;
  fit = region;
}

// Of two accepted blobs: colour alone, the rounder (the paper's HSV blobs include the
// ball-coloured clutter, rarely as round); with a background, the larger (what moves and
// is ball-shaped; sensor noise makes only small specks, which are round too).
bool BallDetector::Better(const Detection& a, const Detection& b) const {
  if (use_background()) return a.radius_px * (a.radius_px + a.streak_px) > b.radius_px * (b.radius_px + b.streak_px);
  return a.score > b.score;
}

Detection BallDetector::SearchWindow(const cv::Mat& bgr, cv::Rect window, bool grow) {
  if (window.area() <= 0) return Fail(DetectStatus::kNoBlob);
  View view;
  view.rect = window;
  view.width = window.width;
  view.height = window.height;
  view.mask = mask_buf_.data();
  view.labels = label_buf_.data();
  view.hsv = hsv_buf_.data();
  cv::Mat hsv(window.height, window.width, CV_8UC3, hsv_buf_.data());
  if (!(any_colour_ && use_background())) cv::cvtColor(bgr(window), hsv, cv::COLOR_BGR2HSV);
  ThresholdHsv(view, bgr);
  LabelBlobs(view);
  Detection best = Fail(DetectStatus::kNoBlob);
  best.roi = window;
  DetectStatus why_rejected = DetectStatus::kNoBlob;
  int cut_blob = -1;  // the largest blob cut by the window's border (not the image's)
  for (size_t i = 0; i < blobs_.size(); ++i) {
    const Blob& b = blobs_[i];
    const bool cut = (b.min_x == 0 && window.x > 0) || (b.min_y == 0 && window.y > 0) ||
                     (b.max_x == window.width - 1 && window.x + window.width < bgr.cols) ||
                     (b.max_y == window.height - 1 && window.y + window.height < bgr.rows);
    if (cut) {
      if (cut_blob < 0) cut_blob = static_cast<int>(i);
      continue;
    }
    Detection d;
    DetectStatus why = DetectStatus::kNoBlob;
    const int label = view.labels[pixels_[static_cast<size_t>(b.begin)]];
    if (Measure(bgr, view, b, label, d, why)) {
      if (!best.found || Better(d, best)) best = d;
    } else if (why_rejected == DetectStatus::kNoBlob) {
      why_rejected = why;  // of the largest rejected blob
    }
  }
  if (best.found) return best;
  if (grow && cut_blob >= 0) {
    // Re-centre on the cut blob with room for the whole of it.
    const Blob& b = blobs_[static_cast<size_t>(cut_blob)];
    const double u = window.x + 0.5 * (b.min_x + b.max_x), v = window.y + 0.5 * (b.min_y + b.max_y);
    const double extent = 0.5 * std::max(b.max_x - b.min_x, b.max_y - b.min_y);
    const double half = std::max(0.5 * std::max(window.width, window.height), extent) + extent + config_.roi_margin_px;
    Detection d = SearchWindow(bgr, WindowAround(u, v, half, bgr.size()), false);
    return d;
  }
  if (cut_blob >= 0 && why_rejected == DetectStatus::kNoBlob) why_rejected = DetectStatus::kNotRound;
  best.status = why_rejected;
  return best;
}

Detection BallDetector::DetectInWindow(const cv::Mat& bgr, const ImagePrediction& p) noexcept {
  try {
    if (DetectStatus s = CheckImage(bgr); s != DetectStatus::kFound) return Fail(s);
    const double r = std::clamp(p.radius_px, config_.min_radius_px, config_.max_radius_px);
    const double margin = std::clamp(p.margin_px, 0.0, config_.roi_max_margin_px);
    const double half = config_.roi_radius_factor * r + config_.roi_margin_px + margin;
    return SearchWindow(bgr, WindowAround(p.u_px, p.v_px, half, bgr.size()), true);
  } catch (...) {
    return Fail(DetectStatus::kInternalError);
  }
}

Detection BallDetector::DetectFullFrame(const cv::Mat& bgr) noexcept { return FullFrame(bgr, nullptr); }

std::vector<Detection> BallDetector::DetectCandidates(const cv::Mat& bgr) {
  std::vector<Detection> all;
  all.reserve(static_cast<size_t>(config_.max_candidates));
  FullFrame(bgr, &all);
  return all;
}

Detection BallDetector::FullFrame(const cv::Mat& bgr, std::vector<Detection>* all) noexcept {
  try {
    if (DetectStatus s = CheckImage(bgr); s != DetectStatus::kFound) return Fail(s);
    const int step = config_.SearchStep();
    const int sw = (bgr.cols + step - 1) / step, sh = (bgr.rows + step - 1) / step;
    small_bgr_.create(sh, sw, CV_8UC3);
    const int cell = vision_detail::kGainCellPx;
    gain_grid_.resize(static_cast<size_t>(((bgr.cols + cell - 1) / cell) * ((bgr.rows + cell - 1) / cell)));
    gain_fixed_.resize(gain_grid_.size());
    EnsureCapacity(static_cast<size_t>(sw) * static_cast<size_t>(sh));
    // Sample the frame (no averaging: a sampled pixel keeps the ball's pure colour).
    for (int y = 0; y < sh; ++y) {
      const std::uint8_t* src = bgr.ptr<std::uint8_t>(y * step);
      std::uint8_t* dst = small_bgr_.ptr<std::uint8_t>(y);
      for (int x = 0; x < sw; ++x, dst += 3) {
        const std::uint8_t* p = src + 3 * (x * step);
        dst[0] = p[0];
        dst[1] = p[1];
        dst[2] = p[2];
      }
    }
    View view;
    view.rect = cv::Rect(0, 0, bgr.cols, bgr.rows);
    view.step = step;
    view.width = sw;
    view.height = sh;
    view.mask = mask_buf_.data();
    view.labels = label_buf_.data();
    view.hsv = hsv_buf_.data();
    cv::Mat hsv(sh, sw, CV_8UC3, hsv_buf_.data());
    if (!(any_colour_ && use_background())) cv::cvtColor(small_bgr_, hsv, cv::COLOR_BGR2HSV);
    ThresholdHsv(view, bgr);
    LabelBlobs(view);
    // Candidates (largest first) are refined at full resolution, which reuses the buffers.
    std::array<Blob, kMaxBlobs> candidates;
    const size_t n = std::min(blobs_.size(), static_cast<size_t>(config_.max_candidates));
    std::copy(blobs_.begin(), blobs_.begin() + static_cast<std::ptrdiff_t>(n), candidates.begin());
    Detection best = Fail(DetectStatus::kNoBlob);
    DetectStatus why_rejected = DetectStatus::kNoBlob;
    const double longest = 2.0 * config_.max_radius_px * config_.max_elongation + 2.0 * step;
    for (size_t i = 0; i < n; ++i) {
      const Blob& b = candidates[i];
      const double extent = step * (std::max(b.max_x - b.min_x, b.max_y - b.min_y) + 1.0);
      Detection d;
      if (extent > longest) {
        d.status = DetectStatus::kTooLarge;
      } else {
        const double r = std::clamp(std::sqrt(b.area() * step * step / kPi), config_.min_radius_px,
                                    config_.max_radius_px);
        const double u = step * 0.5 * (b.min_x + b.max_x), v = step * 0.5 * (b.min_y + b.max_y);
        const double half = 0.5 * extent + step + r + std::max(config_.roi_margin_px, 6.0);
        d = SearchWindow(bgr, WindowAround(u, v, half, bgr.size()), true);
      }
      if (d.found) {
        if (all) {
          all->push_back(d);
          all->back().full_frame = true;
        }
        if (!best.found || Better(d, best)) best = d;
      } else if (why_rejected == DetectStatus::kNoBlob) {
        why_rejected = d.status;
      }
    }
    if (!best.found) best.status = why_rejected;
    best.full_frame = true;
    return best;
  } catch (...) {
    return Fail(DetectStatus::kInternalError);
  }
}

Detection BallDetector::Detect(const cv::Mat& bgr, const std::optional<ImagePrediction>& prediction) noexcept {
  if (DetectStatus s = CheckImage(bgr); s != DetectStatus::kFound) return Fail(s);
  if (!prediction) return DetectFullFrame(bgr);
  Detection d = DetectInWindow(bgr, *prediction);
  if (d.found || !config_.full_frame_fallback) return d;
  Detection full = DetectFullFrame(bgr);
  return full.found || full.status != DetectStatus::kNoBlob ? full : d;
}

}  // namespace spinstrike

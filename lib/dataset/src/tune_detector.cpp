// tune-detector: the ball detector's config learned from a rig's own footage, no labels.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "frame_reader.hpp"
#include "spinstrike/detector_tuning.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/report.hpp"
#include "spinstrike/triangulation.hpp"

namespace spinstrike {
namespace {

using dataset_detail::FootageBackground;
using dataset_detail::FrameReader;

// q-quantile (0..1) of values (copied, partially sorted).
double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t k = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1) + 0.5);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

// The pixel limit the detector applies (threshold + spread_factor x spread) minus the
// threshold: what each sampled frame's pixels differ from the median by beyond their own
// spread. Its 99.9th percentile is the noise the threshold must clear (a ball covers far
// fewer than 0.1 % of the pixels).
double NoiseLevel(const std::vector<cv::Mat>& samples, const Background& bg, double spread_factor) {
  std::array<long long, 512> histogram{};
  long long n = 0;
  const int cell = vision_detail::kGainCellPx;
  std::vector<float> gains;
  for (const cv::Mat& f : samples) {
    // Each frame against the background at its own light, as the detector compares them.
    const int cols = (f.cols + cell - 1) / cell, rows = (f.rows + cell - 1) / cell;
    gains.resize(static_cast<size_t>(cols * rows));
    vision_detail::GainGrid(f, bg.median, cv::Rect(0, 0, f.cols, f.rows), cell, 4, gains.data(), cols, rows);
    for (int y = 0; y < f.rows; y += 2) {  // every other row and column: plenty of pixels
      const std::uint8_t* p = f.ptr<std::uint8_t>(y);
      const std::uint8_t* m = bg.median.ptr<std::uint8_t>(y);
      const std::uint8_t* s = bg.spread.ptr<std::uint8_t>(y);
      for (int x = 0; x < f.cols; x += 2) {
        const int g = vision_detail::GainToFixed(vision_detail::GainAt(gains.data(), cols, rows, cell, x, y));
        const double d = vision_detail::BackgroundDifference(p + 3 * x, m + 3 * x, g);
        const int excess = std::clamp(static_cast<int>(std::lround(d - spread_factor * s[x])), -255, 256);
        ++histogram[static_cast<size_t>(excess + 255)];
        ++n;
      }
    }
  }
  long long above = 0;
  for (int i = 511; i >= 0; --i) {
    above += histogram[static_cast<size_t>(i)];
    if (above > n / 1000) return i - 255;
  }
  return 0.0;
}

// Mean HSV of the pixels within 0.6 radii of the detection's streak (its core).
void CoreColour(const cv::Mat& bgr, const Detection& d, TuningCandidate& c) {
  const double reach = 0.6 * d.radius_px, half = 0.5 * d.streak_px;
  const double ca = std::cos(DegToRad(d.streak_angle_deg)), sa = std::sin(DegToRad(d.streak_angle_deg));
  const int x0 = std::max(0, static_cast<int>(std::floor(d.u_px - half - reach)));
  const int x1 = std::min(bgr.cols - 1, static_cast<int>(std::ceil(d.u_px + half + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(d.v_px - half - reach)));
  const int y1 = std::min(bgr.rows - 1, static_cast<int>(std::ceil(d.v_px + half + reach)));
  std::vector<cv::Vec3b> pixels;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double dx = x - d.u_px, dy = y - d.v_px;
      const double a = std::clamp(dx * ca + dy * sa, -half, half);
      if (std::hypot(dx - a * ca, dy - a * sa) <= reach) pixels.push_back(bgr.at<cv::Vec3b>(y, x));
    }
  if (pixels.empty()) pixels.push_back(bgr.at<cv::Vec3b>(std::clamp(static_cast<int>(std::lround(d.v_px)), 0, bgr.rows - 1),
                                                          std::clamp(static_cast<int>(std::lround(d.u_px)), 0, bgr.cols - 1)));
  cv::Mat in(static_cast<int>(pixels.size()), 1, CV_8UC3, pixels.data()), hsv;
  cv::cvtColor(in, hsv, cv::COLOR_BGR2HSV_FULL);  // hue 0..255 over the full circle
  double cx = 0, cy = 0, s = 0, v = 0;
  for (int i = 0; i < hsv.rows; ++i) {
    const cv::Vec3b p = hsv.at<cv::Vec3b>(i, 0);
    const double h = p[0] * (2.0 * kPi / 256.0);
    cx += std::cos(h);
    cy += std::sin(h);
    s += p[1];
    v += p[2];
  }
  double hue = RadToDeg(std::atan2(cy, cx));
  if (hue < 0) hue += 360.0;
  c.hue_deg = hue;
  c.sat = s / hsv.rows;
  c.val = v / hsv.rows;
}

// The permissive detector of the search: any colour, ball-like shapes, only what differs
// from the scene (the learned threshold).
DetectorOptions SearchConfig(const DetectorOptions& start, double threshold) {
  DetectorOptions c = start;
  c.hue_min_deg = 0;
  c.hue_max_deg = 360;
  c.sat_min = 0;
  c.sat_max = 255;
  c.val_min = 0;
  c.val_max = 255;
  c.min_radius_px = 2.5;
  c.max_radius_px = 60;
  c.min_fill = 0.6;
  c.max_elongation = 8;
  c.search_step_px = 0;  // from min_radius_px
  c.max_candidates = 8;
  c.background_model = BackgroundModel::kMedian;
  c.background_threshold = threshold;
  return c;
}

double WrapDeg(double a) {
  a = std::fmod(a, 360.0);
  return a < 0 ? a + 360.0 : a;
}

}  // namespace

int DetectorTuning::accepted() const {
  int n = 0;
  for (const TuningCandidate& c : candidates) n += c.accepted();
  return n;
}

Result<DetectorTuning> TuneDetector(const DetectorTuningOptions& o, const StereoCalibration& calib) {
  if (Violations v = o.start.Validate(); !v.empty()) return ViolationError("detector options", v);
  TriangulationOptions tri;
  tri.epipolar_threshold_px = o.epipolar_px;
  auto triangulator = MakeStereoTriangulator(calib, tri);
  if (!triangulator) return triangulator.error();

  DetectorTuning t;
  DetectorOptions bg_config = o.start;
  bg_config.background_model = BackgroundModel::kMedian;
  const std::array<std::string, 2> paths = {o.left, o.right};
  std::array<std::shared_ptr<FrameReader>, 2> readers;
  double threshold = 0.0;
  for (int c = 0; c < 2; ++c) {
    auto reader = FrameReader::Open(paths[static_cast<size_t>(c)]);
    if (!reader) return reader.error();
    readers[static_cast<size_t>(c)] = *reader;
    std::vector<cv::Mat> samples;
    auto bg = FootageBackground(paths[static_cast<size_t>(c)], bg_config, &samples);
    if (!bg) return bg.error();
    if (bg->median.cols != calib.image_width || bg->median.rows != calib.image_height)
      return Error{paths[static_cast<size_t>(c)] + ": frames are " + std::to_string(bg->median.cols) + "x" +
                   std::to_string(bg->median.rows) + ", the stereo calibration's image_width/image_height " +
                   std::to_string(calib.image_width) + "x" + std::to_string(calib.image_height)};
    t.threshold_noise[c] = NoiseLevel(samples, *bg, bg_config.background_spread_factor);
    threshold = std::max(threshold, t.threshold_noise[c]);
    t.background[c] = std::move(*bg);
  }
  // Clear the noise by a margin (twice its 99.9th percentile, plus 4: JPEG's errors come in
  // blocks, not single pixels); never so low that sensor noise alone makes blobs.
  threshold = std::clamp(2.0 * threshold + 4.0, 10.0, 80.0);

  const DetectorOptions search = SearchConfig(o.start, threshold);
  std::array<BallDetector, 2> detectors = {BallDetector(search), BallDetector(search)};
  for (int c = 0; c < 2; ++c) detectors[static_cast<size_t>(c)].SetBackground(t.background[c]);
  const long long total = o.max_frames > 0 ? o.max_frames : readers[0]->FrameCount();
  // Per camera and frame, the indices of its candidates in t.candidates; per frame, the pair.
  std::array<std::vector<std::vector<int>>, 2> by_frame;
  std::vector<std::pair<int, int>> pairs_of_frame;
  std::array<cv::Mat, 2> image;
  for (long long frame = 0; o.max_frames <= 0 || frame < o.max_frames; ++frame) {
    std::array<bool, 2> more{};
    for (int c = 0; c < 2; ++c) {
      auto r = readers[static_cast<size_t>(c)]->Next(image[static_cast<size_t>(c)]);
      if (!r) return r.error();
      more[static_cast<size_t>(c)] = *r;
    }
    if (more[0] != more[1])
      return Error{paths[more[0] ? 1 : 0] + ": ended after " + std::to_string(frame) +
                   " frames, the other camera's footage has more (the two differ in length)"};
    if (!more[0]) break;
    ++t.frames;
    for (int c = 0; c < 2; ++c) {
      const cv::Mat& img = image[static_cast<size_t>(c)];
      if (img.size() != t.background[c].median.size())
        return Error{paths[static_cast<size_t>(c)] + ": frame " + std::to_string(frame) + " differs in size from the first"};
      std::vector<int>& mine = by_frame[static_cast<size_t>(c)].emplace_back();
      for (const Detection& d : detectors[static_cast<size_t>(c)].DetectCandidates(img)) {
        TuningCandidate cand;
        cand.camera = c;
        cand.frame = frame;
        cand.u_px = d.u_px;
        cand.v_px = d.v_px;
        cand.radius_px = d.radius_px;
        cand.streak_px = d.streak_px;
        cand.fill = d.score;
        CoreColour(img, d, cand);
        mine.push_back(static_cast<int>(t.candidates.size()));
        t.candidates.push_back(cand);
      }
    }
    // The frame's pair: the left and right candidates closest to one epipolar line.
    std::pair<int, int> best{-1, -1};
    double best_px = std::numeric_limits<double>::infinity();
    for (int il : by_frame[0].back())
      for (int ir : by_frame[1].back()) {
        const TuningCandidate& l = t.candidates[static_cast<size_t>(il)];
        const TuningCandidate& r = t.candidates[static_cast<size_t>(ir)];
        const StereoPoint p = triangulator->Triangulate(l.u_px, l.v_px, r.u_px, r.v_px);
        if (p.ok() && std::abs(p.epipolar_px) < best_px) {
          best_px = std::abs(p.epipolar_px);
          best = {il, ir};
        }
      }
    pairs_of_frame.push_back(best);
    if (o.progress) o.progress(frame + 1, total);
  }
  // Moving: a candidate of the same camera in the frame before or after lies 0.5-200 px away
  // (a static blob — a lamp that flickers, a ghost of something moved — stays put).
  for (int c = 0; c < 2; ++c) {
    const auto& frames = by_frame[static_cast<size_t>(c)];
    for (size_t f = 0; f < frames.size(); ++f)
      for (int i : frames[f]) {
        TuningCandidate& cand = t.candidates[static_cast<size_t>(i)];
        for (long long g : {static_cast<long long>(f) - 1, static_cast<long long>(f) + 1}) {
          if (g < 0 || g >= static_cast<long long>(frames.size())) continue;
          for (int j : frames[static_cast<size_t>(g)]) {
            const TuningCandidate& other = t.candidates[static_cast<size_t>(j)];
            const double step = std::hypot(other.u_px - cand.u_px, other.v_px - cand.v_px);
            if (step >= 0.5 && step <= 200.0) cand.moving = true;
          }
        }
      }
  }
  // Accepted: the frame's epipolar pair, both moving.
  for (const auto& [il, ir] : pairs_of_frame) {
    if (il < 0) continue;
    TuningCandidate& l = t.candidates[static_cast<size_t>(il)];
    TuningCandidate& r = t.candidates[static_cast<size_t>(ir)];
    l.epipolar = r.epipolar = true;
    if (!(l.moving && r.moving)) l.moving = r.moving = false;
  }
  const int pairs = t.accepted() / 2;
  if (pairs < o.min_balls)
    return Error{o.left + ", " + o.right + ": " + std::to_string(pairs) +
                 " frame pairs hold a moving, ball-sized blob on one epipolar line (need " +
                 std::to_string(o.min_balls) + "): is the ball in the footage, and is the stereo calibration this rig's?"};

  std::vector<double> radius, elongation, fill, sat, val, hue_x, hue_y;
  for (const TuningCandidate& c : t.candidates) {
    if (!c.accepted()) continue;
    radius.push_back(c.radius_px);
    elongation.push_back(1.0 + 0.5 * c.streak_px / std::max(c.radius_px, 1e-9));
    fill.push_back(c.fill);
    sat.push_back(c.sat);
    val.push_back(c.val);
  }
  DetectorOptions& out = t.config;
  out = o.start;
  out.background_model = BackgroundModel::kMedian;
  out.background_threshold = threshold;
  out.background_span_frames = o.start.background_span_frames;
  const double r_lo = Quantile(radius, 0.02), r_hi = Quantile(radius, 0.98);
  out.min_radius_px = std::max(1.5, 0.7 * r_lo);
  out.max_radius_px = std::min(200.0, std::max(1.3 * r_hi, r_hi + 3.0));
  out.max_elongation = std::clamp(std::max(1.25 * Quantile(elongation, 0.99), o.start.max_elongation), 2.0, 20.0);
  out.min_fill = std::clamp(std::min(Quantile(fill, 0.02) - 0.05, o.start.min_fill), 0.5, 0.95);
  out.search_step_px = 0;  // from the learned min_radius_px
  // Colour: a white or grey ball (low saturation) has no hue to learn; gates are wide,
  // because the background does the rejecting and the ball's unlit side is darker.
  const double neutral_share =
      static_cast<double>(std::count_if(sat.begin(), sat.end(), [](double x) { return x < 60.0; })) / sat.size();
  t.neutral_ball = neutral_share >= 0.5;
  t.mixed_balls = neutral_share >= 0.15 && neutral_share <= 0.85;
  out.val_min = static_cast<int>(std::clamp(Quantile(val, 0.02) - 60.0, 0.0, 255.0));
  out.val_max = 255;
  if (t.mixed_balls) {  // white and coloured balls both in use: any colour
    out.hue_min_deg = 0;
    out.hue_max_deg = 360;
    out.sat_min = 0;
    out.sat_max = 255;
  } else if (t.neutral_ball) {
    out.hue_min_deg = 0;
    out.hue_max_deg = 360;
    out.sat_min = 0;
    out.sat_max = static_cast<int>(std::clamp(Quantile(sat, 0.98) + 60.0, 0.0, 255.0));
  } else {
    double cx = 0, cy = 0;
    for (const TuningCandidate& c : t.candidates)
      if (c.accepted()) {
        cx += std::cos(DegToRad(c.hue_deg));
        cy += std::sin(DegToRad(c.hue_deg));
      }
    const double centre = RadToDeg(std::atan2(cy, cx));
    std::vector<double> offset;
    for (const TuningCandidate& c : t.candidates)
      if (c.accepted()) offset.push_back(std::remainder(c.hue_deg - centre, 360.0));
    const double lo = Quantile(offset, 0.01) - 15.0, hi = Quantile(offset, 0.99) + 15.0;
    if (hi - lo >= 360.0) {
      out.hue_min_deg = 0;
      out.hue_max_deg = 360;
    } else {
      out.hue_min_deg = WrapDeg(centre + lo);
      out.hue_max_deg = WrapDeg(centre + hi);
    }
    out.sat_min = static_cast<int>(std::clamp(Quantile(sat, 0.02) - 50.0, 0.0, 255.0));
    out.sat_max = 255;
  }
  if (Violations v = out.Validate(); !v.empty()) return ViolationError("learned detector config", v);
  return t;
}

Status WriteDetectorTuningReport(const std::string& dir, const DetectorTuning& t, const DetectorTuningOptions& o) {
  if (Status st = EnsureDirectory(dir); !st) return st;
  // The picture: both backgrounds at half size, accepted candidates green, the rest red.
  std::array<cv::Mat, 2> half;
  for (int c = 0; c < 2; ++c) cv::resize(t.background[c].median, half[static_cast<size_t>(c)], {}, 0.5, 0.5, cv::INTER_AREA);
  for (const TuningCandidate& cand : t.candidates) {
    const cv::Point p(static_cast<int>(std::lround(0.5 * cand.u_px)), static_cast<int>(std::lround(0.5 * cand.v_px)));
    const int r = std::max(2, static_cast<int>(std::lround(0.5 * cand.radius_px)) + 2);
    if (cand.accepted())
      cv::circle(half[static_cast<size_t>(cand.camera)], p, r, cv::Scalar(60, 220, 60), 1, cv::LINE_AA);
    else
      cv::drawMarker(half[static_cast<size_t>(cand.camera)], p, cv::Scalar(40, 40, 230), cv::MARKER_TILTED_CROSS, 2 * r,
                     1, cv::LINE_AA);
  }
  cv::Mat picture;
  if (half[0].rows == half[1].rows) {
    cv::hconcat(half[0], half[1], picture);
  } else {
    cv::vconcat(half[0], half[1], picture);
  }
  std::vector<uchar> png;
  cv::imencode(".png", picture, png);
  if (Status st = WriteFileAtomically(JoinPath(dir, "tune-detector.png"), std::string(png.begin(), png.end())); !st)
    return st;

  const DetectorOptions& s = o.start;
  const DetectorOptions& c = t.config;
  int accepted = 0, epipolar = 0, moving = 0;
  for (const TuningCandidate& cand : t.candidates) {
    accepted += cand.accepted();
    epipolar += cand.epipolar;
    moving += cand.moving;
  }
  std::vector<double> radius, hue, sat, val;
  for (const TuningCandidate& cand : t.candidates)
    if (cand.accepted()) {
      radius.push_back(cand.radius_px);
      hue.push_back(cand.hue_deg);
      sat.push_back(cand.sat);
      val.push_back(cand.val);
    }
  auto q3 = [](const std::vector<double>& v, int decimals) {
    return report::Fixed(Quantile(v, 0.02), decimals) + " / " + report::Fixed(Quantile(v, 0.5), decimals) + " / " +
           report::Fixed(Quantile(v, 0.98), decimals);
  };
  report::Markdown md;
  md.Heading(1, "tune-detector");
  md.Paragraph("Footage: `" + o.left + "` and `" + o.right + "`, " + std::to_string(t.frames) +
               " frame pairs. No labels: the ball is what moves, is ball-sized and lies on one epipolar line in both "
               "cameras (method: docs/vision.md, \"tune-detector\").");
  md.Heading(2, "What was found");
  md.Table({"what", "left", "right"},
           {{"candidates (moving or not)", std::to_string(std::count_if(t.candidates.begin(), t.candidates.end(),
                                                                        [](const auto& x) { return x.camera == 0; })),
             std::to_string(std::count_if(t.candidates.begin(), t.candidates.end(),
                                          [](const auto& x) { return x.camera == 1; }))},
            {"on one epipolar line with the other camera's", std::to_string(epipolar / 2), std::to_string(epipolar / 2)},
            {"accepted (epipolar and moving in both)", std::to_string(accepted / 2), std::to_string(accepted / 2)},
            {"noise: 99.9th percentile of the ball-free difference beyond the pixel's spread",
             report::Fixed(t.threshold_noise[0], 0), report::Fixed(t.threshold_noise[1], 0)},
            {"background frames", std::to_string(t.background[0].frames), std::to_string(t.background[1].frames)}});
  md.Paragraph("Accepted balls, 2nd / 50th / 98th percentile: radius " + q3(radius, 1) + " px; hue " + q3(hue, 0) +
               " deg; saturation " + q3(sat, 0) + "; value " + q3(val, 0) + ". " +
               (t.mixed_balls    ? "White and coloured balls (15-85 % of the candidates have saturation < 60): "
                                   "any colour, the background does the rejecting."
                : t.neutral_ball ? "A white or grey ball (saturation < 60): no hue box."
                                 : "A coloured ball: hue box from the 1st-99th percentile, 15 deg margins."));
  md.Image("tune-detector.png", "backgrounds with the candidates");
  md.Paragraph("Both cameras' learned backgrounds (median of the sampled frames), half size. Green circles: the "
               "accepted ball candidates; red crosses: candidates rejected (not on an epipolar line with the other "
               "camera's, or not moving).");
  md.Heading(2, "Learned config");
  auto num = [](double v) { return report::Fixed(v, std::abs(v - std::round(v)) < 1e-9 ? 0 : 1); };
  md.Table({"key", "start", "learned"},
           {{"background.model", ToString(s.background_model), ToString(c.background_model)},
            {"background.threshold", num(s.background_threshold), num(c.background_threshold)},
            {"hsv.hue_min_deg / hue_max_deg", num(s.hue_min_deg) + " / " + num(s.hue_max_deg),
             num(c.hue_min_deg) + " / " + num(c.hue_max_deg)},
            {"hsv.sat_min / sat_max", num(s.sat_min) + " / " + num(s.sat_max), num(c.sat_min) + " / " + num(c.sat_max)},
            {"hsv.val_min / val_max", num(s.val_min) + " / " + num(s.val_max), num(c.val_min) + " / " + num(c.val_max)},
            {"size.min_radius_px / max_radius_px", num(s.min_radius_px) + " / " + num(s.max_radius_px),
             num(c.min_radius_px) + " / " + num(c.max_radius_px)},
            {"shape.min_fill", report::Fixed(s.min_fill, 2), report::Fixed(c.min_fill, 2)},
            {"shape.max_elongation", report::Fixed(s.max_elongation, 2), report::Fixed(c.max_elongation, 2)}});
  return md.Write(JoinPath(dir, "README.md"));
}

}  // namespace spinstrike

// A held-out test set for the ball detector (issue "The ball detector on footage it was not
// made for"): a stereo image-folder "video" with per-frame truth, which
// `spinstrike extract-dataset --left-video DIR/left --right-video DIR/right --timestamps
// DIR/timestamps.csv --stereo DIR/stereo.yml` reads, and footage_score scores.
//
//   build/bench/footage_testset --kind real|render --seed S --throws N --out DIR
//                               [--quality Q] [--bayer] [--ball orange|white|mixed]
//                               [--data DIR] [--scenario FILE]
//
// Kinds of footage:
//  - real: N flights drawn (seeded) from data/real/lfg-launcher (positions.csv, throws.csv),
//    seen by the real cameras 22276213 (left) and 22276209 (right) through their published
//    calibrations (cameras/, moved into the table frame as scripts/run-pipeline.sh does) and
//    composited onto those cameras' real frames (backgrounds/). 60 fps. The truth path (drawn
//    ball, its blur streak and truth.csv's centres) is a smooth fit of the ~380 Hz positions,
//    not the noisy samples (~1 cm, so ~5 px, of sample-to-sample jitter): the flight split at
//    its bounces (minima of z near the table), each piece a degree-3 (or, for a long piece
//    where it fits clearly better, 4) polynomial in time per axis by least squares with
//    outliers (> 3 cm) dropped, continuous at the bounces (FitPath; rms residuals ~1 cm, the
//    source's noise, on stderr). A flight ends early where the samples no longer support a
//    trusted fit (a hole > 60 ms, or low hops too fast for the samples). The drawn radius is
//    the 2 cm ball's apparent radius times a per-throw factor that puts the throw's radii into
//    4-12 px (stratified over the throws of one ball colour: small, medium, large), so the
//    figures cover the sizes a closer or longer-focus rig gives; the centres are the
//    projections of the smooth path.
//  - render: the project's renderer (spinstrike/render.hpp CameraRenderer, on the throws of
//    RunSimulation of --scenario, default configs/paper-scenario.yml) with other balls,
//    lights, ambient, noise and exposures per throw. stereo.yml is the scenario's true rig.
// Per throw (both kinds): a ball colour (orange family, hue 12-40 deg: red-orange to
// yellow-orange, with saturation and brightness jitter; or white / off-white), a Lambert
// light direction (elevation 20-85 deg, any azimuth), ambient 0.3-0.6, sensor noise sd 1-4
// grey levels, exposure 1-6 ms (motion blur over it). real also: a smooth multiplicative gain
// field (0.8-1.2) over each camera's background, per throw. Each frame gets fresh noise.
// 10-20 ball-free frames before every throw and after the last (they count false detections).
// Then optionally --bayer (RGGB mosaic, noise on the mosaic for real, OpenCV demosaic), and
// JPEG at --quality (default 85, OpenCV imencode, 4:2:0 chroma; 0 = PNG, lossless).
//
// Written into DIR:
//   left/frame_%06d.jpg, right/frame_%06d.jpg  the frames, numbered 0, 1, ... in time order
//   timestamps.csv        frame,t_ms — t_ms at MID-EXPOSURE (each throw has its own exposure),
//                         so extract-dataset must be run WITHOUT --exposure-ms: the detector's
//                         mid-exposure centre is then compared with the truth at mid-exposure
//   stereo.yml            the stereo calibration (SaveStereoCalibration, table frame, cm)
//   truth.csv             frame,t_ms,throw,ball,lu,lv,lr,l_visible,ru,rv,rr,r_visible, then
//                         exposure_ms,l_streak_px,r_streak_px,x_cm,y_cm,z_cm,l_contrast,
//                         r_contrast: the ball's true
//                         centre at mid-exposure and radius in raw (distorted) pixels; empty
//                         u/v/r when that camera has no ball (ball-free frame, behind the
//                         camera, the disc wholly outside the image, or beyond the lens
//                         model's fold-back radius); visible = 1 when the disc at the start,
//                         middle and end of the exposure lies wholly inside the image with
//                         1 px to spare (the disc and its blur streak); throw 0 and ball
//                         empty on ball-free frames;
//                         contrast = how much the ball stands out in that camera's image
//                         (grey levels, 0.01; empty where u is): the mean, over the pixels
//                         the swept ball covers for >= 50 % of the exposure (where a long
//                         streak leaves none, those covered for >= half the largest
//                         coverage), of the largest channel's |image - the same image without
//                         the ball|, both clipped to 0..255, before noise, Bayer and JPEG
//                         (real: the composite against the throw's background; render:
//                         RenderBallNoiseFree against the renderer's background(), the
//                         coverage from the projected discs). A white ball lit from behind
//                         over the dark table gives a few grey levels: such images cannot be
//                         detected (footage_score reports them apart, --min-contrast)
//   truth-detections.csv  the detections CSV (frame,t_ms,lu,lv,lr,ru,rv,rr) of the visible
//                         truth centres: extract-dataset --detections on it gives the dataset
//                         a perfect detector would give
//   throws.csv            per throw: its source and drawn settings (the set's provenance)
//   README.md             the command and these conventions
// Deterministic: the same arguments give the same images and CSVs (stereo.yml's provenance
// carries no time). Progress on stderr. Exit 2 on bad arguments, 1 on an unreadable input
// or a failed write (one line naming the file).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/render.hpp"
#include "spinstrike/rig_import.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFrameRateHz = 60.0;            // real: the paper's camera rate
constexpr double kBallRadiusCm = 2.0;            // real: a 40 mm ball
constexpr double kMinRadiusPx = 4.0, kMaxRadiusPx = 12.0;  // real: the drawn radii per throw
const char* kLeftSerial = "22276213";
const char* kRightSerial = "22276209";

struct Args {
  std::string kind, out, data_dir, scenario;
  std::uint64_t seed = 1;
  int throws = 0;
  int quality = 85;
  bool bayer = false;
  std::string ball = "mixed";
  std::string command;
};

const char* kUsage =
    "usage: footage_testset --kind real|render --seed S --throws N --out DIR [--quality Q (85; 0 = PNG)] [--bayer]"
    " [--ball orange|white|mixed] [--data DIR] [--scenario FILE]";

// Parses the command line; an Error says what is wrong (exit 2).
Result<Args> ParseArgs(int argc, char** argv) {
  Args a;
  a.data_dir = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/lfg-launcher";
  a.scenario = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml";
  for (int i = 0; i < argc; ++i) a.command += (i ? " " : "") + std::string(argv[i]);
  bool have_seed = false;
  auto integer = [](const std::string& flag, const std::string& text, long long lo, long long hi) -> Result<long long> {
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < lo || v > hi)
      return Error{flag + ": expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" +
                   text + "'"};
    return v;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f == "--bayer") {
      a.bayer = true;
      continue;
    }
    if (f == "-h" || f == "--help") return Error{kUsage};
    if (i + 1 >= argc) return Error{f + ": expected a value"};
    const std::string v = argv[++i];
    if (f == "--kind") {
      if (v != "real" && v != "render") return Error{"--kind: expected real or render, got '" + v + "'"};
      a.kind = v;
    } else if (f == "--seed") {
      auto n = integer(f, v, 0, 1LL << 40);
      if (!n) return n.error();
      a.seed = static_cast<std::uint64_t>(*n);
      have_seed = true;
    } else if (f == "--throws") {
      auto n = integer(f, v, 1, 300);
      if (!n) return n.error();
      a.throws = static_cast<int>(*n);
    } else if (f == "--quality") {
      auto n = integer(f, v, 0, 100);
      if (!n) return n.error();
      a.quality = static_cast<int>(*n);
    } else if (f == "--ball") {
      if (v != "orange" && v != "white" && v != "mixed") return Error{"--ball: expected orange, white or mixed"};
      a.ball = v;
    } else if (f == "--out") {
      a.out = v;
    } else if (f == "--data") {
      a.data_dir = v;
    } else if (f == "--scenario") {
      a.scenario = v;
    } else {
      return Error{"unknown argument '" + f + "' (" + kUsage + ")"};
    }
  }
  if (a.kind.empty()) return Error{"--kind: required (real or render)"};
  if (!have_seed) return Error{"--seed: required"};
  if (a.throws == 0) return Error{"--throws: required"};
  if (a.out.empty()) return Error{"--out: required"};
  return a;
}

// ---------------------------------------------------------------------------------------
// Per-throw looks

// How one throw looks: the ball, the light and the camera settings it is seen with.
struct Look {
  std::string ball;  // "orange" or "white" (truth.csv's ball column)
  cv::Vec3d bgr;     // fully lit ball colour, 0..255
  Eigen::Vector3d light_world = Eigen::Vector3d::UnitZ();  // unit, toward the light
  double ambient = 0.5, noise_sd = 2, exposure_ms = 4;
  double radius_factor = 1;  // real: drawn radius / true apparent radius
};

// A colour of the family: orange hue 12-40 deg (red-orange .. yellow-orange), saturation
// 0.75-1, value 0.8-1; white: saturation 0-0.1 (off-white tints), value 0.85-1.
cv::Vec3d BallColour(bool white, Rng& rng) {
  const double hue = white ? rng.Uniform(0, 60) : rng.Uniform(12, 40);
  const double sat = white ? rng.Uniform(0, 0.1) : rng.Uniform(0.75, 1.0);
  const double val = white ? rng.Uniform(0.85, 1.0) : rng.Uniform(0.8, 1.0);
  cv::Mat hsv(1, 1, CV_32FC3, cv::Scalar(hue, sat, val)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3f c = bgr.at<cv::Vec3f>(0, 0);
  return cv::Vec3d(255.0 * c[0], 255.0 * c[1], 255.0 * c[2]);
}

Look DrawLook(bool white, Rng& rng) {
  Look k;
  k.ball = white ? "white" : "orange";
  k.bgr = BallColour(white, rng);
  const double az = rng.Uniform(0, 2 * kPi), el = DegToRad(rng.Uniform(20, 85));
  k.light_world = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  k.ambient = rng.Uniform(0.3, 0.6);
  k.noise_sd = rng.Uniform(1, 4);
  k.exposure_ms = rng.Uniform(1, 6);
  return k;
}

// Whether throw i (0-based) has a white ball: --ball, or alternating from a seeded start.
bool WhiteBall(const std::string& ball, int i, bool white_first) {
  if (ball != "mixed") return ball == "white";
  return (i % 2 == 0) == white_first;
}

// ---------------------------------------------------------------------------------------
// Truth of one camera at one frame

// The normalised image radius beyond which the lens polynomial folds back (its radial
// mapping stops increasing), capped at 1.5 (PinholeCamera::Sees' cone); points beyond
// 0.95 of it are treated as not seen (the lfg lenses fold back inside the image corners).
double FoldRadius(const PinholeCamera& c) {
  double k[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (size_t i = 0; i < c.distortion.size() && i < 8; ++i) k[i] = c.distortion[i];
  double last = 0;
  for (double r = 0.005; r <= 1.5; r += 0.005) {
    const double r2 = r * r;
    const double rd = r * (1 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2) /
                      (1 + k[5] * r2 + k[6] * r2 * r2 + k[7] * r2 * r2 * r2);
    if (rd <= last) return r - 0.005;
    last = rd;
  }
  return 1.5;
}

// A camera with its fold-back limit.
struct Camera {
  PinholeCamera pin;
  double fold_r = 1.5;
  explicit Camera(const PinholeCamera& p) : pin(p), fold_r(FoldRadius(p)) {}
  // Pixel and apparent radius (x factor) of a ball at p_world_cm; false when not projectable.
  bool Disc(const Eigen::Vector3d& p_world_cm, double factor, double* u, double* v, double* r) const {
    const Eigen::Vector3d pc = pin.ToCamera(p_world_cm);
    if (pc.z() < 10.0 || std::hypot(pc.x(), pc.y()) > 0.95 * fold_r * pc.z()) return false;
    const Eigen::Vector2d uv = pin.ProjectCamera(pc);
    *u = uv.x();
    *v = uv.y();
    *r = factor * pin.ApparentRadiusPx(p_world_cm, kBallRadiusCm);
    return true;
  }
};

struct CamTruth {
  double u = kNaN, v = kNaN, r = kNaN, streak_px = kNaN;
  double contrast = kNaN;  // BallContrast, grey levels (set by the frame's drawing)
  bool visible = false;
  bool present() const { return std::isfinite(u); }
};

// The truth of one camera: the disc at mid-exposure, and whether the discs at the start,
// middle and end of the exposure (`sweep`, those inside the flight) all lie inside the image
// with 1 px to spare. radius_cm scales ApparentRadiusPx via factor (radius_cm / 2 cm).
CamTruth TruthOf(const Camera& cam, const std::optional<Eigen::Vector3d>& mid, const std::vector<Eigen::Vector3d>& ends,
                 double factor) {
  CamTruth t;
  if (!mid) return t;
  double u, v, r;
  if (!cam.Disc(*mid, factor, &u, &v, &r)) return t;
  const int w = cam.pin.width, h = cam.pin.height;
  if (u + r < -0.5 || v + r < -0.5 || u - r > w - 0.5 || v - r > h - 0.5) return t;  // wholly outside
  t.u = u;
  t.v = v;
  t.r = r;
  // Pixel (i, j) covers [i - 0.5, i + 0.5]: 1 px to spare is [0.5, w - 1.5].
  auto inside = [w, h](double uu, double vv, double rr) {
    return uu - rr >= 0.5 && vv - rr >= 0.5 && uu + rr <= w - 1.5 && vv + rr <= h - 1.5;
  };
  t.visible = inside(u, v, r) && ends.size() == 2;
  std::vector<Eigen::Vector2d> px;
  for (const auto& p : ends) {
    double eu, ev, er;
    if (!cam.Disc(p, factor, &eu, &ev, &er)) {
      t.visible = false;
      continue;
    }
    t.visible = t.visible && inside(eu, ev, er);
    px.emplace_back(eu, ev);
  }
  if (px.size() == 2) t.streak_px = (px[1] - px[0]).norm();
  return t;
}

// ---------------------------------------------------------------------------------------
// Post-processing and the writer

// An RGGB mosaic of a BGR image (CV_32FC3 in, CV_32FC1 out): R at even rows and columns,
// B at odd rows and columns, G elsewhere.
cv::Mat Mosaic(const cv::Mat& bgr_f) {
  cv::Mat m(bgr_f.size(), CV_32FC1);
  for (int y = 0; y < bgr_f.rows; ++y) {
    const cv::Vec3f* s = bgr_f.ptr<cv::Vec3f>(y);
    float* d = m.ptr<float>(y);
    for (int x = 0; x < bgr_f.cols; ++x) d[x] = s[x][(y % 2 == 0) ? (x % 2 == 0 ? 2 : 1) : (x % 2 == 0 ? 1 : 0)];
  }
  return m;
}

// OpenCV names Bayer patterns by the second row's second and third pixels: RGGB is "BG".
cv::Mat Demosaic(const cv::Mat& mosaic_8u) {
  cv::Mat out;
  cv::cvtColor(mosaic_8u, out, cv::COLOR_BayerBG2BGR);
  return out;
}

// The sensor: noise (sd grey levels, from a generator seeded per frame and camera) and
// optionally the Bayer mosaic, on a float BGR image (0..255, modified); returns CV_8UC3 in
// `out`. Buffers are reused from call to call (1.3 MP frames).
class Sensor {
 public:
  void Apply(cv::Mat& bgr_f, double noise_sd, bool bayer, std::uint64_t noise_seed, cv::Mat& out) {
    cv::RNG rng(noise_seed == 0 ? 1 : noise_seed);
    if (bayer) {
      mosaic_ = Mosaic(bgr_f);
      if (noise_sd > 0) {
        noise1_.create(mosaic_.size(), CV_32FC1);
        rng.fill(noise1_, cv::RNG::NORMAL, 0.0, noise_sd);
        mosaic_ += noise1_;
      }
      mosaic_.convertTo(mosaic8_, CV_8U);
      out = Demosaic(mosaic8_);
      return;
    }
    if (noise_sd > 0) {
      noise3_.create(bgr_f.size(), CV_32FC3);
      rng.fill(noise3_, cv::RNG::NORMAL, 0.0, noise_sd);
      bgr_f += noise3_;
    }
    bgr_f.convertTo(out, CV_8UC3);
  }

 private:
  cv::Mat mosaic_, mosaic8_, noise1_, noise3_;
};

std::uint64_t NoiseSeed(std::uint64_t seed, long long frame, int cam) {
  std::uint64_t h = 0xcbf29ce484222325ULL ^ seed;
  for (std::uint64_t x : {static_cast<std::uint64_t>(frame), static_cast<std::uint64_t>(cam)}) {
    h ^= x + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    h *= 0x100000001B3ULL;
  }
  return h;
}

// One frame pair's truth, as truth.csv writes it.
struct FrameTruthRow {
  double t_mid_ms = 0;  // mid-exposure, the timestamps' t_ms
  int throw_id = 0;     // 0: ball-free
  std::string ball;
  double exposure_ms = 0;
  CamTruth cam[2];
  Eigen::Vector3d p_mid = Eigen::Vector3d::Constant(kNaN);
};

// Writes the frame folders and the per-frame CSVs; files appear on Commit().
class FootageWriter {
 public:
  static Result<FootageWriter> Open(const Args& args) {
    FootageWriter w;
    w.out_ = args.out;
    w.quality_ = args.quality;
    w.bayer_ = args.bayer;
    for (const std::string& d : {args.out, JoinPath(args.out, "left"), JoinPath(args.out, "right")})
      if (Status s = EnsureDirectory(d); !s) return s.error();
    auto t = CsvWriter::Open(JoinPath(args.out, "timestamps.csv"), {"frame", "t_ms"}, 12);
    if (!t) return t.error();
    w.stamps_.emplace(std::move(*t));
    auto tr = CsvWriter::Open(JoinPath(args.out, "truth.csv"),
                              {"frame", "t_ms", "throw", "ball", "lu", "lv", "lr", "l_visible", "ru", "rv", "rr",
                               "r_visible", "exposure_ms", "l_streak_px", "r_streak_px", "x_cm", "y_cm", "z_cm",
                               "l_contrast", "r_contrast"},
                              12);
    if (!tr) return tr.error();
    w.truth_.emplace(std::move(*tr));
    auto d = CsvWriter::Open(JoinPath(args.out, "truth-detections.csv"),
                             {"frame", "t_ms", "lu", "lv", "lr", "ru", "rv", "rr"}, 12);
    if (!d) return d.error();
    w.dets_.emplace(std::move(*d));
    return w;
  }

  // Encodes the pair (CV_8UC3, already through the sensor) and records its truth.
  Status Write(const cv::Mat& left, const cv::Mat& right, const FrameTruthRow& f) {
    const long long frame = frames_;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06lld.%s", frame, quality_ == 0 ? "png" : "jpg");
    for (int c = 0; c < 2; ++c) {
      std::vector<uchar> buf;
      const cv::Mat& img = c == 0 ? left : right;
      const bool ok = quality_ == 0 ? cv::imencode(".png", img, buf)
                                    : cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, quality_});
      const std::string path = JoinPath(JoinPath(out_, c == 0 ? "left" : "right"), name);
      if (!ok) return Error{path + ": cannot encode"};
      std::ofstream file(path, std::ios::binary);
      file.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
      if (!file) return Error{path + ": cannot write"};
    }
    stamps_->Row({frame, f.t_mid_ms});
    const CamTruth& l = f.cam[0];
    const CamTruth& r = f.cam[1];
    auto contrast = [](const CamTruth& t) { return t.present() ? std::round(100.0 * t.contrast) / 100.0 : kNaN; };
    truth_->Row({frame, f.t_mid_ms, f.throw_id, f.ball, l.u, l.v, l.r, l.present() ? (l.visible ? 1 : 0) : 0, r.u, r.v,
                 r.r, r.present() ? (r.visible ? 1 : 0) : 0, f.exposure_ms, l.streak_px, r.streak_px, f.p_mid.x(),
                 f.p_mid.y(), f.p_mid.z(), contrast(l), contrast(r)});
    auto vis = [](const CamTruth& t, double x) { return t.visible ? x : kNaN; };
    dets_->Row({frame, f.t_mid_ms, vis(l, l.u), vis(l, l.v), vis(l, l.r), vis(r, r.u), vis(r, r.v), vis(r, r.r)});
    ++frames_;
    for (int c = 0; c < 2; ++c) {
      balls_[c] += f.cam[c].present();
      visible_[c] += f.cam[c].visible;
    }
    return Status::Ok();
  }

  Status Commit() {
    for (auto* w : {&*stamps_, &*truth_, &*dets_})
      if (Status s = w->Commit(); !s) return s;
    return Status::Ok();
  }
  long long frames() const { return frames_; }
  std::string BriefReport() const {
    std::ostringstream s;
    s << frames_ << " stereo frames; ball in view left " << balls_[0] << " (fully visible " << visible_[0]
      << "), right " << balls_[1] << " (" << visible_[1] << ")";
    return s.str();
  }

 private:
  std::string out_;
  int quality_ = 85;
  bool bayer_ = false;
  std::optional<CsvWriter> stamps_, truth_, dets_;
  long long frames_ = 0;
  long long balls_[2] = {0, 0}, visible_[2] = {0, 0};
};

// The per-throw record (throws.csv).
struct ThrowRecord {
  int id = 0;
  std::string source;  // real: "positions.csv throw K (file#index)"; render: "simulated throw K"
  Look look;
  long long first_frame = 0, last_frame = 0;
};

Status WriteThrowsAndReadme(const Args& args, const std::vector<ThrowRecord>& throws, const std::string& summary) {
  auto w = CsvWriter::Open(JoinPath(args.out, "throws.csv"),
                           {"throw", "source", "ball", "ball_b", "ball_g", "ball_r", "light_x", "light_y", "light_z",
                            "ambient", "noise_sd", "exposure_ms", "radius_factor", "first_frame", "last_frame"},
                           6);
  if (!w) return w.error();
  for (const ThrowRecord& t : throws) {
    const Look& k = t.look;
    w->Row({t.id, t.source, k.ball, k.bgr[0], k.bgr[1], k.bgr[2], k.light_world.x(), k.light_world.y(),
            k.light_world.z(), k.ambient, k.noise_sd, k.exposure_ms, k.radius_factor, t.first_frame, t.last_frame});
  }
  if (Status s = w->Commit(); !s) return s;
  std::ostringstream md;
  md << "# Detector test footage (" << args.kind << ", seed " << args.seed << ")\n\n"
     << "Made by `" << args.command << "` (bench/footage_testset.cpp says how).\n\n"
     << "- " << summary << ".\n"
     << "- Images: " << (args.bayer ? "RGGB Bayer mosaic and OpenCV demosaic, then " : "")
     << (args.quality == 0 ? std::string("PNG (lossless)") : "JPEG quality " + std::to_string(args.quality) + " (4:2:0)")
     << ".\n"
     << "- `timestamps.csv` t_ms is at mid-exposure: run extract-dataset without `--exposure-ms`.\n"
     << "- `truth.csv`: true mid-exposure centre and radius (raw pixels) per camera; visible = the disc over the "
        "whole exposure inside the image with 1 px to spare; empty where the camera has no ball; contrast = the "
        "mean largest-channel difference (grey levels, before noise and JPEG) the ball makes over the pixels it covers "
        "for >= half the exposure (a white ball lit from behind over the dark table: a few grey levels).\n"
     << "- `truth-detections.csv`: the visible truth as a detections CSV (`extract-dataset --detections`).\n"
     << "- `throws.csv`: each throw's source and drawn settings.\n";
  if (args.kind == "real")
    md << "- Drawn radii: the 2 cm ball's apparent radius times the throw's `radius_factor` (radii 4-12 px); the "
          "centres are the projections of a smooth fit of the real flight (per piece between bounces).\n";
  return WriteFileAtomically(JoinPath(args.out, "README.md"), md.str());
}

void Progress(const std::string& line) { std::cerr << "footage_testset: " << line << std::endl; }

// ---------------------------------------------------------------------------------------
// kind real: composited onto the real backgrounds

// One smooth piece of a flight between bounces: x, y and z each a polynomial in time, fitted
// by least squares to the piece's samples (those more than kOutlierCm from a first fit
// dropped, then refitted). The variable is s = (t - tc) / half: in [-1, 1] over the samples,
// or [0, 2] for a piece held to start at the previous piece's end (FitSamples).
struct Segment {
  double t0_ms = 0, t1_ms = 0;    // where the piece is used (positions.csv clock)
  double tc_ms = 0, half_ms = 1;  // s = (t - tc_ms) / half_ms
  Eigen::MatrixXd coef;           // (degree + 1) x 3: row k holds the s^k coefficients of x, y, z
  int used = 0, rejected = 0;     // samples fitted / dropped as outliers
  double rms_cm = 0;              // rms 3-D distance of the fitted samples from the fit
  int degree() const { return static_cast<int>(coef.rows()) - 1; }
  Eigen::Vector3d At(double t) const {
    const double s = (t - tc_ms) / half_ms;
    Eigen::Vector3d p = coef.row(coef.rows() - 1).transpose();
    for (Eigen::Index k = coef.rows() - 2; k >= 0; --k) p = p * s + coef.row(k).transpose();  // Horner
    return p;
  }
};

constexpr double kBounceBelowCm = 6.0;   // a bounce: a minimum of the smoothed z below this ...
constexpr double kBounceApartMs = 25.0;  // ... and the lowest within this time either side
constexpr double kOutlierCm = 3.0;       // samples this far from a first fit are dropped
constexpr double kBounceGuardMs = 8.0;   // first fits keep this far from a rough bounce time
// A segment is trusted (FitPath) with >= kMinSamples fitted samples, an rms residual <=
// kMaxRmsCm and, after a bounce, a miss <= kMaxMissCm there; the path ends at a hole in the
// samples longer than kMaxHoleMs (a bounce might hide in it).
constexpr int kMinSamples = 8;
constexpr double kMaxRmsCm = 2.5, kMaxHoleMs = 60.0, kMaxMissCm = 5.0;

// A flight of positions.csv: samples in time order (t from the flight's first sample), and
// the smooth path fitted to them (FitPath): one Segment per stretch between bounces.
struct Flight {
  int id = 0;
  std::string source;
  std::vector<double> t_ms;
  std::vector<Eigen::Vector3d> p_cm;
  std::vector<Segment> path;  // in time order; path[i].t1_ms == path[i + 1].t0_ms (a bounce)
  double bounce_miss_cm = 0;  // the largest miss at a bounce of the free fits on its sides (FitPath)
  double end_ms() const { return path.empty() ? t_ms.back() : path.back().t1_ms; }
  double duration_ms() const { return end_ms() - t_ms.front(); }
  // The smooth path at t (ms from the first sample); nullopt outside the path's span.
  std::optional<Eigen::Vector3d> At(double t) const {
    t += t_ms.front();
    if (t < t_ms.front() || t > end_ms()) return std::nullopt;
    for (const Segment& s : path)
      if (t <= s.t1_ms) return s.At(t);
    return path.back().At(t);
  }
};

// The least-squares fit of the samples of f with t in [lo, hi], of the given degree (lowered
// to leave >= 4 samples per coefficient), those farther than kOutlierCm from a first fit
// dropped and the rest refitted. With `start`, the fit is held to pass through it at lo
// (the previous segment's end at a bounce: the path is continuous). nullopt when fewer than
// 3 samples are in [lo, hi].
std::optional<Segment> FitSamples(const Flight& f, double lo, double hi, int degree,
                                  const std::optional<Eigen::Vector3d>& start) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < f.t_ms.size(); ++i)
    if (f.t_ms[i] >= lo && f.t_ms[i] <= hi) idx.push_back(i);
  if (idx.size() < 3) return std::nullopt;
  Segment s;
  s.t0_ms = lo;
  s.t1_ms = hi;
  // Held: s = (t - lo) / half, the constant term is `start`, the others are fitted.
  s.tc_ms = start ? lo : 0.5 * (f.t_ms[idx.front()] + f.t_ms[idx.back()]);
  s.half_ms = std::max(1.0, 0.5 * (f.t_ms[idx.back()] - f.t_ms[idx.front()]));
  const int k0 = start ? 1 : 0;  // the first fitted power
  for (int pass = 0; pass < 2; ++pass) {
    const int d = std::max(1, std::min(degree, static_cast<int>(idx.size()) / 4));
    const auto rows = static_cast<Eigen::Index>(idx.size());
    Eigen::MatrixXd A(rows, d + 1 - k0), B(rows, 3);
    for (Eigen::Index r = 0; r < rows; ++r) {
      const size_t i = idx[static_cast<size_t>(r)];
      const double x = (f.t_ms[i] - s.tc_ms) / s.half_ms;
      double xk = 1;
      for (int k = 0; k <= d; ++k, xk *= x)
        if (k >= k0) A(r, k - k0) = xk;
      B.row(r) = (start ? Eigen::Vector3d(f.p_cm[i] - *start) : f.p_cm[i]).transpose();
    }
    s.coef.resize(d + 1, 3);
    if (start) s.coef.row(0) = start->transpose();
    s.coef.bottomRows(d + 1 - k0) = A.colPivHouseholderQr().solve(B);
    double ss = 0;
    std::vector<size_t> kept;
    for (size_t i : idx) {
      const double e = (f.p_cm[i] - s.At(f.t_ms[i])).norm();
      ss += e * e;
      if (e <= kOutlierCm) kept.push_back(i);
    }
    s.used = static_cast<int>(idx.size());
    s.rms_cm = std::sqrt(ss / static_cast<double>(idx.size()));
    if (pass == 1 || kept.size() == idx.size() || kept.size() < 3) break;
    s.rejected = static_cast<int>(idx.size() - kept.size());
    idx = kept;
  }
  return s;
}

// The better of degree 3 and 4 on [lo, hi]: 4 only for a long stretch (>= 150 ms, where the
// drag bends the path most) and only where it lowers the rms residual by >= 5 % (the noise
// alone lowers it by ~1 %).
std::optional<Segment> FitStretch(const Flight& f, double lo, double hi,
                                  const std::optional<Eigen::Vector3d>& start = std::nullopt) {
  auto s3 = FitSamples(f, lo, hi, 3, start);
  if (!s3 || hi - lo < 150.0) return s3;
  auto s4 = FitSamples(f, lo, hi, 4, start);
  return s4 && s4->rms_cm < 0.95 * s3->rms_cm ? s4 : s3;
}

// Fits the flight's smooth path (f.path, f.bounce_miss_cm).
// Bounces: samples whose smoothed z (the median of the samples within 5 ms: robust to the
// odd 5 cm jump, and the raw z where the sampling is sparse, as it often is at a bounce) is
// below kBounceBelowCm and the lowest within kBounceApartMs either side. Each stretch between
// bounces is first fitted freely away from the rough bounce times (kBounceGuardMs); a bounce
// time is then where the fits on its two sides come closest (within 15 ms of the rough time:
// their z cross there; the distance left is the bounce's miss). Then each stretch is refitted
// on all its samples up to those times, the ones after a bounce held to start where the
// previous segment ends: the path is continuous, each segment used only on its side of a
// bounce, so an exposure spanning a bounce draws from both.
// The path ends at the first hole of > kMaxHoleMs in the samples, and before the first
// stretch whose fit is not trusted (kMinSamples, kMaxRmsCm, kMaxMissCm: too sparse, or the
// ball hopping in low bounces too fast for the samples, as at the end of some flights): the
// flight is drawn only that far.
void FitPath(Flight& f) {
  const size_t n = f.t_ms.size();
  std::vector<double> z(n);
  for (size_t i = 0, a = 0, b = 0; i < n; ++i) {
    while (f.t_ms[a] < f.t_ms[i] - 5.0) ++a;
    while (b + 1 < n && f.t_ms[b + 1] <= f.t_ms[i] + 5.0) ++b;
    std::vector<double> w;
    for (size_t j = a; j <= b; ++j) w.push_back(f.p_cm[j].z());
    std::sort(w.begin(), w.end());
    z[i] = w.size() % 2 ? w[w.size() / 2] : 0.5 * (w[w.size() / 2 - 1] + w[w.size() / 2]);
  }
  std::vector<double> rough;  // rough bounce times
  for (size_t i = 1; i + 1 < n; ++i) {
    if (z[i] >= kBounceBelowCm) continue;
    bool lowest = true;
    for (size_t j = 0; j < n && lowest; ++j)
      if (j != i && std::abs(f.t_ms[j] - f.t_ms[i]) <= kBounceApartMs && (z[j] < z[i] || (z[j] == z[i] && j < i)))
        lowest = false;
    if (lowest) rough.push_back(f.t_ms[i]);
  }
  // First fits, away from the rough bounces; then the bounce times from them.
  std::vector<double> cut = {f.t_ms.front()};
  for (double b : rough) cut.push_back(b);
  cut.push_back(f.t_ms.back());
  const size_t m = cut.size() - 1;  // stretches
  std::vector<std::optional<Segment>> first(m);
  for (size_t k = 0; k < m; ++k)
    first[k] = FitStretch(f, cut[k] + (k > 0 ? kBounceGuardMs : 0), cut[k + 1] - (k + 1 < m ? kBounceGuardMs : 0));
  std::vector<double> bounce = rough;
  std::vector<double> miss(rough.size(), std::numeric_limits<double>::infinity());
  for (size_t k = 0; k + 1 < m; ++k) {
    if (!first[k] || !first[k + 1]) continue;
    for (double t = rough[k] - 15.0; t <= rough[k] + 15.0; t += 0.05) {
      const double d = (first[k]->At(t) - first[k + 1]->At(t)).norm();
      if (d < miss[k]) miss[k] = d, bounce[k] = t;
    }
  }
  // Final fits on the whole stretches, up to the first untrusted one.
  f.path.clear();
  f.bounce_miss_cm = 0;
  for (size_t k = 0; k < m; ++k) {
    const double lo = k > 0 ? bounce[k - 1] : f.t_ms.front();
    double hi = k + 1 < m ? bounce[k] : f.t_ms.back();
    bool hole = false;  // the stretch ends at a hole: the path ends with it
    double prev = lo;
    for (double t : f.t_ms) {
      if (t <= lo || t > hi) continue;
      if (t - prev > kMaxHoleMs) {
        hi = prev, hole = true;
        break;
      }
      prev = t;
    }
    if (hi - lo < 1.0) break;  // a hole right after the bounce
    const double k_miss = k > 0 ? miss[k - 1] : 0.0;
    auto s = f.path.empty() ? FitStretch(f, lo, hi) : FitStretch(f, lo, hi, f.path.back().At(lo));
    const bool trusted = s && s->used >= kMinSamples && s->rms_cm <= kMaxRmsCm && k_miss <= kMaxMissCm;
    if (!trusted && !f.path.empty()) break;
    if (!s) break;  // never: the first stretch holds the first samples
    f.bounce_miss_cm = std::max(f.bounce_miss_cm, k_miss);
    f.path.push_back(*s);
    if (!trusted || hole) break;  // an untrusted first stretch: the flight is that stretch
  }
}

// One line on a flight's path: its segments' spans, degrees, rms residuals and outliers.
std::string PathSummary(const Flight& f) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "smooth path of flight " << f.id << ": " << f.path.size() << " segment(s), miss at bounces " << f.bounce_miss_cm
    << " cm;";
  for (const Segment& s : f.path) {
    o.precision(0);
    o << " [" << s.t0_ms - f.t_ms.front() << "-" << s.t1_ms - f.t_ms.front() << " ms deg " << s.degree() << " rms ";
    o.precision(2);
    o << s.rms_cm << " cm, " << s.used << " samples";
    if (s.rejected) o << ", " << s.rejected << " dropped";
    o << "]";
  }
  if (f.end_ms() < f.t_ms.back()) {
    o.precision(0);
    o << "; last " << f.t_ms.back() - f.end_ms() << " ms not drawn (untrusted fit)";
  }
  return o.str();
}

// Reads throws.csv and positions.csv: every flight (rows of positions.csv in throw order,
// n_points each, starting at t_first_ms).
Result<std::vector<Flight>> ReadFlights(const std::string& dir) {
  auto th = CsvReader::Open(JoinPath(dir, "throws.csv"), {"throw", "source_file", "source_index", "t_first_ms", "n_points"});
  if (!th) return th.error();
  std::vector<Flight> flights;
  std::vector<int> counts;
  while (true) {
    auto more = th->Next();
    if (!more) return more.error();
    if (!*more) break;
    auto id = th->FiniteNumber(th->Column("throw"));
    auto n = th->FiniteNumber(th->Column("n_points"));
    if (!id) return id.error();
    if (!n) return n.error();
    Flight f;
    f.id = static_cast<int>(*id);
    f.source = th->Text(th->Column("source_file")) + "#" + th->Text(th->Column("source_index"));
    flights.push_back(f);
    counts.push_back(static_cast<int>(*n));
  }
  auto pos = CsvReader::Open(JoinPath(dir, "positions.csv"), {"t_ms", "x_cm", "y_cm", "z_cm"});
  if (!pos) return pos.error();
  const int ct = pos->Column("t_ms"), cx = pos->Column("x_cm"), cy = pos->Column("y_cm"), cz = pos->Column("z_cm");
  for (size_t k = 0; k < flights.size(); ++k) {
    for (int j = 0; j < counts[k]; ++j) {
      auto more = pos->Next();
      if (!more) return more.error();
      if (!*more) return Error{pos->file() + ": ends before throw " + std::to_string(flights[k].id) + "'s points"};
      double v[4];
      const int cols[4] = {ct, cx, cy, cz};
      for (int c = 0; c < 4; ++c) {
        auto x = pos->Number(cols[c]);
        if (!x) return x.error();
        v[c] = *x;
      }
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) || !std::isfinite(v[3])) continue;
      if (!flights[k].t_ms.empty() && v[0] <= flights[k].t_ms.back()) continue;  // keep time strictly increasing
      flights[k].t_ms.push_back(v[0]);
      flights[k].p_cm.emplace_back(v[1], v[2], v[3]);
    }
    if (flights[k].t_ms.size() < 2) return Error{pos->file() + ": throw " + std::to_string(flights[k].id) + " has < 2 points"};
  }
  return flights;
}

// A camera of the lfg rig in the table frame (X = -(x - 0.396 m), Y = -(y - 0.366 m), Z = z;
// data/real/lfg-launcher/README.md, as import-rig --world-from-source in run-pipeline.sh).
Result<PinholeCamera> LfgCamera(const std::string& dir, const std::string& serial) {
  auto c = ImportCameraCalibration(JoinPath(dir, "cameras/" + serial + "_calibration.yaml"), serial, 100.0);
  if (!c) return c.error();
  RigGeometry rig;
  rig.cameras.push_back(c->camera);
  Eigen::Isometry3d world_from_source = Eigen::Isometry3d::Identity();
  world_from_source.linear() = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  world_from_source.translation() = Eigen::Vector3d(39.6, 36.6, 0);
  TransformRig(rig, world_from_source);
  const RigCamera& rc = rig.cameras[0];
  PinholeCamera p;
  p.K = rc.K;
  p.distortion = rc.D;
  p.R_cam_from_world = rc.cam_from_world.linear();
  p.t_cam_from_world_cm = rc.cam_from_world.translation();
  p.width = rc.image_width;
  p.height = rc.image_height;
  return p;
}

// A smooth multiplicative gain in [0.8, 1.2] over a w x h image (a 5 x 4 grid of random
// gains, bicubic), CV_32FC1.
cv::Mat GainField(int w, int h, Rng& rng) {
  cv::Mat grid(4, 5, CV_32FC1), gain;
  for (int y = 0; y < grid.rows; ++y)
    for (int x = 0; x < grid.cols; ++x) grid.at<float>(y, x) = static_cast<float>(rng.Uniform(0.8, 1.2));
  cv::resize(grid, gain, cv::Size(w, h), 0, 0, cv::INTER_CUBIC);
  cv::min(cv::max(gain, 0.8), 1.2, gain);
  return gain;
}

// One disc of the exposure sweep: centre and radius in pixels.
struct Disc {
  double u, v, r;
};

// The pixels a swept ball can touch: the discs' bounding box plus one pixel, inside the image
// (inclusive bounds; empty when x0 > x1 or y0 > y1).
void SweepBox(const std::vector<Disc>& sweep, cv::Size image, int& x0, int& y0, int& x1, int& y1) {
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (const Disc& d : sweep) {
    u0 = std::min(u0, d.u - d.r);
    v0 = std::min(v0, d.v - d.r);
    u1 = std::max(u1, d.u + d.r);
    v1 = std::max(v1, d.v + d.r);
  }
  x0 = std::max(0, static_cast<int>(std::floor(u0)) - 1);
  x1 = std::min(image.width - 1, static_cast<int>(std::ceil(u1)) + 1);
  y0 = std::max(0, static_cast<int>(std::floor(v0)) - 1);
  y1 = std::min(image.height - 1, static_cast<int>(std::ceil(v1)) + 1);
}

// Composites a Lambert-shaded ball swept over `sweep` (equal shares of the exposure; a
// sample outside the flight is simply absent) onto img (CV_32FC3, 0..255), 4 x 4
// supersampled. The light (camera frame, unit, toward the light) shades the sphere's
// visible hemisphere, whose normal at disc offset (dx, dy) is (dx, dy, -sqrt(1 - d2)).
void DrawBall(cv::Mat& img, const std::vector<Disc>& sweep, int samples, const cv::Vec3d& bgr, double ambient,
              const Eigen::Vector3d& light_cam) {
  if (sweep.empty()) return;
  int x0, y0, x1, y1;
  SweepBox(sweep, img.size(), x0, y0, x1, y1);
  constexpr int ss = 4;
  const double n = static_cast<double>(ss * ss * samples);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      double cover = 0;
      cv::Vec3d lit(0, 0, 0);
      for (const Disc& d : sweep)
        for (int i = 0; i < ss; ++i)
          for (int j = 0; j < ss; ++j) {
            const double px = x + (i + 0.5) / ss - 0.5, py = y + (j + 0.5) / ss - 0.5;
            const double dx = (px - d.u) / d.r, dy = (py - d.v) / d.r, d2 = dx * dx + dy * dy;
            if (d2 > 1) continue;
            const double ndotl = dx * light_cam.x() + dy * light_cam.y() - std::sqrt(1 - d2) * light_cam.z();
            lit += bgr * (ambient + (1 - ambient) * std::max(0.0, ndotl));
            cover += 1;
          }
      if (cover == 0) continue;
      const float a = static_cast<float>(cover / n);
      cv::Vec3f& p = img.at<cv::Vec3f>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = (1 - a) * p[c] + static_cast<float>(lit[c] / n);
    }
}

// truth.csv's contrast of the ball in one image: the mean, over the pixels the swept ball
// (`sweep`, each disc 1/samples of the exposure, as DrawBall) covers for >= 50 % of the
// exposure (4 x 4 supersampled; where a long streak leaves no such pixel, those covered for
// >= half the largest coverage), of the largest channel's |with - without| (CV_32FC3, both
// clipped to 0..255). NaN when the sweep covers no pixel of the image.
double BallContrast(const cv::Mat& with, const cv::Mat& without, const std::vector<Disc>& sweep, int samples) {
  if (sweep.empty() || samples <= 0) return kNaN;
  int x0, y0, x1, y1;
  SweepBox(sweep, with.size(), x0, y0, x1, y1);
  constexpr int ss = 4;
  const double n = static_cast<double>(ss * ss * samples);
  std::vector<std::pair<double, double>> px;  // coverage, largest channel difference
  double most = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      int cover = 0;
      for (const Disc& d : sweep)
        for (int i = 0; i < ss; ++i)
          for (int j = 0; j < ss; ++j) {
            const double dx = (x + (i + 0.5) / ss - 0.5 - d.u) / d.r, dy = (y + (j + 0.5) / ss - 0.5 - d.v) / d.r;
            cover += dx * dx + dy * dy <= 1;
          }
      if (cover == 0) continue;
      const cv::Vec3f a = with.at<cv::Vec3f>(y, x), b = without.at<cv::Vec3f>(y, x);
      double diff = 0;
      for (int c = 0; c < 3; ++c)
        diff = std::max(diff, std::fabs(std::clamp(static_cast<double>(a[c]), 0.0, 255.0) -
                                        std::clamp(static_cast<double>(b[c]), 0.0, 255.0)));
      px.emplace_back(cover / n, diff);
      most = std::max(most, cover / n);
    }
  const double least = most >= 0.5 ? 0.5 : 0.5 * most;
  double sum = 0;
  int count = 0;
  for (const auto& [cover, diff] : px)
    if (cover >= least) {
      sum += diff;
      ++count;
    }
  return count ? sum / count : kNaN;
}

// One throw of the real footage: its flight, look, sampling phase and idle frames before it.
struct RealThrow {
  const Flight* flight = nullptr;
  Look look;
  double phase_ms = 0;  // flight time of the first frame's exposure start
  int frames = 0;       // frames with the exposure wholly inside the flight
  int idle_before = 0;
  cv::Mat background[2];  // the camera's real frame times this throw's gain field, CV_32FC3
};

int RunReal(const Args& args) {
  const double period_ms = 1000.0 / kFrameRateHz;
  auto flights = ReadFlights(args.data_dir);
  if (!flights) {
    std::cerr << "footage_testset: " << flights.error().message << "\n";
    return 1;
  }
  if (args.throws > static_cast<int>(flights->size())) {
    std::cerr << "footage_testset: --throws: at most " << flights->size() << " flights in " << args.data_dir << "\n";
    return 2;
  }
  // Every flight's smooth path (the drawn ball and the truth follow it), and how well the
  // paths fit over all flights: the segments' rms residuals (the source's noise, ~1 cm in
  // 3-D), the largest miss at a bounce, and the flights whose path ends early.
  {
    std::vector<double> rms;
    double worst_rms = 0, worst_miss = 0, cut_ms = 0;
    int worst_rms_flight = 0, worst_miss_flight = 0, cut = 0;
    for (Flight& f : *flights) {
      FitPath(f);
      for (const Segment& s : f.path) {
        if (s.rms_cm > worst_rms) worst_rms = s.rms_cm, worst_rms_flight = f.id;
        rms.push_back(s.rms_cm);
      }
      if (f.bounce_miss_cm > worst_miss) worst_miss = f.bounce_miss_cm, worst_miss_flight = f.id;
      if (f.end_ms() < f.t_ms.back()) ++cut, cut_ms += f.t_ms.back() - f.end_ms();
    }
    std::sort(rms.begin(), rms.end());
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(2);
    o << "smooth paths of " << flights->size() << " flights: " << rms.size() << " segments, rms residual median "
      << rms[rms.size() / 2] << " cm, 95 % " << rms[rms.size() * 95 / 100] << " cm, max " << worst_rms << " cm (flight "
      << worst_rms_flight << "); largest miss at a bounce " << worst_miss << " cm (flight " << worst_miss_flight << "); "
      << cut << " flights end early (untrusted fits), by ";
    o.precision(0);
    o << cut_ms / std::max(1, cut) << " ms on average";
    Progress(o.str());
  }
  std::vector<Camera> cams;
  std::vector<cv::Mat> backgrounds;
  std::vector<std::string> inputs = {JoinPath(args.data_dir, "positions.csv"), JoinPath(args.data_dir, "throws.csv")};
  for (const char* serial : {kLeftSerial, kRightSerial}) {
    auto p = LfgCamera(args.data_dir, serial);
    if (!p) {
      std::cerr << "footage_testset: " << p.error().message << "\n";
      return 1;
    }
    const std::string bg_path = JoinPath(args.data_dir, std::string("backgrounds/") + serial + ".jpg");
    cv::Mat bg = cv::imread(bg_path, cv::IMREAD_COLOR);
    if (bg.empty()) {
      std::cerr << "footage_testset: " << bg_path << ": cannot read\n";
      return 1;
    }
    if (bg.cols != p->width || bg.rows != p->height) {
      std::cerr << "footage_testset: " << bg_path << ": " << bg.cols << "x" << bg.rows << ", the calibration says "
                << p->width << "x" << p->height << "\n";
      return 1;
    }
    cams.emplace_back(*p);
    cv::Mat f;
    bg.convertTo(f, CV_32FC3);
    backgrounds.push_back(f);
    inputs.push_back(JoinPath(args.data_dir, std::string("cameras/") + serial + "_calibration.yaml"));
    inputs.push_back(bg_path);
  }
  // stereo.yml: the two cameras' true (published) calibration in the table frame.
  StereoRig rig{cams[0].pin, cams[1].pin, 0.0};
  StereoCalibration calib = rig.ToCalibration();
  calib.provenance = MakeProvenance(args.command, inputs);
  calib.provenance.created_utc = "";
  if (Status s = EnsureDirectory(args.out); !s) {
    std::cerr << "footage_testset: " << s.error().message << "\n";
    return 1;
  }
  if (Status s = SaveStereoCalibration(JoinPath(args.out, "stereo.yml"), calib); !s) {
    std::cerr << "footage_testset: " << s.error().message << "\n";
    return 1;
  }

  // Draw every throw's flight and look first (the idle frames before a throw use its look).
  Rng rng(args.seed * 0x9E3779B97F4A7C15ULL + 17);
  std::vector<int> order(flights->size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  for (size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[static_cast<size_t>(rng.Index(static_cast<int>(i + 1)))]);
  const bool white_first = rng.Uniform() < 0.5;
  std::vector<RealThrow> plan(static_cast<size_t>(args.throws));
  int per_colour[2] = {0, 0};
  for (int i = 0; i < args.throws; ++i) {
    RealThrow& t = plan[static_cast<size_t>(i)];
    t.flight = &(*flights)[static_cast<size_t>(order[static_cast<size_t>(i)])];
    const bool white = WhiteBall(args.ball, i, white_first);
    t.look = DrawLook(white, rng);
    t.phase_ms = rng.Uniform(0, period_ms);
    t.idle_before = 10 + rng.Index(11);
    t.frames = static_cast<int>(std::floor((t.flight->duration_ms() - t.phase_ms - t.look.exposure_ms) / period_ms)) + 1;
    for (int c = 0; c < 2; ++c) {
      const cv::Mat gain = GainField(backgrounds[static_cast<size_t>(c)].cols, backgrounds[static_cast<size_t>(c)].rows, rng);
      cv::Mat g3;
      cv::merge(std::vector<cv::Mat>{gain, gain, gain}, g3);
      t.background[c] = backgrounds[static_cast<size_t>(c)].mul(g3);
    }
    // The radius factor: the throw's true radii (mid-exposure, frames where a camera sees the
    // whole disc) into 4-12 px, at a stratified place p in [0, 1) of the allowed range.
    double r_min = 1e9, r_max = 0;
    for (int k = 0; k < t.frames; ++k) {
      const auto mid = t.flight->At(t.phase_ms + k * period_ms + 0.5 * t.look.exposure_ms);
      for (const Camera& cam : cams) {
        const CamTruth ct = TruthOf(cam, mid, {}, 1.0);
        if (!ct.present() || ct.u - ct.r < 0 || ct.v - ct.r < 0 || ct.u + ct.r > cam.pin.width - 1 ||
            ct.v + ct.r > cam.pin.height - 1)
          continue;
        r_min = std::min(r_min, ct.r);
        r_max = std::max(r_max, ct.r);
      }
    }
    const double p = ((per_colour[white]++ % 3) + rng.Uniform()) / 3.0;
    if (r_max > 0) {
      const double lo = kMinRadiusPx / r_min, hi = kMaxRadiusPx / r_max;
      t.look.radius_factor = lo <= hi ? lo * std::pow(hi / lo, p) : std::sqrt(lo * hi);
    }
  }

  auto writer = FootageWriter::Open(args);
  if (!writer) {
    std::cerr << "footage_testset: " << writer.error().message << "\n";
    return 1;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ThrowRecord> records;
  long long frame = 0;  // frame index on the footage's clock (t = frame * period)
  Sensor sensor;
  cv::Mat work[2], out[2];  // reused frame buffers
  auto write_frame = [&](const RealThrow& t, int throw_id, std::optional<double> flight_t0) -> Status {
    const double t_start = static_cast<double>(frame) * period_ms, e = t.look.exposure_ms;
    FrameTruthRow row;
    row.t_mid_ms = t_start + 0.5 * e;
    row.exposure_ms = e;
    cv::Mat* img = work;
    for (int c = 0; c < 2; ++c) t.background[c].copyTo(img[c]);
    if (flight_t0) {
      row.throw_id = throw_id;
      row.ball = t.look.ball;
      const auto mid = t.flight->At(*flight_t0 + 0.5 * e);
      if (mid) row.p_mid = *mid;
      std::vector<Eigen::Vector3d> ends;
      for (double s : {0.0, e})
        if (auto p = t.flight->At(*flight_t0 + s)) ends.push_back(*p);
      for (int c = 0; c < 2; ++c) {
        const Camera& cam = cams[static_cast<size_t>(c)];
        row.cam[c] = TruthOf(cam, mid, ends, t.look.radius_factor);
        if (!row.cam[c].present()) continue;
        // Enough sweep samples for a step of <= 0.5 px along the streak.
        const double streak = std::isfinite(row.cam[c].streak_px) ? row.cam[c].streak_px : 0.0;
        const int n = std::clamp(static_cast<int>(std::ceil(streak / 0.5)) + 1, 8, 64);
        std::vector<Disc> sweep;
        for (int k = 0; k < n; ++k) {
          double u, v, r;
          const auto p = t.flight->At(*flight_t0 + e * (k + 0.5) / n);
          if (p && cam.Disc(*p, t.look.radius_factor, &u, &v, &r)) sweep.push_back({u, v, r});
        }
        const Eigen::Vector3d light_cam = cam.pin.R_cam_from_world * t.look.light_world;
        DrawBall(img[c], sweep, n, t.look.bgr, t.look.ambient, light_cam);
        row.cam[c].contrast = BallContrast(img[c], t.background[c], sweep, n);
      }
    }
    for (int c = 0; c < 2; ++c) sensor.Apply(img[c], t.look.noise_sd, args.bayer, NoiseSeed(args.seed, frame, c), out[c]);
    ++frame;
    return writer->Write(out[0], out[1], row);
  };
  for (int i = 0; i < args.throws; ++i) {
    const RealThrow& t = plan[static_cast<size_t>(i)];
    for (int k = 0; k < t.idle_before; ++k)
      if (Status s = write_frame(t, 0, std::nullopt); !s) {
        std::cerr << "footage_testset: " << s.error().message << "\n";
        return 1;
      }
    ThrowRecord rec;
    rec.id = i + 1;
    rec.source = "lfg flight " + std::to_string(t.flight->id) + " (" + t.flight->source + ")";
    rec.look = t.look;
    rec.first_frame = frame;
    for (int k = 0; k < t.frames; ++k)
      if (Status s = write_frame(t, i + 1, t.phase_ms + k * period_ms); !s) {
        std::cerr << "footage_testset: " << s.error().message << "\n";
        return 1;
      }
    rec.last_frame = frame - 1;
    records.push_back(rec);
    Progress(PathSummary(*t.flight));
    Progress("throw " + std::to_string(i + 1) + "/" + std::to_string(args.throws) + " (" + rec.source + ", " +
             t.look.ball + ", radius x" + std::to_string(t.look.radius_factor).substr(0, 4) + "): frames " +
             std::to_string(rec.first_frame) + "-" + std::to_string(rec.last_frame));
  }
  // Ball-free frames after the last throw too.
  const RealThrow& last = plan.back();
  const int tail = 10 + rng.Index(11);
  for (int k = 0; k < tail; ++k)
    if (Status s = write_frame(last, 0, std::nullopt); !s) {
      std::cerr << "footage_testset: " << s.error().message << "\n";
      return 1;
    }
  if (Status s = writer->Commit(); !s) {
    std::cerr << "footage_testset: " << s.error().message << "\n";
    return 1;
  }
  const std::string summary = "real: " + std::to_string(args.throws) + " lfg flights on cameras " + kLeftSerial +
                              " (left) and " + kRightSerial + " (right), " + writer->BriefReport();
  if (Status s = WriteThrowsAndReadme(args, records, summary); !s) {
    std::cerr << "footage_testset: " << s.error().message << "\n";
    return 1;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Progress(summary + " in " + std::to_string(static_cast<int>(secs + 0.5)) + " s -> " + args.out);
  return 0;
}

// ---------------------------------------------------------------------------------------
// kind render: the project's renderer with other looks

// Renders the frames of RunSimulation as they come: every frame with a throw in flight,
// 10-20 idle frames before each throw (from the log's idle frames just before it) and after
// the last. A throw's look is drawn when its first frame arrives; its renderers (one per
// camera: CameraRenderer with the look's RenderOptions) render it and the idle frames
// before it.
class RenderedFootage {
 public:
  RenderedFootage(const Args& args, const Scenario& scenario, FootageWriter* writer)
      : args_(args), scenario_(scenario), rig_(MakeRig(scenario.rig)), writer_(writer), rng_(args.seed * 31 + 7),
        cams_{Camera(rig_.left), Camera(rig_.right)} {
    white_first_ = rng_.Uniform() < 0.5;
    idle_wanted_ = 10 + rng_.Index(11);
  }

  Status OnFrame(const FrameTruth& ft) {
    if (ft.ball == nullptr) {
      if (tail_ > 0) {
        --tail_;
        return Render(ft);
      }
      idle_.push_back(ft);
      while (idle_.size() > 20) idle_.pop_front();
      return Status::Ok();
    }
    if (ft.ball->index != current_) {
      current_ = ft.ball->index;
      if (Status s = StartThrow(); !s) return s;
      for (size_t k = idle_.size() > static_cast<size_t>(idle_wanted_) ? idle_.size() - static_cast<size_t>(idle_wanted_) : 0;
           k < idle_.size(); ++k)
        if (Status s = Render(idle_[k]); !s) return s;
      idle_.clear();
      idle_wanted_ = 10 + rng_.Index(11);
      records_.push_back({current_, "simulated throw " + std::to_string(current_) + " (" + ToString(ft.ball->spin) + ")",
                          look_, writer_->frames(), 0});
    }
    if (Status s = Render(ft); !s) return s;
    records_.back().last_frame = writer_->frames() - 1;
    tail_ = ft.ball->index == last_throw_ ? idle_wanted_ : 0;
    return Status::Ok();
  }

  void set_last_throw(int n) { last_throw_ = n; }
  const std::vector<ThrowRecord>& records() const { return records_; }

 private:
  Status StartThrow() {
    const int i = current_ - 1;
    look_ = DrawLook(WhiteBall(args_.ball, i, white_first_), rng_);
    RenderOptions o;
    o.noise_sd = look_.noise_sd;
    o.exposure_ms = look_.exposure_ms;
    o.frame_period_ms = 1000.0 / scenario_.rig.fps;
    o.light_dir_world = look_.light_world;
    o.ambient = look_.ambient;
    o.ball_bgr = look_.bgr;
    o.motion_samples = 12;
    if (Violations v = o.Validate(); !v.empty()) return ViolationError("render options of throw " + std::to_string(current_), v);
    auto l = CameraRenderer::Create(rig_.left, scenario_.geometry, o);
    if (!l) return l.error();
    auto r = CameraRenderer::Create(rig_.right, scenario_.geometry, o);
    if (!r) return r.error();
    left_.emplace(std::move(*l));
    right_.emplace(std::move(*r));
    options_ = o;
    Progress("throw " + std::to_string(current_) + "/" + std::to_string(last_throw_) + ": " + look_.ball + " ball, exposure " +
             std::to_string(look_.exposure_ms).substr(0, 4) + " ms, noise " + std::to_string(look_.noise_sd).substr(0, 4));
    return Status::Ok();
  }

  Status Render(const FrameTruth& ft) {
    const double e = options_.exposure_ms;
    const int n = options_.motion_samples;
    const double radius_cm = MToCm(scenario_.ball.radius_m);
    FrameTruthRow row;
    row.t_mid_ms = ft.t_left_ms + 0.5 * e;
    row.exposure_ms = e;
    if (ft.ball) {
      row.throw_id = ft.ball->index;
      row.ball = look_.ball;
    }
    cv::Mat img[2];
    for (int c = 0; c < 2; ++c) {
      const double t = c == 0 ? ft.t_left_ms : ft.t_right_ms;
      const CameraRenderer& cr = c == 0 ? *left_ : *right_;
      img[c] = cr.RenderBall(ExposureSamples(ft.ball, t, e, n), n, radius_cm, NoiseSeed(args_.seed, writer_->frames(), c));
      if (!ft.ball) continue;
      const auto mid = ExposureSamples(ft.ball, t + e / 2, 0.0, 1);
      // Two samples over [t - e/2, t + 3e/2] fall at t and t + e: the exposure's ends.
      const auto ends = ExposureSamples(ft.ball, t - e / 2, e * 2, 2);
      std::optional<Eigen::Vector3d> m;
      if (!mid.empty()) m = mid[0];
      if (c == 0 && m) row.p_mid = *m;
      row.cam[c] = TruthOf(cams_[c], m, ends, radius_cm / kBallRadiusCm);
      if (row.cam[c].present()) row.cam[c].contrast = Contrast(cr, ft.ball, t, e, n, radius_cm);
    }
    if (args_.bayer)
      for (auto& im : img) {
        cv::Mat f;
        im.convertTo(f, CV_32FC3);
        cv::Mat m8;
        Mosaic(f).convertTo(m8, CV_8U);
        im = Demosaic(m8);
      }
    return writer_->Write(img[0], img[1], row);
  }

  // truth.csv's contrast (BallContrast): the noise-free frame against the renderer's
  // background, the coverage from the discs as RenderBallNoiseFree projects them.
  static double Contrast(const CameraRenderer& cr, const SimulatedThrow* ball, double t, double e, int n,
                         double radius_cm) {
    const auto samples = ExposureSamples(ball, t, e, n);
    const PinholeCamera& pin = cr.camera();
    std::vector<Disc> sweep;
    for (const Eigen::Vector3d& p : samples) {
      const Eigen::Vector3d pc = pin.ToCamera(p);
      if (!(pc.z() > radius_cm + 1.0) || std::hypot(pc.x(), pc.y()) > 1.5 * pc.z()) continue;
      const Eigen::Vector2d uv = pin.ProjectCamera(pc);
      const double r = pin.ApparentRadiusPx(p, radius_cm);
      if (uv.allFinite() && std::isfinite(r) && r > 0) sweep.push_back({uv.x(), uv.y(), r});
    }
    if (sweep.empty()) return kNaN;
    return BallContrast(cr.RenderBallNoiseFree(samples, n, radius_cm), cr.background(), sweep, n);
  }

  const Args& args_;
  const Scenario& scenario_;
  StereoRig rig_;
  FootageWriter* writer_;
  Rng rng_;
  Camera cams_[2];
  bool white_first_ = false;
  int idle_wanted_ = 10;
  std::deque<FrameTruth> idle_;
  int tail_ = 0, current_ = 0, last_throw_ = 0;
  Look look_;
  RenderOptions options_;
  std::optional<CameraRenderer> left_, right_;
  std::vector<ThrowRecord> records_;
};

int RunRender(const Args& args) {
  auto scenario = LoadScenario(args.scenario);
  if (!scenario) {
    std::cerr << "footage_testset: " << scenario.error().message << "\n";
    return 1;
  }
  auto writer = FootageWriter::Open(args);
  if (!writer) {
    std::cerr << "footage_testset: " << writer.error().message << "\n";
    return 1;
  }
  StereoCalibration calib = MakeRig(scenario->rig).ToCalibration();
  calib.provenance = MakeProvenance(args.command, {args.scenario});
  calib.provenance.created_utc = "";
  if (Status s = SaveStereoCalibration(JoinPath(args.out, "stereo.yml"), calib); !s) {
    std::cerr << "footage_testset: " << s.error().message << "\n";
    return 1;
  }
  const auto t0 = std::chrono::steady_clock::now();
  RenderedFootage footage(args, *scenario, &*writer);
  footage.set_last_throw(args.throws);
  SimulationOptions opt;
  opt.out_dir = JoinPath(args.out, "sim");  // the simulator's own logs and truth, for reference
  opt.throws = args.throws;
  opt.seed = static_cast<long long>(args.seed);
  opt.command_line = args.command;
  opt.on_frame = [&footage](const FrameTruth& ft) { return footage.OnFrame(ft); };
  if (Status s = EnsureDirectory(opt.out_dir); !s) {
    std::cerr << "footage_testset: " << s.error().message << "\n";
    return 1;
  }
  auto sim = RunSimulation(*scenario, opt);
  if (!sim) {
    std::cerr << "footage_testset: " << sim.error().message << "\n";
    return 1;
  }
  if (Status s = writer->Commit(); !s) {
    std::cerr << "footage_testset: " << s.error().message << "\n";
    return 1;
  }
  const std::string summary = "render: " + std::to_string(args.throws) + " throws of " + args.scenario + " (seed " +
                              std::to_string(args.seed) + "), " + writer->BriefReport();
  if (Status s = WriteThrowsAndReadme(args, footage.records(), summary); !s) {
    std::cerr << "footage_testset: " << s.error().message << "\n";
    return 1;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Progress(summary + " in " + std::to_string(static_cast<int>(secs + 0.5)) + " s -> " + args.out);
  return 0;
}

}  // namespace
}  // namespace spinstrike

int main(int argc, char** argv) {
  auto args = spinstrike::ParseArgs(argc, argv);
  if (!args) {
    std::cerr << "footage_testset: " << args.error().message << "\n";
    return 2;
  }
  return args->kind == "real" ? spinstrike::RunReal(*args) : spinstrike::RunRender(*args);
}

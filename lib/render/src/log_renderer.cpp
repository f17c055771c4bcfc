// Rendering a simulation's log frame by frame into PNG folders or lossless videos.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <sstream>

#include "spinstrike/render.hpp"

namespace spinstrike {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A video file written under a temporary name and renamed on Commit().
struct VideoFile {
  cv::VideoWriter writer;
  std::string path, tmp_path;
  ~VideoFile() {
    if (writer.isOpened()) writer.release();
    if (!tmp_path.empty()) {
      std::error_code ec;
      std::filesystem::remove(tmp_path, ec);
    }
  }
  Status Commit() {
    writer.release();
    std::error_code ec;
    std::filesystem::rename(tmp_path, path, ec);
    if (ec) return Error{path + ": cannot rename the finished video: " + ec.message()};
    tmp_path.clear();
    return Status::Ok();
  }
};

// True when a HuffYUV AVI written by this OpenCV/FFmpeg reads back bit-exact (it does on
// Debian 12's OpenCV 4.6 + FFmpeg 5.1, which store it as RGB; a build that converted it to
// YUV 4:2:2 would not). Probed once per process with two noisy frames.
bool HuffYuvIsLossless(const std::string& probe_path, cv::Size size) {
  cv::Mat frame(size, CV_8UC3);
  cv::randu(frame, 0, 256);
  {
    cv::VideoWriter w;
    if (!w.open(probe_path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('H', 'F', 'Y', 'U'), 60.0, size, true)) return false;
    w.write(frame);
    w.write(255 - frame);
  }
  bool exact = true;
  {
    cv::VideoCapture r(probe_path, cv::CAP_FFMPEG);
    cv::Mat a, b;
    exact = r.read(a) && r.read(b) && a.size() == size && a.type() == CV_8UC3 &&
            cv::norm(a, frame, cv::NORM_INF) == 0 && cv::norm(b, 255 - frame, cv::NORM_INF) == 0;
  }
  std::error_code ec;
  std::filesystem::remove(probe_path, ec);
  return exact;
}

// Opens a video with the fastest lossless codec this OpenCV has: HuffYUV (~12 ms CPU per
// 1280x1024 frame, 2.2 MB), else FFV1 (~80 ms, 1.8 MB), else MJPG at quality 100 (lossy).
Result<std::string> OpenVideo(VideoFile& video, const std::string& path, double fps, cv::Size size) {
  video.path = path;
  video.tmp_path = path.substr(0, path.size() - 4) + ".tmp-render.avi";
  static const bool huffyuv = HuffYuvIsLossless(path.substr(0, path.size() - 4) + ".tmp-probe.avi", size);
  if (huffyuv &&
      video.writer.open(video.tmp_path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('H', 'F', 'Y', 'U'), fps, size, true))
    return std::string("HuffYUV (lossless)");
  if (video.writer.open(video.tmp_path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), fps, size, true))
    return std::string("FFV1 (lossless)");
  if (video.writer.open(video.tmp_path, cv::CAP_ANY, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size, true)) {
    video.writer.set(cv::VIDEOWRITER_PROP_QUALITY, 100);
    return std::string("MJPG (quality 100)");
  }
  return Error{path + ": cannot open a video writer (none of HuffYUV, FFV1, MJPG is available in this OpenCV)"};
}

// A frame appears complete or not at all (temporary name, then rename). Unlike
// AtomicFile it does not fsync: thousands of 3 MB frames would wait ~0.4 s each.
Status WritePng(const std::string& path, const cv::Mat& image) {
  const std::string tmp = path.substr(0, path.size() - 4) + ".tmp-render.png";
  if (!cv::imwrite(tmp, image,
                   {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY})) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return Error{path + ": cannot write the PNG frame"};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Error{path + ": cannot rename the finished frame: " + ec.message()};
  return Status::Ok();
}

std::string FrameName(long long frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06lld.png", frame);
  return buf;
}

}  // namespace

const char* ToString(RenderMode mode) {
  switch (mode) {
    case RenderMode::kImages: return "images";
    case RenderMode::kVideo: return "video";
    default: return "none";
  }
}

Result<RenderMode> RenderModeFromString(const std::string& text) {
  for (RenderMode m : {RenderMode::kNone, RenderMode::kImages, RenderMode::kVideo})
    if (text == ToString(m)) return m;
  return Error{"render mode '" + text + "': expected none, images or video"};
}

Violations LogRenderOptions::Validate() const {
  Violations v;
  if (max_throws < -1) v.push_back("--render-throws: expected -1 (all) or a count >= 0");
  if (idle_frames < 0 || idle_frames > 1000) v.push_back("idle_frames: expected 0..1000");
  Append(&v, "", options.Validate());
  return v;
}

std::string LogRenderSummary::BriefReport() const {
  std::ostringstream ss;
  ss << "rendered " << frames << " stereo frames (" << codec << ")";
  if (frames > 0) {
    char buf[96];
    std::snprintf(buf, sizeof buf, ", %.1f ms render + %.1f ms write per frame", render_ms / frames,
                  write_ms / frames);
    ss << buf;
  }
  return ss.str();
}

struct LogRenderer::Impl {
  LogRenderOptions settings;
  std::string out;
  StereoRig rig;
  double radius_cm = 2.0;
  std::optional<CameraRenderer> left, right;
  std::optional<CsvWriter> frames_csv, truth_csv;
  VideoFile left_video, right_video;
  std::string codec = "PNG";
  std::deque<FrameTruth> idle;  // idle frames waiting for the next throw (ball == nullptr)
  int tail = 0;                 // idle frames still to render after a throw
  int last_throw = 0;
  bool done = false;
  long long index = 0;
  LogRenderSummary summary;

  std::uint64_t NoiseSeed(long long frame, int cam) const {
    return settings.seed * 0x100000001B3ULL ^ (static_cast<std::uint64_t>(frame) << 1) ^ static_cast<std::uint64_t>(cam);
  }

  Status Render(const FrameTruth& ft) {
    const auto t0 = std::chrono::steady_clock::now();
    const RenderOptions& o = settings.options;
    const int n = o.motion_samples;
    const cv::Mat l = left->RenderBall(ExposureSamples(ft.ball, ft.t_left_ms, o.exposure_ms, n), n, radius_cm,
                                       NoiseSeed(ft.frame, 0));
    const cv::Mat r = right->RenderBall(ExposureSamples(ft.ball, ft.t_right_ms, o.exposure_ms, n), n, radius_cm,
                                        NoiseSeed(ft.frame, 1));
    summary.render_ms += MsSince(t0);
    const auto t1 = std::chrono::steady_clock::now();
    if (settings.mode == RenderMode::kImages) {
      const std::string name = FrameName(ft.frame);
      if (Status s = WritePng(JoinPath(JoinPath(out, "left"), name), l); !s) return s;
      if (Status s = WritePng(JoinPath(JoinPath(out, "right"), name), r); !s) return s;
    } else {
      left_video.writer.write(l);
      right_video.writer.write(r);
    }
    summary.write_ms += MsSince(t1);
    const int throw_index = ft.ball != nullptr ? ft.ball->index : 0;
    frames_csv->Row({ft.frame, ft.t_left_ms, ft.t_right_ms, throw_index, index});
    // The ball at each camera's exposure midpoint and its streak over the exposure.
    std::vector<CsvWriter::Field> row{ft.frame, ft.t_left_ms, ft.t_right_ms, throw_index};
    Eigen::Vector3d mid_left(kNaN, kNaN, kNaN);
    for (int cam = 0; cam < 2; ++cam) {
      const PinholeCamera& c = cam == 0 ? rig.left : rig.right;
      const double t = cam == 0 ? ft.t_left_ms : ft.t_right_ms;
      const auto mid = ExposureSamples(ft.ball, t + o.exposure_ms / 2, 0.0, 1);
      // Two samples over [t - e/2, t + 3e/2] fall at t and t + e: the streak's ends.
      const auto ends = ExposureSamples(ft.ball, t - o.exposure_ms / 2, o.exposure_ms * 2, 2);
      double u = kNaN, v = kNaN, rad = kNaN, blur = kNaN;
      if (!mid.empty() && c.Sees(mid[0], radius_cm)) {
        const Eigen::Vector2d uv = c.Project(mid[0]);
        u = uv.x();
        v = uv.y();
        rad = c.ApparentRadiusPx(mid[0], radius_cm);
        if (ends.size() == 2) blur = (c.Project(ends[1]) - c.Project(ends[0])).norm();
      }
      if (cam == 0 && !mid.empty()) mid_left = mid[0];
      row.insert(row.end(), {u, v, rad, blur});
    }
    row.insert(row.end(), {mid_left.x(), mid_left.y(), mid_left.z()});
    truth_csv->Row(row);
    ++index;
    ++summary.frames;
    return Status::Ok();
  }
};

LogRenderer::LogRenderer() : impl_(std::make_unique<Impl>()) {}
LogRenderer::LogRenderer(LogRenderer&&) noexcept = default;
LogRenderer& LogRenderer::operator=(LogRenderer&&) noexcept = default;
LogRenderer::~LogRenderer() = default;

Result<LogRenderer> LogRenderer::Open(const std::string& out_dir, const Scenario& scenario,
                                      const LogRenderOptions& settings) {
  LogRenderOptions s = settings;
  s.options.exposure_ms = scenario.rig.exposure_ms;
  s.options.frame_period_ms = 1000.0 / scenario.rig.fps;
  if (Violations v = s.Validate(); !v.empty()) {
    // The exposure comes from the scenario: name its file.
    const Error e = ViolationError("render settings", v);
    if (e.message.find("cameras.exposure_ms") != std::string::npos && !scenario.path.empty())
      return Error{scenario.path + ": " + e.message};
    return e;
  }
  LogRenderer r;
  Impl& im = *r.impl_;
  im.settings = s;
  im.out = out_dir;
  im.rig = MakeRig(scenario.rig);
  im.radius_cm = MToCm(scenario.ball.radius_m);
  if (s.mode == RenderMode::kNone) {
    im.done = true;
    return r;
  }
  auto l = CameraRenderer::Create(im.rig.left, scenario.geometry, s.options);
  if (!l) return l.error();
  auto rr = CameraRenderer::Create(im.rig.right, scenario.geometry, s.options);
  if (!rr) return rr.error();
  im.left.emplace(std::move(*l));
  im.right.emplace(std::move(*rr));
  if (Status st = EnsureDirectory(out_dir); !st) return st.error();
  if (s.mode == RenderMode::kImages) {
    for (const char* d : {"left", "right"})
      if (Status st = EnsureDirectory(JoinPath(out_dir, d)); !st) return st.error();
  } else {
    const cv::Size size(im.rig.left.width, im.rig.left.height);
    auto c = OpenVideo(im.left_video, JoinPath(out_dir, "left.avi"), scenario.rig.fps, size);
    if (!c) return c.error();
    auto c2 = OpenVideo(im.right_video, JoinPath(out_dir, "right.avi"), scenario.rig.fps, size);
    if (!c2) return c2.error();
    im.codec = *c;
  }
  im.summary.codec = im.codec;
  // Timestamps as the logs write them (17 digits).
  auto f = CsvWriter::Open(JoinPath(out_dir, "frames.csv"), {"frame", "t_ms", "t_right_ms", "throw", "index"}, 17);
  if (!f) return f.error();
  im.frames_csv.emplace(std::move(*f));
  auto t = CsvWriter::Open(JoinPath(out_dir, "render_truth.csv"),
                           {"frame", "t_ms", "t_right_ms", "throw", "lu", "lv", "lr", "l_blur_px", "ru", "rv", "rr",
                            "r_blur_px", "x_cm", "y_cm", "z_cm"});
  if (!t) return t.error();
  im.truth_csv.emplace(std::move(*t));
  return r;
}

Status LogRenderer::OnFrame(const FrameTruth& ft) {
  Impl& im = *impl_;
  if (im.done) return Status::Ok();
  const int limit = im.settings.max_throws;
  if (ft.ball != nullptr) {
    if (limit >= 0 && ft.ball->index > limit) {
      im.done = true;
      return Status::Ok();
    }
    for (const FrameTruth& idle : im.idle)
      if (Status s = im.Render(idle); !s) return s;
    im.idle.clear();
    im.last_throw = ft.ball->index;
    im.tail = im.settings.idle_frames;
    return im.Render(ft);
  }
  if (im.tail > 0) {
    --im.tail;
    if (Status s = im.Render(ft); !s) return s;
    if (im.tail == 0 && limit >= 0 && im.last_throw >= limit) im.done = true;
    return Status::Ok();
  }
  if (limit == 0) {
    im.done = true;
    return Status::Ok();
  }
  if (im.settings.idle_frames == 0) return Status::Ok();
  FrameTruth copy = ft;
  copy.ball = nullptr;
  im.idle.push_back(copy);
  while (static_cast<int>(im.idle.size()) > im.settings.idle_frames) im.idle.pop_front();
  return Status::Ok();
}

Result<LogRenderSummary> LogRenderer::Finish() {
  Impl& im = *impl_;
  if (im.settings.mode == RenderMode::kNone) return im.summary;
  if (Status s = im.frames_csv->Commit(); !s) return s.error();
  if (Status s = im.truth_csv->Commit(); !s) return s.error();
  std::vector<std::string> files;
  if (im.settings.mode == RenderMode::kVideo) {
    if (Status s = im.left_video.Commit(); !s) return s.error();
    if (Status s = im.right_video.Commit(); !s) return s.error();
    files = {"left.avi", "right.avi"};
  } else {
    files = {"left/", "right/"};
  }
  files.insert(files.end(), {"frames.csv", "render_truth.csv"});
  for (auto& f : files) im.summary.files.push_back(JoinPath(im.out, f));
  im.done = true;
  return im.summary;
}

}  // namespace spinstrike

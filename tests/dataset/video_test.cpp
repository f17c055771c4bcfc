// Rendered stereo video (`simulate --render video`) through the ball tracker and through
// `extract-dataset --left-video/--right-video`, against the renderer's and the simulator's
// truth (render_truth.csv, truth.csv), plus the video path's bad inputs.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "../common/run_spinstrike.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/vision.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

// The default suite renders one throw (LABELS cli); the slow variant four (LABELS slow).
constexpr int kThrows = SPINSTRIKE_VIDEO_THROWS;
// Centre error bound. The goal is a mean <= 0.3 px, asserted by the slow variant; the
// default suite guards the measured level (~0.075 px since the shading-aware unmixing,
// docs/vision.md; 0.5 px before).
#if SPINSTRIKE_VIDEO_THROWS > 1
#define VIDEO_SUITE RenderedVideoFourThrows
constexpr double kCentreMeanPx = 0.3;
#else
#define VIDEO_SUITE RenderedVideo
constexpr double kCentreMeanPx = 0.15;
#endif
constexpr double kExposureMs = 4.0;  // configs/paper-scenario.yml cameras.exposure_ms

using RunResult = test::CliResult;

[[maybe_unused]] std::string Text(const std::string& path) {
  auto t = ReadFile(path);
  return t.ok() ? *t : std::string("(unreadable ") + path + ")";
}

std::string Scratch() {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_video_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir.string();
}

RunResult Spinstrike(const std::string& args) { return test::RunSpinstrike(args, Scratch()); }

// column -> values (NaN for empty or text fields); `texts` collects one text column.
using Table = std::map<std::string, std::vector<double>>;
Table ReadTable(const std::string& path, const std::string& text_column = "",
                std::vector<std::string>* texts = nullptr) {
  Table t;
  auto r = CsvReader::Open(path);
  EXPECT_TRUE(r.ok()) << path;
  if (!r.ok()) return t;
  while (*r->Next())
    for (size_t c = 0; c < r->header().size(); ++c) {
      if (texts && r->header()[c] == text_column) texts->push_back(r->Text(static_cast<int>(c)));
      auto v = r->Number(static_cast<int>(c));
      t[r->header()[c]].push_back(v.ok() ? *v : std::nan(""));
    }
  return t;
}

// The rendered scenario, made once per build of the executable and shared by the test
// processes: rendered into a private folder, then renamed to a name keyed by the
// executable's modification time (a concurrent process that loses the rename uses the
// winner's folder).
const std::string& Rendered() {
  static const std::string dir = [] {
    struct stat st {};
    ::stat(SPINSTRIKE_BINARY, &st);
    const fs::path shared = fs::temp_directory_path() / ("spinstrike_video_render_" + std::to_string(st.st_mtime) +
                                                         "_" + std::to_string(kThrows));
    if (fs::exists(shared / "done")) return shared.string();
    const std::string mine = Scratch() + "/render";
    fs::remove_all(mine);
    const RunResult r = Spinstrike("simulate --config " + std::string(SPINSTRIKE_SOURCE_DIR) +
                                   "/configs/paper-scenario.yml --out " + mine + " --throws " +
                                   std::to_string(kThrows) + " --seed 11 --render video --quiet");
    EXPECT_EQ(r.code, 0) << r.err;
    std::ofstream(mine + "/done") << "ok\n";
    std::error_code ec;
    fs::rename(mine, shared, ec);
    if (ec) fs::remove_all(mine);
    return shared.string();
  }();
  return dir;
}

struct CameraFigures {
  int visible = 0, found = 0, idle = 0, false_found = 0;
  double err_sum = 0, err_max = 0;
};

TEST(VIDEO_SUITE, TrackerFindsTheBallInNearlyEveryVisibleFrameNearTheProjectedTruth) {
  const std::string dir = Rendered();
  const Table truth = ReadTable(dir + "/render_truth.csv");
  const size_t n = truth.at("frame").size();
  ASSERT_GT(n, 50u * kThrows);
  std::vector<bool> both(n);
  // Visible: the whole blurred ball (projected radius + half the exposure's streak + 1 px)
  // inside the 1280x1024 image; a ball cut by the border is refused by design
  // (at_image_border) and counted in neither group. (Counting the disc without its streak
  // once counted a ball whose smear touched the bottom edge as visible and missed.)
  auto inside = [&](const std::string& c, size_t i) {
    const double blur = truth.at(c + "_blur_px")[i];
    const double u = truth.at(c + "u")[i], v = truth.at(c + "v")[i],
                 r = truth.at(c + "r")[i] + 0.5 * (std::isfinite(blur) ? blur : 0.0) + 1.0;
    return std::isfinite(u) && u - r >= 0 && u + r <= 1279 && v - r >= 0 && v + r <= 1023;
  };
  for (size_t i = 0; i < n; ++i) both[i] = inside("l", i) && inside("r", i);
  CameraFigures all;
  for (const std::string side : {"l", "r"}) {
    cv::VideoCapture video(dir + (side == "l" ? "/left.avi" : "/right.avi"));
    ASSERT_TRUE(video.isOpened());
    BallTracker tracker;
    CameraFigures c;
    cv::Mat image;
    for (size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(video.read(image)) << side << " frame " << i;
      const Detection d = tracker.Track(image, truth.at("t_ms")[i]);
      const double u = truth.at(side + "u")[i], v = truth.at(side + "v")[i];
      if (both[i]) {
        ++c.visible;
        if (!d.found) {
          std::printf("%s frame %zu (throw %g): missed, %s\n", side.c_str(), i, truth.at("throw")[i],
                      ToString(d.status));
          continue;
        }
        ++c.found;
        const double e = std::hypot(d.u_px - u, d.v_px - v);
        c.err_sum += e;
        c.err_max = std::max(c.err_max, e);
      } else if (!std::isfinite(u)) {
        ++c.idle;
        c.false_found += d.found;
        if (d.found) std::printf("%s frame %zu: false detection at (%.1f, %.1f)\n", side.c_str(), i, d.u_px, d.v_px);
      }
    }
    std::printf("camera %s: found %d/%d visible-in-both frames, centre error mean %.3f max %.3f px; "
                "%d false detections on %d frames without the ball\n",
                side.c_str(), c.found, c.visible, c.err_sum / std::max(1, c.found), c.err_max, c.false_found, c.idle);
    // 99 % of one throw's ~55 frames allows no miss.
    EXPECT_GE(c.found, 0.99 * c.visible) << side;
    EXPECT_LE(c.err_sum / std::max(1, c.found), kCentreMeanPx) << side;
    EXPECT_LE(c.err_max, 1.5) << side;
    EXPECT_EQ(c.false_found, 0) << side;
    EXPECT_GT(c.idle, 6 * kThrows - 1) << side;
  }
}

struct DatasetFigures {
  int truth = 0, found = 0, spin_ok = 0, rows = 0;
  double x = 0, z = 0, t = 0, x_max = 0, z_max = 0, t_max = 0;
};

DatasetFigures CompareWithTruth(const std::string& dataset_path) {
  DatasetFigures e;
  auto ds = ReadDataset(dataset_path);
  EXPECT_TRUE(ds.ok()) << (ds.ok() ? "" : ds.error().message);
  if (!ds.ok()) return e;
  std::vector<std::string> spins;
  const Table truth = ReadTable(Rendered() + "/truth.csv", "spin", &spins);
  e.truth = static_cast<int>(truth.at("throw").size());
  e.rows = static_cast<int>(ds->rows.size());
  for (int i = 0; i < e.truth; ++i) {
    const double t0 = truth.at("t_launch_ms")[i], t_hit = truth.at("t_hit_abs_ms")[i];
    const DatasetRow* row = nullptr;
    for (const auto& r : ds->rows) {
      const double t1 = ds->Extra(r, "t1_ms");
      if (t1 >= t0 && t1 <= t_hit) row = &r;
    }
    if (row == nullptr) continue;
    ++e.found;
    e.spin_ok += row->spin == spins[i];
    const double dx = std::abs(row->x_hit - truth.at("x_hit")[i]), dz = std::abs(row->z_hit - truth.at("z_hit")[i]);
    const double dt = std::abs(row->t11_ms + row->t_hit_ms - t_hit);
    e.x += dx, e.z += dz, e.t += dt;
    e.x_max = std::max(e.x_max, dx), e.z_max = std::max(e.z_max, dz), e.t_max = std::max(e.t_max, dt);
  }
  const double n = std::max(1, e.found);
  e.x /= n, e.z /= n, e.t /= n;
  std::printf("%s: %d rows, found %d/%d throws, spin ok %d; |err| mean (max) x %.3f (%.3f) z %.3f (%.3f) cm, "
              "t %.3f (%.3f) ms\n",
              dataset_path.c_str(), e.rows, e.found, e.truth, e.spin_ok, e.x, e.x_max, e.z, e.z_max, e.t, e.t_max);
  return e;
}

void ExpectCloseToTruth(const DatasetFigures& e) {
  EXPECT_EQ(e.found, e.truth);
  EXPECT_EQ(e.rows, e.truth);
  EXPECT_EQ(e.spin_ok, e.truth);
  EXPECT_LE(e.x, 0.5);
  EXPECT_LE(e.z, 0.5);
  EXPECT_LE(e.t, 2.0);
}

std::string VideoArgs(const std::string& left, const std::string& right, const std::string& stamps) {
  std::string a = "extract-dataset --left-video " + left + " --right-video " + right;
  if (!stamps.empty()) a += " --timestamps " + stamps;
  return a + " --exposure-ms 4 --stereo " + Rendered() + "/stereo.yml --quiet";
}

TEST(VIDEO_SUITE, ExtractDatasetFromTheVideosMatchesTheSimulatorTruth) {
  const std::string dir = Rendered(), out = Scratch() + "/video.csv";
  const RunResult r = Spinstrike(VideoArgs(dir + "/left.avi", dir + "/right.avi", dir + "/frames.csv") + " --detector " +
                                 SPINSTRIKE_SOURCE_DIR + "/configs/detector.yml --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  ExpectCloseToTruth(CompareWithTruth(out));
  // The same log through the detections CSV (the simulator's pixel noise instead of the image).
  const std::string csv_out = Scratch() + "/csv.csv";
  const RunResult c = Spinstrike("extract-dataset --detections " + dir + "/detections.csv --stereo " + dir +
                                 "/stereo.yml --quiet --out " + csv_out);
  ASSERT_EQ(c.code, 0) << c.err;
  CompareWithTruth(csv_out);
}

// --detections-out: what the detector saw, one row per frame pair, close to the renderer's
// truth; extract-dataset --detections on it gives the video's dataset again; a bad path is
// one error and no dataset.
TEST(VIDEO_SUITE, DetectionsOutIsWhatTheDetectorSawAndExtractsToTheSameDataset) {
  const std::string dir = Rendered(), s = Scratch();
  const std::string det = s + "/seen/detections.csv", from_video = s + "/dv.csv", from_csv = s + "/dc.csv";
  RunResult r = Spinstrike(VideoArgs(dir + "/left.avi", dir + "/right.avi", dir + "/frames.csv") + " --detector " +
                           SPINSTRIKE_SOURCE_DIR + "/configs/detector.yml --detections-out " + det + " --out " + from_video);
  ASSERT_EQ(r.code, 0) << r.err;
  const Table seen = ReadTable(det), frames = ReadTable(dir + "/frames.csv");
  ASSERT_EQ(seen.at("frame").size(), frames.at("frame").size()) << "one row per frame pair";
  int found = 0;
  for (size_t i = 0; i < seen.at("frame").size(); ++i) {
    EXPECT_NEAR(seen.at("t_ms")[i], frames.at("t_ms")[i] + 0.5 * kExposureMs, 1e-6) << "mid-exposure";
    if (std::isfinite(seen.at("lu")[i])) {
      ++found;
      EXPECT_GT(seen.at("lr")[i], 1.0);
    }
  }
  EXPECT_GT(found, 20);
  r = Spinstrike("extract-dataset --detections " + det + " --stereo " + dir + "/stereo.yml --quiet --out " + from_csv);
  ASSERT_EQ(r.code, 0) << r.err;
  const Table a = ReadTable(from_video), b = ReadTable(from_csv);
  for (const char* col : {"throw", "t11_ms", "x_hit", "z_hit", "t_hit_ms", "vy11", "az11"}) {
    ASSERT_EQ(a.at(col).size(), b.at(col).size()) << col;
    for (size_t i = 0; i < a.at(col).size(); ++i) EXPECT_NEAR(a.at(col)[i], b.at(col)[i], 1e-6) << col << " row " << i;
  }
  const std::string never = s + "/never.csv";
  r = Spinstrike(VideoArgs(dir + "/left.avi", dir + "/right.avi", dir + "/frames.csv") + " --detections-out " +
                 dir + "/stereo.yml/x.csv --out " + never);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("stereo.yml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(never));
  // Only video has a detector to report on.
  EXPECT_EQ(Spinstrike("extract-dataset --detections " + det + " --stereo " + dir + "/stereo.yml --detections-out " +
                       s + "/x.csv --out " + never).code,
            2);
}

// Writes frames [0, count) of a video as PNG files (fast compression) into a new folder.
void VideoToFolder(const std::string& video_path, const std::string& folder, int count) {
  fs::remove_all(folder);
  fs::create_directories(folder);
  cv::VideoCapture video(video_path);
  ASSERT_TRUE(video.isOpened()) << video_path;
  cv::Mat image;
  for (int i = 0; i < count && video.read(image); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/img_%06d.png", i);
    ASSERT_TRUE(cv::imwrite(folder + name, image, {cv::IMWRITE_PNG_COMPRESSION, 1}));
  }
}

#if SPINSTRIKE_VIDEO_THROWS > 1
TEST(VIDEO_SUITE, ImageFoldersGiveTheSameDatasetAsTheVideos) {
  const std::string dir = Rendered(), s = Scratch();
  const int n = static_cast<int>(ReadTable(dir + "/frames.csv").at("frame").size());
  VideoToFolder(dir + "/left.avi", s + "/left", n);
  VideoToFolder(dir + "/right.avi", s + "/right", n);
  const RunResult a = Spinstrike(VideoArgs(dir + "/left.avi", dir + "/right.avi", dir + "/frames.csv") + " --out " +
                                 s + "/from_video.csv");
  ASSERT_EQ(a.code, 0) << a.err;
  const RunResult b = Spinstrike(VideoArgs(s + "/left", s + "/right", dir + "/frames.csv") + " --out " + s +
                                 "/from_images.csv");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(Text(s + "/from_video.csv"), Text(s + "/from_images.csv"));
  ExpectCloseToTruth(CompareWithTruth(s + "/from_images.csv"));
}
#endif

// Bad video input: exit 1, one line naming the file, no dataset written.
void ExpectFailsNaming(const RunResult& r, const std::string& out, const std::string& file, const std::string& what) {
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << out;
}

TEST(VIDEO_SUITE, VideosOfDifferentLengthsExitOneNamingTheShorter) {
  const std::string dir = Rendered(), s = Scratch(), out = s + "/short.csv";
  const std::string shorter = s + "/short_right.avi";
  {
    cv::VideoCapture video(dir + "/right.avi");
    ASSERT_TRUE(video.isOpened());
    cv::Mat image;
    ASSERT_TRUE(video.read(image));
    cv::VideoWriter writer(shorter, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 60, image.size());
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 10 && !image.empty(); ++i, video.read(image)) writer.write(image);
  }
  ExpectFailsNaming(Spinstrike(VideoArgs(dir + "/left.avi", shorter, dir + "/frames.csv") + " --out " + out), out,
                    shorter, "differ in length");
}

TEST(VIDEO_SUITE, TimestampsWithFewerRowsThanFramesExitOneNamingTheCsv) {
  const std::string dir = Rendered(), s = Scratch(), out = s + "/few.csv", stamps = s + "/few_frames.csv";
  {
    std::ifstream in(dir + "/frames.csv");
    std::ofstream cut(stamps);
    std::string line;
    for (int i = 0; i < 11 && std::getline(in, line); ++i) cut << line << "\n";
  }
  ExpectFailsNaming(Spinstrike(VideoArgs(dir + "/left.avi", dir + "/right.avi", stamps) + " --out " + out), out,
                    stamps, "fewer rows");
}

TEST(VIDEO_SUITE, ImageFolderWithoutTimestampsExitsOneNamingTheFolder) {
  const std::string dir = Rendered(), s = Scratch(), out = s + "/nostamps.csv";
  VideoToFolder(dir + "/left.avi", s + "/few_left", 3);
  VideoToFolder(dir + "/right.avi", s + "/few_right", 3);
  ExpectFailsNaming(Spinstrike(VideoArgs(s + "/few_left", s + "/few_right", "") + " --out " + out), out,
                    s + "/few_left", "--timestamps");
}

TEST(VIDEO_SUITE, UndecodableImageExitsOneNamingTheImage) {
  const std::string dir = Rendered(), s = Scratch(), out = s + "/broken.csv";
  VideoToFolder(dir + "/left.avi", s + "/broken_left", 5);
  VideoToFolder(dir + "/right.avi", s + "/broken_right", 5);
  const std::string broken = s + "/broken_right/img_000003.png";
  std::ofstream(broken, std::ios::trunc) << "not a png\n";
  ExpectFailsNaming(Spinstrike(VideoArgs(s + "/broken_left", s + "/broken_right", dir + "/frames.csv") + " --out " + out),
                    out, broken, "not a decodable image");
}

// tune-detector on the rendered footage: no labels, a config with the background model whose
// detections are as close to the renderer's truth as the hand-set defaults', and the same
// dataset.
TEST(VIDEO_SUITE, TuneDetectorLearnsAConfigThatFindsTheBallAsWellAsTheDefaults) {
  const std::string dir = Rendered(), s = Scratch();
  const std::string learned = s + "/tuned/detector.yml", report = s + "/tuned/report";
  RunResult r = Spinstrike("tune-detector --left-video " + dir + "/left.avi --right-video " + dir +
                           "/right.avi --timestamps " + dir + "/frames.csv --stereo " + dir + "/stereo.yml --out " +
                           learned + " --report " + report + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("coloured ball"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(report + "/README.md"));
  EXPECT_GT(fs::file_size(report + "/tune-detector.png"), 10000u);
  auto config = LoadDetectorOptions(learned);
  ASSERT_TRUE(config.ok()) << config.error().message;
  EXPECT_EQ(config->background_model, BackgroundModel::kMedian);
  // The orange ball's hue (~25 deg) is inside the learned box, the table's blue (~220) is not.
  auto in_box = [&](double h) {
    return config->hue_min_deg <= config->hue_max_deg ? h >= config->hue_min_deg && h <= config->hue_max_deg
                                                      : h >= config->hue_min_deg || h <= config->hue_max_deg;
  };
  EXPECT_TRUE(in_box(25.0)) << config->hue_min_deg << ".." << config->hue_max_deg;
  EXPECT_FALSE(in_box(220.0)) << config->hue_min_deg << ".." << config->hue_max_deg;

  const std::string det = s + "/tuned/detections.csv", out = s + "/tuned/dataset.csv";
  r = Spinstrike(VideoArgs(dir + "/left.avi", dir + "/right.avi", dir + "/frames.csv") + " --detector " + learned +
                 " --detections-out " + det + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  ExpectCloseToTruth(CompareWithTruth(out));
  const Table truth = ReadTable(dir + "/render_truth.csv"), seen = ReadTable(det);
  ASSERT_EQ(truth.at("frame").size(), seen.at("frame").size());
  int visible = 0, found = 0, false_found = 0;
  double err = 0;
  for (size_t i = 0; i < truth.at("frame").size(); ++i)
    for (const std::string c : {"l", "r"}) {
      const double u = truth.at(c + "u")[i], v = truth.at(c + "v")[i], r_px = truth.at(c + "r")[i] + 1.0;
      const bool has = std::isfinite(seen.at(c + "u")[i]);
      if (!std::isfinite(u)) {
        false_found += has;
        continue;
      }
      if (u < r_px + 10 || v < r_px + 10 || u > 1269 - r_px || v > 1013 - r_px) continue;  // streak near the border
      ++visible;
      if (!has) continue;
      ++found;
      err += std::hypot(seen.at(c + "u")[i] - u, seen.at(c + "v")[i] - v);
    }
  std::printf("tuned config: found %d/%d, centre error mean %.3f px, %d false detections\n", found, visible,
              err / std::max(found, 1), false_found);
  EXPECT_GE(found, 0.99 * visible);
  EXPECT_LE(err / std::max(found, 1), kCentreMeanPx);
  EXPECT_EQ(false_found, 0);
}

TEST(VIDEO_SUITE, TuneDetectorWithoutABallOrForAnotherCameraExitsOneAndWritesNothing) {
  const std::string dir = Rendered(), s = Scratch(), out = s + "/noball/detector.yml";
  // Footage without a moving ball: the first (idle) frame over and over.
  fs::create_directories(s + "/still_left");
  fs::create_directories(s + "/still_right");
  for (const std::string side : {"left", "right"}) {
    cv::VideoCapture video(dir + "/" + side + ".avi");
    cv::Mat image;
    ASSERT_TRUE(video.read(image));
    for (int i = 0; i < 30; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "/img_%06d.png", i);
      ASSERT_TRUE(cv::imwrite(s + "/still_" + side + name, image, {cv::IMWRITE_PNG_COMPRESSION, 1}));
    }
  }
  const std::string tail = " --stereo " + dir + "/stereo.yml --out " + out + " --quiet";
  ExpectFailsNaming(Spinstrike("tune-detector --left-video " + s + "/still_left --right-video " + s + "/still_right" +
                               tail),
                    out, s + "/still_left", "moving, ball-sized blob");
  // Half-size frames: not this calibration's camera.
  fs::create_directories(s + "/half_left");
  fs::create_directories(s + "/half_right");
  for (const std::string side : {"left", "right"}) {
    cv::Mat image = cv::imread(s + "/still_" + side + "/img_000000.png"), half;
    cv::resize(image, half, {}, 0.5, 0.5);
    ASSERT_TRUE(cv::imwrite(s + "/half_" + side + "/img_000000.png", half));
  }
  ExpectFailsNaming(Spinstrike("tune-detector --left-video " + s + "/half_left --right-video " + s + "/half_right" +
                               tail),
                    out, s + "/half_left", "image_width");
  ExpectFailsNaming(Spinstrike("tune-detector --left-video " + s + "/missing.avi --right-video " + dir + "/right.avi" +
                               tail),
                    out, s + "/missing.avi", "cannot open");
  const RunResult usage = Spinstrike("tune-detector --left-video " + dir + "/left.avi --out " + out);
  EXPECT_EQ(usage.code, 2) << usage.err;
}

}  // namespace
}  // namespace spinstrike

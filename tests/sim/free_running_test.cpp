// Free-running cameras (FreeRunningCameraConfig): the scenario section, camera_detections.csv,
// rig.yml and the camera truth files, checked against the flights the simulator flew.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "spinstrike/params.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/triangulation.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

const std::string kFreeRunning = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/free-running-scenario.yml";

std::string OutDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("spinstrike_free_running_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  return p.string();
}

Scenario Shipped() {
  auto s = LoadScenario(kFreeRunning);
  EXPECT_TRUE(s.ok()) << s.error().message;
  return s.ok() ? *s : Scenario{};
}

// Writes the shipped scenario with one textual substitution and returns (path, load result).
std::pair<std::string, Result<Scenario>> LoadEdited(const std::string& from, const std::string& to) {
  std::ifstream in(kFreeRunning);
  std::string text{std::istreambuf_iterator<char>(in), {}};
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path =
      (fs::temp_directory_path() / ("free_running_" + std::to_string(::getpid()) + ".yml")).string();
  EXPECT_TRUE(WriteFileAtomically(path, text).ok());
  return {path, LoadScenario(path)};
}

struct SimRun {
  std::string dir;
  std::map<int, SimulatedThrow> throws;  // as the simulator flew them (on_throw)
  SimulationSummary summary;
};

SimRun Simulate(const Scenario& s, const std::string& dir, int throws, long long seed) {
  SimRun run;
  run.dir = dir;
  SimulationOptions o;
  o.out_dir = dir;
  o.throws = throws;
  o.seed = seed;
  o.on_throw = [&run](const SimulatedThrow& t, const std::vector<WorldPoint>&) {
    run.throws.emplace(t.index, t);
    return Status::Ok();
  };
  auto r = RunSimulation(s, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  if (r.ok()) run.summary = *r;
  return run;
}

struct DetectionRow {
  std::string camera;
  double t_ms, u, v, r;
};

std::vector<DetectionRow> ReadDetections(const std::string& path) {
  std::vector<DetectionRow> out;
  auto csv = CsvReader::Open(path, {"camera", "t_ms", "u", "v", "r"});
  EXPECT_TRUE(csv.ok()) << (csv.ok() ? "" : csv.error().message);
  if (!csv.ok()) return out;
  while (*csv->Next()) {
    DetectionRow d;
    d.camera = csv->Text(0);
    d.t_ms = *csv->Number(1);
    d.u = *csv->Number(2);
    d.v = *csv->Number(3);
    d.r = *csv->Number(4);
    out.push_back(d);
  }
  return out;
}

// The ball's true position (cm) at true time t_ms among the flown throws; false when none flies.
bool TrueBallAt(const SimRun& run, double t_ms, Eigen::Vector3d* p_cm) {
  for (const auto& [id, th] : run.throws) {
    const double t_s = MsToS(t_ms);
    if (t_s >= th.path.t_begin_s() && t_s <= th.path.t_end_s()) {
      *p_cm = MToCm(1.0) * th.path.StateAt(t_s).p_m;
      return true;
    }
  }
  return false;
}

TEST(FreeRunningCameras, ShippedScenarioHasThreeCamerasOnTheirOwnClocksBesideThePaperPair) {
  const Scenario s = Shipped();
  ASSERT_EQ(s.free_running_cameras.size(), 3u);
  const double fps[] = {170, 165, 175}, offset[] = {0, -4.5, 2.0};
  for (size_t i = 0; i < 3; ++i) {
    const FreeRunningCameraConfig& c = s.free_running_cameras[i];
    EXPECT_EQ(c.fps, fps[i]);
    EXPECT_EQ(c.time_offset_ms, offset[i]);
    EXPECT_EQ(c.jitter_ms, 0.05);
    EXPECT_EQ(c.image_width, 1280);
    EXPECT_EQ(c.image_height, 1024);
    EXPECT_NEAR(c.camera.fx, 1270, 10);
  }
  EXPECT_EQ(s.free_running_cameras[1].name, "far_left");
  EXPECT_EQ(s.noise.pixel_sd_px, 0.5);
  EXPECT_EQ(s.rig.fps, 60.0);  // the synchronous pair stays
}

TEST(FreeRunningCameras, DetectionsLogHasTheInterfaceHeaderIsInTimeOrderAndComesWithItsRig) {
  const SimRun run = Simulate(Shipped(), OutDir("header"), 4, 2);
  auto text = ReadFile(run.dir + "/camera_detections.csv");
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(text->substr(0, text->find('\n')), "camera,t_ms,u,v,r");
  const std::vector<DetectionRow> rows = ReadDetections(run.dir + "/camera_detections.csv");
  ASSERT_GT(rows.size(), 1000u);
  std::map<std::string, int> per_camera;
  for (size_t i = 0; i < rows.size(); ++i) {
    ++per_camera[rows[i].camera];
    if (i > 0) {
      ASSERT_LE(rows[i - 1].t_ms, rows[i].t_ms) << "row " << i + 2;
    }
  }
  auto rig = LoadRig(run.dir + "/rig.yml");
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  ASSERT_EQ(rig->rig.cameras.size(), 3u);
  ASSERT_EQ(run.summary.free_running.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const RigCamera& c = rig->rig.cameras[i];
    EXPECT_EQ(c.name, Shipped().free_running_cameras[i].name);
    EXPECT_EQ(c.time_offset_ms, 0.0);  // the truth is in camera_truth.csv
    EXPECT_EQ(per_camera[c.name], run.summary.free_running[i].detections);
    EXPECT_GT(per_camera[c.name], 300) << c.name;  // every camera sees the flights
  }
  auto truth = ReadCameraTruthCsv(run.dir + "/camera_truth.csv");
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  ASSERT_EQ(truth->size(), 3u);
  EXPECT_EQ((*truth)[1].camera, "far_left");
  EXPECT_EQ((*truth)[1].time_offset_ms, -4.5);
  EXPECT_EQ((*truth)[2].fps, 175.0);
  EXPECT_EQ((*truth)[0].jitter_ms, 0.05);
}

TEST(FreeRunningCameras, FrameIntervalsMatchEachCamerasRate) {
  const Scenario s = Shipped();
  const SimRun run = Simulate(s, OutDir("rate"), 4, 3);
  const std::vector<DetectionRow> rows = ReadDetections(run.dir + "/camera_detections.csv");
  for (const FreeRunningCameraConfig& c : s.free_running_cameras) {
    const double period_ms = 1000.0 / c.fps;
    double last = NAN, sum = 0;
    int n = 0;
    for (const DetectionRow& d : rows) {
      if (d.camera != c.name) continue;
      const double dt = d.t_ms - last;
      if (dt < 1.5 * period_ms) {  // consecutive frames (a throw's detections)
        sum += dt;
        ++n;
      }
      last = d.t_ms;
    }
    ASSERT_GT(n, 500) << c.name;
    EXPECT_NEAR(sum / n, period_ms, 0.01 * period_ms) << c.name;
  }
  // The frames themselves: exactly phase + k / fps on the common clock.
  auto truth = ReadCameraTruthPositionsCsv(run.dir + "/camera_truth_positions.csv");
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  for (const CameraTruthPosition& p : *truth)
    for (const FreeRunningCameraConfig& c : s.free_running_cameras)
      if (c.name == p.camera) {
        ASSERT_NEAR(p.t_true_ms, c.phase_ms + static_cast<double>(p.frame) * 1000.0 / c.fps, 1e-9);
      }
}

TEST(FreeRunningCameras, TimestampsAreTrueTimesMinusTheOffsetUpToTheJitter) {
  const Scenario s = Shipped();
  const SimRun run = Simulate(s, OutDir("offset"), 4, 4);
  auto truth = ReadCameraTruthPositionsCsv(run.dir + "/camera_truth_positions.csv");
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  for (const FreeRunningCameraConfig& c : s.free_running_cameras) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const CameraTruthPosition& p : *truth) {
      if (p.camera != c.name) continue;
      const double d = p.t_true_ms - p.t_ms;
      sum += d;
      sum2 += d * d;
      ++n;
    }
    ASSERT_GT(n, 500) << c.name;
    const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    EXPECT_NEAR(mean, c.time_offset_ms, 4 * c.jitter_ms / std::sqrt(n)) << c.name;
    EXPECT_NEAR(sd, c.jitter_ms, 0.1 * c.jitter_ms) << c.name;
  }
}

TEST(FreeRunningCameras, NoiselessDetectionsAreTheRigProjectionsOfTheBallAtTimestampPlusOffset) {
  Scenario s = Shipped();
  s.noise = NoiseConfig{0, 0, 0, 0};
  for (FreeRunningCameraConfig& c : s.free_running_cameras) c.jitter_ms = 0;
  const SimRun run = Simulate(s, OutDir("exact"), 3, 5);
  auto rig = LoadRig(run.dir + "/rig.yml");
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  std::map<std::string, std::pair<RigCamera, LensModel>> cams;
  std::map<std::string, double> offset_ms;
  for (const RigCamera& c : rig->rig.cameras) {
    auto lens = LensModel::Create(c.K, c.D, "K", "D");
    ASSERT_TRUE(lens.ok());
    cams.emplace(c.name, std::pair{c, *lens});
  }
  for (const FreeRunningCameraConfig& c : s.free_running_cameras) offset_ms[c.name] = c.time_offset_ms;

  // Against the flights themselves: the ball where it truly is at t_ms + time_offset_ms.
  const std::vector<DetectionRow> rows = ReadDetections(run.dir + "/camera_detections.csv");
  ASSERT_GT(rows.size(), 1000u);
  double worst = 0, wrong_sign_far_left = 1e300;
  for (const DetectionRow& d : rows) {
    Eigen::Vector3d p;
    ASSERT_TRUE(TrueBallAt(run, d.t_ms + offset_ms.at(d.camera), &p)) << d.camera << " " << d.t_ms;
    const auto& [cam, lens] = cams.at(d.camera);
    Eigen::Vector2d uv;
    ASSERT_TRUE(ProjectWorld(cam, lens, p, &uv));
    worst = std::max(worst, std::hypot(uv.x() - d.u, uv.y() - d.v));
    if (d.camera == "far_left" && TrueBallAt(run, d.t_ms - offset_ms.at(d.camera), &p) && ProjectWorld(cam, lens, p, &uv))
      wrong_sign_far_left = std::min(wrong_sign_far_left, std::hypot(uv.x() - d.u, uv.y() - d.v));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(wrong_sign_far_left, 0.5);  // 9 ms apart along the flight: the sign matters

  // Against camera_truth_positions.csv: every frame whose ball is in the image is detected, at
  // the projection of the file's position.
  auto truth = ReadCameraTruthPositionsCsv(run.dir + "/camera_truth_positions.csv");
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  std::map<std::pair<std::string, double>, const DetectionRow*> by_stamp;
  for (const DetectionRow& d : rows) by_stamp[{d.camera, d.t_ms}] = &d;
  size_t in_image = 0;
  worst = 0;
  for (const CameraTruthPosition& t : *truth) {
    if (std::isnan(t.uvr_px.x())) continue;
    ++in_image;
    auto it = by_stamp.find({t.camera, t.t_ms});
    ASSERT_NE(it, by_stamp.end()) << t.camera << " frame " << t.frame;
    const auto& [cam, lens] = cams.at(t.camera);
    Eigen::Vector2d uv;
    ASSERT_TRUE(ProjectWorld(cam, lens, t.p_cm, &uv));
    worst = std::max(worst, std::hypot(uv.x() - it->second->u, uv.y() - it->second->v));
    EXPECT_NEAR(t.t_true_ms - t.t_ms, offset_ms.at(t.camera), 1e-9);
  }
  EXPECT_EQ(in_image, rows.size());
  EXPECT_LT(worst, 1e-6);
}

TEST(FreeRunningCameras, DetectionNoiseHasTheScenarioSpread) {
  Scenario s = Shipped();
  s.noise.dropout_prob = 0;
  s.noise.false_detection_prob = 0;
  const SimRun run = Simulate(s, OutDir("noise"), 4, 6);
  auto truth = ReadCameraTruthPositionsCsv(run.dir + "/camera_truth_positions.csv");
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  std::map<std::pair<std::string, double>, DetectionRow> by_stamp;
  for (const DetectionRow& d : ReadDetections(run.dir + "/camera_detections.csv")) by_stamp[{d.camera, d.t_ms}] = d;
  double sum2 = 0;
  int n = 0;
  for (const CameraTruthPosition& t : *truth) {
    if (std::isnan(t.uvr_px.x())) continue;
    const DetectionRow& d = by_stamp.at({t.camera, t.t_ms});
    sum2 += std::pow(d.u - t.uvr_px.x(), 2) + std::pow(d.v - t.uvr_px.y(), 2);
    n += 2;
  }
  ASSERT_GT(n, 3000);
  EXPECT_NEAR(std::sqrt(sum2 / n), s.noise.pixel_sd_px, 0.03);
}

TEST(FreeRunningCameras, StereoOutputsAreTheSameBytesWithOrWithoutThemAndRunsAreReproducible) {
  Scenario with = Shipped();
  Scenario without = with;
  without.free_running_cameras.clear();
  const std::string a = OutDir("with_a"), b = OutDir("with_b"), c = OutDir("without");
  Simulate(with, a, 3, 7);
  Simulate(with, b, 3, 7);
  Simulate(without, c, 3, 7);
  for (const char* f : {"detections.csv", "positions.csv", "truth.csv", "truth_frames.csv", "stereo.yml"})
    EXPECT_EQ(*ReadFile(a + "/" + f), *ReadFile(c + "/" + f)) << f;
  for (const char* f : {"camera_detections.csv", "rig.yml", "camera_truth.csv", "camera_truth_positions.csv"}) {
    EXPECT_EQ(*ReadFile(a + "/" + f), *ReadFile(b + "/" + f)) << f;
    EXPECT_FALSE(fs::exists(c + "/" + f)) << f;
  }
}

TEST(FreeRunningCameras, BadKeysAreErrorsNamingTheFileAndTheKey) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"    fps: 165\n", "    fsp: 165\n", "free_running_cameras[1].fsp: unknown key"},
      {"    fps: 165\n", "", "free_running_cameras[1].fps"},
      {"    fps: 165\n", "    fps: -165\n", "free_running_cameras[1].fps: expected 0 < fps <= 10000"},
      {"    jitter_ms: 0.05\n    phase_ms: 1.7\n", "    jitter_ms: 2\n    phase_ms: 1.7\n",
       "free_running_cameras[1].jitter_ms: expected 0 <= jitter <= a tenth of the frame period"},
      {"    phase_ms: 1.7\n", "    phase_ms: 7\n", "free_running_cameras[1].phase_ms: expected 0 <= phase < the frame period"},
      {"    time_offset_ms: -4.5\n", "    time_offset_ms: -4500\n", "free_running_cameras[1].time_offset_ms"},
      {"    position_cm: [ -271, 404, 196 ]\n", "", "free_running_cameras[1].position_cm: missing"},
      {"  - name: far_left\n", "  - name: far_right\n", "free_running_cameras[1].name: 'far_right' is also"},
      {"distortion: [ -0.09, 0.10, -0.0003, 0.0002, 0.0 ]", "distortion: [ -0.09, 0.10, -0.0003 ]",
       "free_running_cameras[1].distortion: expected 0, 4, 5 or 8 coefficients"},
      {"free_running_cameras:\n", "free_running_cameras: 3\nunused:\n", "free_running_cameras: expected a list"},
  };
  for (const Case& c : cases) {
    auto [path, s] = LoadEdited(c.from, c.to);
    ASSERT_FALSE(s.ok()) << c.expect;
    EXPECT_NE(s.error().message.find(path), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find(c.expect), std::string::npos) << s.error().message;
  }
  // Fewer than two cameras (built in code: ValidateScenario's message).
  Scenario one = Shipped();
  one.free_running_cameras.resize(1);
  one.path = "one.yml";
  const Status st = ValidateScenario(one);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("one.yml: free_running_cameras: expected 2 to 4 cameras, got 1"), std::string::npos)
      << st.error().message;
}

}  // namespace
}  // namespace spinstrike

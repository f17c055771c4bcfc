// One decision path for free-running cameras: on a simulated log of three cameras on their
// own clocks, replay (every detection through Controller::UpdateCamera) decides every throw
// as evaluate-dataset does on the dataset extract-dataset --camera-method causal makes of the
// same log (TriangulateCausally: the same RigTriangulator, the same order), to 1e-6.
#include "../common/allocation_counter.hpp"
#include "one_path.hpp"
#include "spinstrike/tracks.hpp"

namespace spinstrike {
namespace {

using namespace test;  // NOLINT: the check's helpers

TEST(OneDecisionPath, CameraDetectionsReplayDecidesAsCausalExtractionAndEvaluation) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_camera_path_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto scenario = LoadScenario(kConfigs + "free-running-scenario.yml");
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  SimulationOptions so;
  so.out_dir = (dir / "sim").string();
  so.throws = 20;
  so.seed = 29;
  ASSERT_TRUE(RunSimulation(*scenario, so).ok());
  auto rig = LoadRig((dir / "sim" / "rig.yml").string());
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  auto log = ReadCameraLog((dir / "sim" / "camera_detections.csv").string(), rig->rig);
  ASSERT_TRUE(log.ok()) << log.error().message;

  for (StrikePredictor kind : {StrikePredictor::kRefined, StrikePredictor::kPaper}) {
    SCOPED_TRACE(ToString(kind));
    RuntimeParams params = ShippedRuntimeParams();
    ASSERT_EQ(UsePredictor(kind, &params), "");
    params.rig = rig->rig;

    // extract-dataset --camera-method causal, then evaluate-dataset on the files it writes.
    auto causal = TriangulateCausally(*log, rig->rig, params.rig_triangulation);
    ASSERT_TRUE(causal.ok()) << causal.error().message;
    std::vector<LogSample> samples;
    for (const RigPoint& p : causal->points) samples.push_back({0, p.t_ms, p.ok, p.ok ? p.world_cm : Eigen::Vector3d::Zero()});
    auto source = SamplesFromMemory("causal", std::move(samples));
    auto extracted = ExtractDataset(*source, ExtractionOptions{});
    ASSERT_TRUE(extracted.ok()) << extracted.error().message;
    const std::string dataset_path = (dir / "dataset.csv").string();
    ASSERT_TRUE(WriteDataset(dataset_path, extracted->dataset).ok());
    ASSERT_TRUE(WriteThrowPoints(DatasetPointsPath(dataset_path), extracted->points).ok());
    auto dataset = ReadDataset(dataset_path);
    auto points = ReadThrowPoints(DatasetPointsPath(dataset_path));
    ASSERT_TRUE(dataset.ok() && points.ok());
    auto evals = EvaluateDataset(*dataset, *points, params, nullptr);
    ASSERT_TRUE(evals.ok()) << evals.error().message;

    // replay: detection by detection.
    auto controller = Controller::Create(params);
    ASSERT_TRUE(controller.ok()) << controller.error().message;
    std::vector<ThrowDecision> replayed;
    auto sum = ReplayCameraLog(*log, **controller, &replayed);
    ASSERT_TRUE(sum.ok()) << sum.error().message;
    EXPECT_EQ(sum->frames, static_cast<long long>(causal->points.size()));

    std::map<double, const ThrowDecision*> by_t11;
    for (const ThrowDecision& d : replayed) by_t11[d.first.t11_ms] = &d;
    Compare cmp;
    int alike = 0;
    for (const ThrowEvaluation& e : *evals) {
      ASSERT_TRUE(e.decision.planned) << "throw " << e.throw_id;
      auto r = by_t11.find(e.decision.first.t11_ms);
      ASSERT_NE(r, by_t11.end()) << "throw " << e.throw_id << " was not planned by replay";
      const std::string id = "throw " + std::to_string(e.throw_id);
      cmp.Same(e.decision.first, r->second->first, id + " at point 11");
      cmp.Same(e.decision.last, r->second->last, id + " committed");
      ++alike;
    }
    EXPECT_EQ(by_t11.size(), evals->size());
    EXPECT_GE(alike, 18) << "most of the 20 serves should reach the dataset";
    std::printf("%s: %d throws alike (largest difference %.3g); %s\n", ToString(kind), alike, cmp.worst,
                causal->BriefReport().c_str());
  }
  // The robot's loop: every detection, no allocation, the plans made.
  RuntimeParams params = ShippedRuntimeParams();
  params.rig = rig->rig;
  auto controller = Controller::Create(params);
  ASSERT_TRUE(controller.ok());
  int planned = 0;
  const long long before = Allocations();
  for (const CameraDetection& d : log->detections) {
    (*controller)->UpdateCamera(d.camera, d.t_ms, d.u, d.v);
    planned += ((*controller)->events() & kEventPlanned) != 0;
  }
  (*controller)->Finish();
  EXPECT_EQ(Allocations(), before);
  EXPECT_GE(planned, 18);
  fs::remove_all(dir);
}

TEST(Controller, CameraDetectionsNeedARigAndNameARigCamera) {
  RuntimeParams params = ShippedRuntimeParams();
  auto bare = Controller::Create(params);
  ASSERT_TRUE(bare.ok());
  EXPECT_EQ((*bare)->UpdateCamera(0, 10, 100, 100), FrameStatus::kNoCalibration);
  RigGeometry rig;
  for (const char* name : {"a", "b"}) {
    RigCamera c;
    c.name = name;
    c.image_width = 640;
    c.image_height = 480;
    c.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
    rig.cameras.push_back(c);
  }
  rig.cameras[1].cam_from_world.translation() = Eigen::Vector3d(-30, 0, 0);
  params.rig = rig;
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ((*c)->UpdateCamera(2, 10, 100, 100), FrameStatus::kUnknownCamera);
  EXPECT_EQ((*c)->UpdateCamera(0, NAN, 100, 100), FrameStatus::kNotFinite);
  // The grid starts here: a point of one camera alone, no measurement.
  EXPECT_EQ((*c)->UpdateCamera(0, 10, 100, 100), FrameStatus::kNoMeasurement);
  EXPECT_EQ((*c)->UpdateCamera(1, 11, 100, 100), FrameStatus::kCameraStored);
  EXPECT_EQ((*c)->UpdateCamera(0, 5, 100, 100), FrameStatus::kTimeBackwards);
  params.rig_triangulation.point_rate_hz = -1;
  auto bad = Controller::Create(params);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("rig.yml: rig triangulation: point_rate_hz"), std::string::npos)
      << bad.error().message;
}

}  // namespace
}  // namespace spinstrike

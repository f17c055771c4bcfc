// Extraction against the simulator's truth (lib/sim): throws found, spin classes, labels
// against the exact plane crossing, point-11 velocity and az11 against the true state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "spinstrike/dataset.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

using Table = std::map<std::string, std::vector<double>>;
Table ReadTable(const std::string& path, std::vector<std::string>* spins = nullptr) {
  Table t;
  auto r = CsvReader::Open(path);
  EXPECT_TRUE(r.ok());
  while (*r->Next())
    for (size_t c = 0; c < r->header().size(); ++c) {
      if (spins && r->header()[c] == "spin") spins->push_back(r->Text(static_cast<int>(c)));
      auto v = r->Number(static_cast<int>(c));
      t[r->header()[c]].push_back(v.ok() ? *v : std::nan(""));
    }
  return t;
}

struct Simulated {
  std::string dir;
  Scenario scenario;
};

// A simulation of `config` (configs/), made once per test binary.
const Simulated& Sim(const std::string& config = "paper-scenario.yml") {
  static std::map<std::string, Simulated> sims;
  auto it = sims.find(config);
  if (it != sims.end()) return it->second;
  Simulated s;
  s.dir = (fs::temp_directory_path() / ("spinstrike_dataset_" + std::to_string(::getpid()) + "_" + config)).string();
  auto sc = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/" + config);
  EXPECT_TRUE(sc.ok());
  s.scenario = *sc;
  SimulationOptions o;
  o.out_dir = s.dir;
  o.throws = 120;
  o.seed = 17;
  auto r = RunSimulation(s.scenario, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return sims.emplace(config, s).first->second;
}

struct Errors {
  int truth = 0, found = 0, spin_ok = 0;
  double x = 0, z = 0, t = 0, vy = 0, vz = 0, az = 0, az_bias = 0;  // mean |error| (az_bias: mean)
};

Errors Compare(const ExtractionResult& result, const Simulated& sim = Sim()) {
  std::vector<std::string> spins;
  const Table truth = ReadTable(sim.dir + "/truth.csv", &spins);
  const Table frames = ReadTable(sim.dir + "/truth_frames.csv");
  std::map<long long, size_t> frame_at;  // t_ms (rounded to us) -> row
  for (size_t i = 0; i < frames.at("t_ms").size(); ++i) frame_at[std::llround(frames.at("t_ms")[i] * 1000)] = i;
  const Dataset& ds = result.dataset;
  Errors e;
  e.truth = static_cast<int>(truth.at("throw").size());
  const double k_m = sim.scenario.ball.k_magnus_per_rad, decay = sim.scenario.ball.spin_decay_per_s;
  for (int i = 0; i < e.truth; ++i) {
    const double t0 = truth.at("t_launch_ms")[i], t_hit = truth.at("t_hit_abs_ms")[i];
    const DatasetRow* row = nullptr;
    for (const auto& r : ds.rows) {
      const double t1 = ds.Extra(r, "t1_ms");
      if (t1 >= t0 && t1 <= t_hit) row = &r;
    }
    if (row == nullptr) continue;
    ++e.found;
    e.spin_ok += row->spin == spins[i];
    e.x += std::abs(row->x_hit - truth.at("x_hit")[i]);
    e.z += std::abs(row->z_hit - truth.at("z_hit")[i]);
    e.t += std::abs(row->t11_ms + row->t_hit_ms - t_hit);
    const size_t f = frame_at.at(std::llround(row->t11_ms * 1000));
    const double vx = frames.at("vx_cm_s")[f], vy = frames.at("vy_cm_s")[f], vz = frames.at("vz_cm_s")[f];
    e.vy += std::abs(row->vy11 - vy);
    e.vz += std::abs(row->vz11 - vz);
    // True Magnus a_z = k_M (w x v)_z, the spin decayed since launch.
    const double s = std::exp(-decay * MsToS(row->t11_ms - t0));
    const double wx = s * truth.at("wx0_rad_s")[i], wy = s * truth.at("wy0_rad_s")[i];
    const double az = k_m * (wx * vy - wy * vx);
    e.az += std::abs(row->az11 - az);
    e.az_bias += row->az11 - az;
  }
  const double n = std::max(1, e.found);
  for (double* v : {&e.x, &e.z, &e.t, &e.vy, &e.vz, &e.az, &e.az_bias}) *v /= n;
  std::printf("found %d/%d, spin ok %d; mean |err| x %.3f z %.3f cm, t %.3f ms, vy %.1f vz %.1f cm/s, "
              "az11 %.1f cm/s^2 (bias %.1f)\n",
              e.found, e.truth, e.spin_ok, e.x, e.z, e.t, e.vy, e.vz, e.az, e.az_bias);
  return e;
}

void ExpectIssueFigures(const Errors& e) {
  EXPECT_GE(e.found, 0.99 * e.truth);
  EXPECT_GE(e.spin_ok, 0.99 * e.truth);
  EXPECT_LE(e.x, 0.5);
  EXPECT_LE(e.z, 0.5);
  EXPECT_LE(e.t, 2.0);
  EXPECT_LT(e.vy, 25.0);
  EXPECT_LT(e.vz, 8.0);
  EXPECT_LT(e.az, 70.0);  // ~0.7 m/s^2 per 3 mm (PHYSICS.md); the sim's z noise is smaller
  EXPECT_LT(std::abs(e.az_bias), 15.0);
}

TEST(Extract, DetectionsLogMeetsTheIssueFiguresAgainstSimulatorTruth) {
  const Simulated& sim = Sim();
  auto calib = LoadStereoCalibration(sim.dir + "/stereo.yml");
  ASSERT_TRUE(calib.ok());
  ExtractionOptions o;
  auto src = OpenDetectionsLog(sim.dir + "/detections.csv", *calib, o.stereo);
  ASSERT_TRUE(src.ok()) << src.error().message;
  auto result = ExtractDataset(**src, o);
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_GT((*src)->stats().epipolar_rejected, 0);  // the simulator's false detections
  ExpectIssueFigures(Compare(*result));
}

TEST(Extract, PositionsLogMeetsTheIssueFiguresAgainstSimulatorTruth) {
  auto src = OpenPositionsLog(Sim().dir + "/positions.csv");
  ASSERT_TRUE(src.ok());
  auto result = ExtractDataset(**src, ExtractionOptions{});
  ASSERT_TRUE(result.ok()) << result.error().message;
  ExpectIssueFigures(Compare(*result));
}

// Served balls (configs/serve-scenario.yml: first bounce on the launcher's half, then one or
// more on the robot's), plane 20 cm inside the end line: the labels hold against the truth.
TEST(Extract, ServedBallsMeetTheLabelFiguresAgainstSimulatorTruth) {
  const Simulated& sim = Sim("serve-scenario.yml");
  auto src = OpenPositionsLog(sim.dir + "/positions.csv");
  ASSERT_TRUE(src.ok());
  ExtractionOptions o;
  o.labels.y_hp_cm = sim.scenario.hitting_plane_y_cm;
  auto result = ExtractDataset(**src, o);
  ASSERT_TRUE(result.ok()) << result.error().message;
  std::printf("%s\n", result->summary.BriefReport().c_str());
  const Errors e = Compare(*result, sim);
  EXPECT_GE(e.found, 0.95 * e.truth);  // a few slow balls bounce right at the plane: too few label points
  EXPECT_LE(e.x, 0.5);
  EXPECT_LE(e.z, 0.5);
  EXPECT_LE(e.t, 2.0);
  for (const DatasetRow& row : result->dataset.rows) {
    EXPECT_GE(result->dataset.Extra(row, "n_bounces"), 2.0) << "throw " << row.throw_id;
    EXPECT_GT(result->dataset.Extra(row, "bounce_y"), MToCm(sim.scenario.geometry.net_y_m)) << "throw " << row.throw_id;
  }
}

TEST(Extract, DatasetRoundTripsThroughTheIoReaderWithTheExtraColumns) {
  auto src = OpenPositionsLog(Sim().dir + "/positions.csv");
  ASSERT_TRUE(src.ok());
  auto result = ExtractDataset(**src, ExtractionOptions{});
  ASSERT_TRUE(result.ok());
  const std::string path = Sim().dir + "/dataset.csv";
  ASSERT_TRUE(WriteDataset(path, result->dataset).ok());
  auto back = ReadDataset(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->rows.size(), result->dataset.rows.size());
  EXPECT_EQ(back->extra_columns, ExtraDatasetColumns());
  for (const auto& r : back->rows) {
    EXPECT_GT(back->Extra(r, "n_pre_bounce"), 10);
    EXPECT_LT(std::abs(back->Extra(r, "bounce_y")), 137.0);  // on the robot's half
    EXPECT_GT(r.t_hit_ms, 0);
  }
}

TEST(Extract, ReportHasCountsAndFigure2Plot) {
  auto src = OpenPositionsLog(Sim().dir + "/positions.csv");
  ASSERT_TRUE(src.ok());
  auto result = ExtractDataset(**src, ExtractionOptions{});
  ASSERT_TRUE(result.ok());
  const std::string dir = Sim().dir + "/report";
  ASSERT_TRUE(WriteExtractionReport(dir, *result, ExtractionOptions{}, "positions.csv").ok());
  auto md = ReadFile(dir + "/extraction.md");
  ASSERT_TRUE(md.ok());
  EXPECT_NE(md->find("throws found"), std::string::npos);
  EXPECT_NE(md->find("flights_vs_drag_model.png"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/flights_vs_drag_model.png"));
  EXPECT_TRUE(fs::exists(dir + "/hist_az11.png"));
}

}  // namespace
}  // namespace spinstrike

namespace spinstrike {
namespace {

// One flight sampled at 60 fps from t = 0 until `until_s`, a few idle frames around it.
class FlightSource : public SampleSource {
 public:
  FlightSource(const FlightPath& path, double until_s) : path_(path), until_s_(until_s) {}
  Result<bool> Next(LogSample* s) override {
    const double t_s = (frame_ - 5) / 60.0;
    if (t_s > until_s_ + 0.1) return false;
    s->frame = frame_++;
    s->t_ms = SToMs(t_s) + 1000.0;
    s->valid = t_s >= 0.0 && t_s <= until_s_;
    if (s->valid) s->p_cm = MToCm(1.0) * path_.StateAt(t_s).p_m;
    ++stats_.frames;
    stats_.measured += s->valid;
    return true;
  }
  const SourceStats& stats() const override { return stats_; }
  std::string name() const override { return "served flight"; }

 private:
  const FlightPath& path_;
  double until_s_;
  long long frame_ = 0;
  SourceStats stats_;
};

// A served ball whose second bounce (on the robot's half) comes a frame or two before the
// hitting plane: the label fit must stay after that bounce (a fit across it is cm off).
TEST(Extract, LabelsOfAServedBallComeFromThePointsAfterItsLastBounce) {
  PhysicsParams world;
  world.ball.k_drag_per_m = 0.14;
  world.ball.k_magnus_per_rad = 0.002;
  BallState s;
  s.p_m = {0.05, 3.2, 0.3};
  s.v_mps = {-0.1, -5.7, 0.6};
  s.w_radps = {150, 0, 0};
  FlightOptions fo;
  fo.step_s = 0.25e-3;
  fo.hitting_plane_y_m = 0.20;
  const FlightPath path = FlightPath::Integrate(world.ball, world.table, world.geometry, s, 0.0, fo);
  const FlightEvent* plane = path.Find(FlightEventType::kHittingPlane);
  ASSERT_NE(plane, nullptr);
  std::vector<const FlightEvent*> bounces;
  for (const FlightEvent& e : path.events())
    if (e.type == FlightEventType::kTableBounce && e.t_s < plane->t_s) bounces.push_back(&e);
  ASSERT_EQ(bounces.size(), 2u);
  EXPECT_GT(bounces[0]->before.p_m.y(), 0.5 * world.geometry.length_m);
  const double frames_after_bounce = (plane->t_s - bounces[1]->t_s) * 60.0;
  std::printf("bounces at y %.2f, %.2f m; plane %.1f frames after the second\n", bounces[0]->before.p_m.y(),
              bounces[1]->before.p_m.y(), frames_after_bounce);
  ASSERT_LT(frames_after_bounce, 3.0);  // inside the label fit's reach

  FlightSource source(path, plane->t_s + 0.15);
  ExtractionOptions o;
  o.labels.y_hp_cm = 20;
  auto result = ExtractDataset(source, o);
  ASSERT_TRUE(result.ok()) << result.error().message;
  ASSERT_EQ(result->dataset.rows.size(), 1u) << result->summary.BriefReport();
  const DatasetRow& row = result->dataset.rows[0];
  EXPECT_NEAR(row.z_hit, MToCm(plane->before.p_m.z()), 0.3);
  EXPECT_NEAR(row.x_hit, MToCm(plane->before.p_m.x()), 0.3);
  EXPECT_NEAR(row.t_hit_ms + row.t11_ms, SToMs(plane->t_s) + 1000.0, 1.0);
  EXPECT_EQ(result->dataset.Extra(row, "n_bounces"), 2.0);
}

}  // namespace
}  // namespace spinstrike

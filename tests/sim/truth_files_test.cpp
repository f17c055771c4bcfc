// The truth files' one reader (ReadSimTruth) against the throws RunSimulation flew.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "spinstrike/sim.hpp"

namespace spinstrike {
namespace {

namespace fs = std::filesystem;

struct Flown {
  std::string dir;
  std::map<int, SimulatedThrow> throws;  // as the simulator flew them
};

// 12 throws of the paper scenario, with the flights kept from on_throw.
const Flown& Flights() {
  static const Flown flown = [] {
    Flown f;
    f.dir = (fs::temp_directory_path() / ("spinstrike_truthfiles_" + std::to_string(::getpid()))).string();
    fs::remove_all(f.dir);
    auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
    EXPECT_TRUE(s.ok());
    SimulationOptions o;
    o.out_dir = f.dir;
    o.throws = 12;
    o.seed = 3;
    o.on_throw = [&f](const SimulatedThrow& t, const std::vector<WorldPoint>&) {
      f.throws.emplace(t.index, t);
      return Status::Ok();
    };
    EXPECT_TRUE(RunSimulation(*s, o).ok());
    return f;
  }();
  return flown;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = (fs::path(Flights().dir) / name).string();
  EXPECT_TRUE(WriteFileAtomically(path, text).ok());
  return path;
}

// The text with field `column` of data line `row` (1 = first data line) replaced.
std::string SetField(const std::string& csv, int row, int column, const std::string& value) {
  size_t at = 0;
  for (int l = 0; l < row; ++l) at = csv.find('\n', at) + 1;
  for (int c = 0; c < column; ++c) at = csv.find(',', at) + 1;
  const size_t end = csv.find_first_of(",\n", at);
  return csv.substr(0, at) + value + csv.substr(end);
}

TEST(TruthFiles, ReadBackTheCrossingsAndStatesOfTheFlightsTheSimulatorFlew) {
  const Flown& f = Flights();
  auto truth = ReadSimTruth(f.dir);
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  ASSERT_EQ(truth->throws.size(), f.throws.size());
  for (const TruthThrow& t : truth->throws) {
    const SimulatedThrow& th = f.throws.at(t.throw_id);
    EXPECT_EQ(t.spin, th.spin);
    EXPECT_NEAR(t.x_hit, MToCm(th.plane()->before.p_m.x()), 1e-6);
    EXPECT_NEAR(t.z_hit, MToCm(th.plane()->before.p_m.z()), 1e-6);
    EXPECT_NEAR(t.t_hit_abs_ms, SToMs(th.plane()->t_s), 1e-4);
    EXPECT_NEAR(t.bounce_y_cm, MToCm(th.bounce()->before.p_m.y()), 1e-6);
    EXPECT_NEAR((t.w0_rad_s - th.launch.w_radps).norm(), 0.0, 1e-6);
    EXPECT_EQ(truth->ThrowAtFrame(t.first_frame), &t);
    EXPECT_EQ(truth->ThrowAtFrame(t.last_frame), &t);
    const auto frames = truth->FramesOf(t.throw_id);
    ASSERT_FALSE(frames.empty());
    for (const TruthFrame* fr : frames) {
      const BallState s = th.path.StateAt(MsToS(fr->t_ms));
      EXPECT_NEAR((fr->p_cm - MToCm(1.0) * s.p_m).norm(), 0.0, 1e-5) << "frame " << fr->frame;
      EXPECT_NEAR((fr->v_cm_s - MToCm(1.0) * s.v_mps).norm(), 0.0, 1e-4) << "frame " << fr->frame;
    }
  }
  EXPECT_EQ(truth->ThrowAtFrame(truth->throws.front().first_frame - 1), nullptr);  // idle frames before the first serve
  // truth.csv alone, by its path.
  auto only = ReadSimTruth(f.dir + "/truth.csv", /*with_frames=*/false);
  ASSERT_TRUE(only.ok()) << only.error().message;
  EXPECT_TRUE(only->frames.empty());
  EXPECT_EQ(only->throws.size(), truth->throws.size());
}

TEST(TruthFiles, AMissingColumnANanOrAnUnknownThrowNamesTheFileLineAndColumn) {
  const Flown& f = Flights();
  const std::string text = *ReadFile(f.dir + "/truth.csv");
  // Column 21 is z_hit (TruthColumns order).
  ASSERT_EQ(TruthColumns()[21], "z_hit");
  const std::string nan = WriteTemp("nan.csv", SetField(text, 2, 21, "nan"));
  auto r = ReadTruthCsv(nan);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(nan + ":3: column 'z_hit'"), std::string::npos) << r.error().message;

  const std::string renamed = WriteTemp("renamed.csv", "thro" + text.substr(text.find(',')));
  r = ReadTruthCsv(renamed);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(renamed), std::string::npos);
  EXPECT_NE(r.error().message.find("throw"), std::string::npos) << r.error().message;

  const std::string spin = WriteTemp("spin.csv", SetField(text, 1, 1, "sidespin"));
  r = ReadTruthCsv(spin);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(spin + ":2: column 'spin'"), std::string::npos) << r.error().message;

  auto missing = ReadSimTruth(f.dir + "/nothere");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find(f.dir + "/nothere"), std::string::npos) << missing.error().message;

  // A frame given to a throw that is not in flight then.
  const std::string frames = *ReadFile(f.dir + "/truth_frames.csv");
  const std::string dir = f.dir + "/wrong_throw";
  fs::create_directories(dir);
  ASSERT_TRUE(WriteFileAtomically(dir + "/truth.csv", text).ok());
  ASSERT_TRUE(WriteFileAtomically(dir + "/truth_frames.csv", SetField(frames, 1, 2, "7")).ok());
  auto wrong = ReadSimTruth(dir);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find(dir + "/truth_frames.csv"), std::string::npos) << wrong.error().message;
  EXPECT_NE(wrong.error().message.find("throw 7"), std::string::npos) << wrong.error().message;
}

}  // namespace
}  // namespace spinstrike

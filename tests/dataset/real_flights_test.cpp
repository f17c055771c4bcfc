// Spin classes of the 88 real MPI launcher flights (data/real/mpi-launcher, ~180 Hz,
// launcher labels top/back/none), at the native rate and resampled to the paper's 60 Hz;
// the lfg launcher's 365 flights against its settings; ResampleToFrameRate itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "spinstrike/dataset.hpp"

namespace spinstrike {
namespace {

const std::string kDir = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/mpi-launcher/";

struct Label {
  std::string spin;
  double t_first_ms, t_last_ms;
};

std::vector<Label> Labels() {
  std::vector<Label> out;
  auto r = CsvReader::Open(kDir + "throws.csv", {"spin", "t_first_ms", "t_last_ms"});
  EXPECT_TRUE(r.ok());
  while (*r->Next())
    out.push_back({r->Text(r->Column("spin")), *r->Number(r->Column("t_first_ms")), *r->Number(r->Column("t_last_ms"))});
  return out;
}

// Confusion counts label -> class, over throws found (matched by the time of point 1).
// hz = 0: at the recorded rate.
std::map<std::string, std::map<std::string, int>> Classify(double hz) {
  auto src = OpenPositionsLog(kDir + "positions.csv");
  EXPECT_TRUE(src.ok());
  std::unique_ptr<SampleSource> source = std::move(*src);
  if (hz > 0) source = ResampleToFrameRate(std::move(source), hz);
  ExtractionOptions o;
  o.labels.y_hp_cm = 20;  // data/real/mpi-launcher/README.md: flights end near y = 0..15 cm
  auto result = ExtractDataset(*source, o);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  std::map<std::string, std::map<std::string, int>> confusion;
  std::map<std::string, std::pair<double, int>> az;  // label/class -> sum, count
  if (!result.ok()) return confusion;
  for (const Label& l : Labels()) {
    std::string cls = "not_found";
    for (const ThrowSummary& t : result->summary.throws)
      if (t.t1_ms >= l.t_first_ms && t.t1_ms <= l.t_last_ms) {
        cls = t.spin;
        az[l.spin + "->" + cls].first += t.spin_az_cm_s2;
        ++az[l.spin + "->" + cls].second;
      }
    ++confusion[l.spin][cls];
  }
  for (const auto& [k, v] : az) std::printf("  mean spin az %s: %.0f cm/s^2 (%d)\n", k.c_str(), v.first / v.second, v.second);
  for (const auto& [label, row] : confusion) {
    std::printf("%s, label %s:", hz > 0 ? "60 fps" : "180 Hz", label.c_str());
    for (const auto& [cls, n] : row) std::printf(" %s %d", cls.c_str(), n);
    std::printf("\n");
  }
  return confusion;
}

TEST(RealFlights, TopAndBackspinFlightsAreClassifiedAtTheNative180Hz) {
  auto c = Classify(0);
  EXPECT_EQ(c["top"]["top"], 15);
  EXPECT_EQ(c["back"]["back"], 15);
  // The 48 flights of no_spin_robot_simple come out none; the 10 of mn5008_no_spin show a
  // steady downward excess of ~-55 cm/s^2 (a little topspin from the launcher wheels, or
  // k_D off) and come out top: see docs/dataset.md.
  EXPECT_GE(c["none"]["none"], 48);
}

TEST(RealFlights, TopAndBackspinFlightsAreClassifiedResampledTo60Hz) {
  auto c = Classify(60);
  EXPECT_EQ(c["top"]["top"], 15);
  EXPECT_EQ(c["back"]["back"], 15);
  EXPECT_GE(c["none"]["none"], 48);
}

// The lfg recordings' classes at 60 fps against the launcher's top/back setting wx, for
// settings strong enough to tell (|wx| >= 2; data/real/lfg-launcher/README.md).
TEST(RealFlights, LfgClassesAt60FpsFollowTheStrongSettings) {
  const std::string dir = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/lfg-launcher/";
  auto src = OpenPositionsLog(dir + "positions.csv");
  ASSERT_TRUE(src.ok());
  auto source = ResampleToFrameRate(std::move(*src), 60.0);
  ExtractionOptions o;
  o.labels.y_hp_cm = 20;
  auto result = ExtractDataset(*source, o);
  ASSERT_TRUE(result.ok()) << result.error().message;
  auto r = CsvReader::Open(dir + "throws.csv", {"wx", "t_first_ms", "n_points"});
  ASSERT_TRUE(r.ok());
  std::vector<std::pair<double, int>> starts;  // t_first_ms, wx
  while (*r->Next()) starts.push_back({*r->Number(r->Column("t_first_ms")), static_cast<int>(*r->Number(r->Column("wx")))});
  int strong = 0, right = 0, found = 0;
  for (size_t k = 0; k < starts.size(); ++k) {
    if (std::abs(starts[k].second) < 2) continue;
    ++strong;
    const double t_end = k + 1 < starts.size() ? starts[k + 1].first : 1e18;
    for (const ThrowSummary& t : result->summary.throws)
      if (t.t1_ms >= starts[k].first - 1e-6 && t.t1_ms < t_end) {
        ++found;
        right += t.spin == (starts[k].second > 0 ? "top" : "back");
        break;
      }
  }
  // The same over the dataset's rows (the throws kept for the predictors).
  int kept = 0, kept_right = 0;
  for (size_t k = 0; k < starts.size(); ++k) {
    if (std::abs(starts[k].second) < 2) continue;
    const double t_end = k + 1 < starts.size() ? starts[k + 1].first : 1e18;
    for (const DatasetRow& row : result->dataset.rows) {
      const double t1 = result->dataset.Extra(row, "t1_ms");
      if (t1 >= starts[k].first - 1e-6 && t1 < t_end) {
        ++kept;
        kept_right += row.spin == (starts[k].second > 0 ? "top" : "back");
        break;
      }
    }
  }
  std::printf("lfg at 60 fps, |wx| >= 2: %d flights, %d found by the segmentation, %d of them classed as set (%.1f %%); "
              "of the %d kept in the dataset %d (%.1f %%)\n",
              strong, found, right, 100.0 * right / std::max(1, found), kept, kept_right,
              100.0 * kept_right / std::max(1, kept));
  EXPECT_GE(found, 100);
  EXPECT_GE(right, 0.9 * found);  // measured: see docs/real-flights.md
  EXPECT_GE(kept, 100);
  EXPECT_GE(kept_right, 0.97 * kept);  // the goal; measured 141 / 143
}

// A fake source with samples at the given times (all measured, x = the sample's index).
class TimesSource : public SampleSource {
 public:
  explicit TimesSource(std::vector<double> t) : t_(std::move(t)) {}
  Result<bool> Next(LogSample* s) override {
    if (i_ >= t_.size()) return false;
    s->frame = static_cast<long long>(i_);
    s->t_ms = t_[i_];
    s->valid = i_ % 7 != 6;  // every 7th sample not measured
    s->p_cm = {static_cast<double>(i_), 0, 0};
    ++i_;
    return true;
  }
  const SourceStats& stats() const override { return stats_; }
  std::string name() const override { return "times"; }

 private:
  std::vector<double> t_;
  size_t i_ = 0;
  SourceStats stats_;
};

TEST(ResampleToFrameRate, KeepsTheMeasuredSampleNearestEachFrameTimeAsRecorded) {
  // 300 Hz with jitter, a 500 ms gap after 1 s.
  std::vector<double> t;
  for (int i = 0; i < 300; ++i) t.push_back(3.3333 * i + 0.9 * std::sin(i));
  for (int i = 0; i < 150; ++i) t.push_back(1500.0 + 3.3333 * i);
  std::vector<double> kept_t;
  std::vector<long long> frames;
  auto out = ResampleToFrameRate(std::make_unique<TimesSource>(t), 60.0);
  LogSample s;
  while (*out->Next(&s)) {
    ASSERT_TRUE(s.valid);
    const size_t i = static_cast<size_t>(s.p_cm.x());
    ASSERT_EQ(t[i], s.t_ms);  // the sample's own time: nothing interpolated
    const double frame_t = t[0] + (s.frame - 1) * 1000.0 / 60.0;
    // No other measured sample is nearer this frame's time.
    for (size_t j = 0; j < t.size(); ++j) {
      if (j % 7 == 6) continue;
      EXPECT_GE(std::abs(t[j] - frame_t) + 1e-9, std::abs(s.t_ms - frame_t)) << i << " " << j;
    }
    EXPECT_LE(std::abs(s.t_ms - frame_t), 500.0 / 60.0);
    kept_t.push_back(s.t_ms);
    frames.push_back(s.frame);
  }
  // One per frame time over the two spans: 60 in the first second, 30 in the 500 ms after the gap.
  EXPECT_NEAR(static_cast<double>(kept_t.size()), 60 + 30, 2);
  for (size_t k = 1; k < frames.size(); ++k) EXPECT_GT(frames[k], frames[k - 1]);
  EXPECT_EQ(out->stats().frames, static_cast<long long>(kept_t.size()));
}

}  // namespace
}  // namespace spinstrike

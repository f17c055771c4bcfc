// Spin classes of the 88 real MPI launcher flights (data/real/mpi-launcher, ~180 Hz,
// launcher labels top/back/none), at the native rate and resampled to the paper's 60 Hz.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "spinstrike/dataset.hpp"

namespace spinstrike {
namespace {

const std::string kDir = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/mpi-launcher/";

// Every `keep`-th measured frame of the positions log, as a source.
class Resampled : public SampleSource {
 public:
  Resampled(std::unique_ptr<SampleSource> inner, int keep) : inner_(std::move(inner)), keep_(keep) {}
  Result<bool> Next(LogSample* s) override {
    while (true) {
      auto more = inner_->Next(s);
      if (!more || !*more) return more;
      if (count_++ % keep_ == 0) return true;
    }
  }
  const SourceStats& stats() const override { return inner_->stats(); }
  std::string name() const override { return inner_->name(); }

 private:
  std::unique_ptr<SampleSource> inner_;
  int keep_;
  long long count_ = 0;
};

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
std::map<std::string, std::map<std::string, int>> Classify(int keep) {
  auto src = OpenPositionsLog(kDir + "positions.csv");
  EXPECT_TRUE(src.ok());
  Resampled source(std::move(*src), keep);
  ExtractionOptions o;
  o.labels.y_hp_cm = 20;  // data/real/mpi-launcher/README.md: flights end near y = 0..15 cm
  auto result = ExtractDataset(source, o);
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
    std::printf("%d Hz-ish, label %s:", keep == 1 ? 180 : 180 / keep, label.c_str());
    for (const auto& [cls, n] : row) std::printf(" %s %d", cls.c_str(), n);
    std::printf("\n");
  }
  return confusion;
}

TEST(RealFlights, TopAndBackspinFlightsAreClassifiedAtTheNative180Hz) {
  auto c = Classify(1);
  EXPECT_EQ(c["top"]["top"], 15);
  EXPECT_EQ(c["back"]["back"], 15);
  // The 48 flights of no_spin_robot_simple come out none; the 10 of mn5008_no_spin show a
  // steady downward excess of ~-55 cm/s^2 (a little topspin from the launcher wheels, or
  // k_D off) and come out top: see docs/dataset.md.
  EXPECT_GE(c["none"]["none"], 48);
}

TEST(RealFlights, TopAndBackspinFlightsAreClassifiedResampledTo60Hz) {
  auto c = Classify(3);
  EXPECT_EQ(c["top"]["top"], 15);
  EXPECT_EQ(c["back"]["back"], 15);
  EXPECT_GE(c["none"]["none"], 48);
}

}  // namespace
}  // namespace spinstrike

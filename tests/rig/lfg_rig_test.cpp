// The shipped configs/rig-lfg.yml (import-rig of the bundled lfg calibrations, docs/rig.md)
// against ground truth it never saw: the source's own triangulated first flight
// (positions.csv, already in the table frame) projected through the rig lands on that
// recording's raw detections of each camera. A wrong frame conversion (sign, axis, unit)
// puts the ball metres away or outside the images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

const std::string kData = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/lfg-launcher/";

struct Sample {
  double t_ms;
  Eigen::Vector3d p;
};

// The first flight: the first n_points rows of positions.csv (throws.csv's throw 1).
std::vector<Sample> FirstFlight() {
  auto throws = CsvReader::Open(kData + "throws.csv", {"throw", "source_file", "n_points"});
  EXPECT_TRUE(throws.ok());
  EXPECT_TRUE(*throws->Next());
  EXPECT_EQ(throws->Text(throws->Column("source_file")), "n1_n1.csv");
  const int n = static_cast<int>(*throws->Number(throws->Column("n_points")));
  auto csv = CsvReader::Open(kData + "positions.csv", {"t_ms", "x_cm", "y_cm", "z_cm"});
  EXPECT_TRUE(csv.ok());
  std::vector<Sample> out;
  while (static_cast<int>(out.size()) < n && *csv->Next())
    out.push_back({*csv->Number(csv->Column("t_ms")),
                   {*csv->Number(csv->Column("x_cm")), *csv->Number(csv->Column("y_cm")),
                    *csv->Number(csv->Column("z_cm"))}});
  return out;
}

struct Detection {
  double t_ms;
  Eigen::Vector2d uv;
};

std::vector<Detection> Detections(const std::string& camera) {
  auto csv = CsvReader::Open(kData + "camera-detections/n1_n1.csv", {"camera", "t_ms", "u", "v"});
  EXPECT_TRUE(csv.ok());
  std::vector<Detection> out;
  while (*csv->Next())
    if (csv->Text(csv->Column("camera")) == camera)
      out.push_back({*csv->Number(csv->Column("t_ms")), {*csv->Number(csv->Column("u")), *csv->Number(csv->Column("v"))}});
  return out;
}

// The flight's position at time t (linear between samples); false outside the flight.
bool At(const std::vector<Sample>& f, double t, Eigen::Vector3d* p) {
  if (t < f.front().t_ms || t > f.back().t_ms) return false;
  auto it = std::lower_bound(f.begin(), f.end(), t, [](const Sample& s, double x) { return s.t_ms < x; });
  if (it == f.begin()) {
    *p = it->p;
    return true;
  }
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double w = b.t_ms > a.t_ms ? (t - a.t_ms) / (b.t_ms - a.t_ms) : 0.0;
  *p = a.p + w * (b.p - a.p);
  return true;
}

struct Fit {
  double offset_ms = 0, median_px = 1e9, p90_px = 1e9;
  int matched = 0, inside = 0;
};

// Residuals of the detections during the flight, the detection clock = flight clock + offset.
Fit Score(const RigCamera& cam, const LensModel& lens, const std::vector<Sample>& flight,
          const std::vector<Detection>& dets, double offset_ms) {
  std::vector<double> r;
  Fit fit;
  fit.offset_ms = offset_ms;
  for (const Detection& d : dets) {
    Eigen::Vector3d p;
    Eigen::Vector2d uv;
    if (!At(flight, d.t_ms - offset_ms, &p) || !ProjectWorld(cam, lens, p, &uv)) continue;
    if (uv.x() >= 0 && uv.y() >= 0 && uv.x() < cam.image_width && uv.y() < cam.image_height) ++fit.inside;
    r.push_back((uv - d.uv).norm());
  }
  fit.matched = static_cast<int>(r.size());
  if (r.size() < 20) return fit;
  std::sort(r.begin(), r.end());
  fit.median_px = r[r.size() / 2];
  fit.p90_px = r[r.size() * 9 / 10];
  return fit;
}

// The two logs' clocks start at different events: the offset that fits best (1 ms steps
// over +-2 s, then 0.1 ms).
Fit BestFit(const RigCamera& cam, const std::vector<Sample>& flight) {
  auto lens = LensModel::Create(cam.K, cam.D, "K", "D");
  EXPECT_TRUE(lens.ok());
  const std::vector<Detection> dets = Detections(cam.name);
  EXPECT_GT(dets.size(), 50u) << cam.name;
  Fit best;
  for (double o = -2000; o <= 2000; o += 1.0)
    if (Fit f = Score(cam, *lens, flight, dets, o); f.matched >= 20 && f.median_px < best.median_px) best = f;
  for (double o = best.offset_ms - 1; o <= best.offset_ms + 1; o += 0.1)
    if (Fit f = Score(cam, *lens, flight, dets, o); f.matched >= 20 && f.median_px < best.median_px) best = f;
  return best;
}

TEST(LfgRig, SourceTriangulationProjectsOntoEachCamerasDetections) {
  auto rig = LoadRig(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/rig-lfg.yml");
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  ASSERT_EQ(rig->rig.cameras.size(), 3u);
  const std::vector<Sample> flight = FirstFlight();
  ASSERT_GT(flight.size(), 200u);
  std::vector<double> offsets;
  for (const RigCamera& cam : rig->rig.cameras) {
    const Fit best = BestFit(cam, flight);
    std::printf("camera %s: clock offset %.1f ms, %d detections in the flight (%d projected inside the image), "
                "median %.2f px, 90%% %.2f px\n",
                cam.name.c_str(), best.offset_ms, best.matched, best.inside, best.median_px, best.p90_px);
    EXPECT_LT(best.median_px, 3.0) << cam.name;
    EXPECT_GE(best.inside, best.matched * 9 / 10) << cam.name;
    EXPECT_GT(best.matched, 50) << cam.name;
    offsets.push_back(best.offset_ms);
  }
  // One clock: the cameras' best offsets agree to a few frames (frames ~5.9 ms apart).
  const auto [lo, hi] = std::minmax_element(offsets.begin(), offsets.end());
  EXPECT_LT(*hi - *lo, 15.0);
}

TEST(LfgRig, ASignErrorInTheFrameConversionIsFarOff) {
  // The check above can tell: the README's transform without its 180 deg turn about z
  // (X = x_src + 39.6 instead of -x_src + 39.6, same for y) misses by far more than pixels.
  auto rig = LoadRig(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/rig-lfg.yml");
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  Eigen::Isometry3d shipped_from_wrong = Eigen::Isometry3d::Identity();  // X_shipped = R_z(180) (X_wrong - c) + c
  shipped_from_wrong.linear() = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  shipped_from_wrong.translation() = Eigen::Vector3d(2 * 39.6, 2 * 36.6, 0);
  TransformRig(rig->rig, shipped_from_wrong.inverse());
  const std::vector<Sample> flight = FirstFlight();
  for (const RigCamera& cam : rig->rig.cameras) {
    const Fit best = BestFit(cam, flight);
    std::printf("camera %s with the sign error: median %.0f px, %d of %d projected inside the image\n", cam.name.c_str(),
                best.median_px, best.inside, best.matched);
    EXPECT_GT(best.median_px, 50.0) << cam.name;
  }
}

}  // namespace
}  // namespace spinstrike

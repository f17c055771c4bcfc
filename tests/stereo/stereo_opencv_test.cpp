// StereoTriangulator's fixed-size arithmetic against the OpenCV functions it replaced, on
// random pixel pairs over the whole 1280x1024 image: cv::undistortPoints (the same
// iteration, so the same pixels), cv::correctMatches (Hartley-Sturm; Lindstrom's iteration
// reaches the same optimum), and the previous OpenCV implementation of Triangulate
// (undistortPoints x2, correctMatches, triangulatePoints), kept here as the reference.
// Rigs: the paper scenario's (configs/paper-scenario.yml), the same poses with strong
// 5- and 8-coefficient distortion, and with 12 (thin prism) and 14 (tilted sensor).
// Also: Triangulate allocates nothing (tests/common/allocation_counter.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <vector>

#include "../common/allocation_counter.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

Scenario PaperScenario() {
  auto s = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  EXPECT_TRUE(s.ok());
  return *s;
}

StereoCalibration PaperCalibration() { return MakeRig(PaperScenario().rig).ToCalibration(); }

// The paper rig's poses and intrinsics with other lens models.
StereoCalibration StrongDistortion(const std::vector<double>& left, const std::vector<double>& right) {
  Scenario s = PaperScenario();
  s.rig.left.distortion = left;
  s.rig.right.distortion = right;
  return MakeRig(s.rig).ToCalibration();
}

StereoCalibration WithD(StereoCalibration c, const std::vector<double>& d1, const std::vector<double>& d2) {
  c.D1 = cv::Mat(d1, true).reshape(1, 1);
  c.D2 = cv::Mat(d2, true).reshape(1, 1);
  return c;
}

// The Eigen types of spinstrike/triangulation.hpp and OpenCV's.
Eigen::Vector2d E(const cv::Vec2d& v) { return {v[0], v[1]}; }
cv::Vec2d Cv(const Eigen::Vector2d& v) { return {v[0], v[1]}; }

const cv::TermCriteria kCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-10);

cv::Vec2d OpenCvUndistort(const cv::Mat& K, const cv::Mat& D, const cv::Vec2d& raw) {
  std::vector<cv::Point2d> src{{raw[0], raw[1]}}, dst;
  cv::undistortPoints(src, dst, K, D, cv::noArray(), K, kCriteria);
  return {dst[0].x, dst[0].y};
}

// The previous implementation of StereoTriangulator (OpenCV calib3d on cv::Mat), verbatim
// in its arithmetic.
struct Reference {
  cv::Mat K1, D1, K2, D2, F, P1, P2;
  cv::Matx33d R, R_world;
  cv::Vec3d T, t_world;
  double threshold_px = 1.5;

  explicit Reference(const StereoCalibration& c, double threshold) : threshold_px(threshold) {
    c.K1.convertTo(K1, CV_64F);
    c.K2.convertTo(K2, CV_64F);
    c.D1.convertTo(D1, CV_64F);
    c.D2.convertTo(D2, CV_64F);
    cv::Mat r, t, rw, tw;
    c.R.convertTo(r, CV_64F);
    c.T.reshape(1, 3).convertTo(t, CV_64F);
    c.R_world.convertTo(rw, CV_64F);
    c.t_world_cm.reshape(1, 3).convertTo(tw, CV_64F);
    R = cv::Matx33d(r);
    T = cv::Vec3d(t);
    R_world = cv::Matx33d(rw);
    t_world = cv::Vec3d(tw);
    const cv::Matx33d tx(0, -T[2], T[1], T[2], 0, -T[0], -T[1], T[0], 0);
    const cv::Matx33d k1(K1), k2(K2);
    const cv::Matx33d f = k2.inv().t() * (tx * R) * k1.inv();
    F = cv::Mat(f * (1.0 / cv::norm(f)));
    cv::Matx34d p1 = cv::Matx34d::zeros(), p2;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) p1(i, j) = i == j ? 1.0 : 0.0;
      for (int j = 0; j < 3; ++j) p2(i, j) = R(i, j);
      p2(i, 3) = T[i];
    }
    P1 = cv::Mat(k1 * p1);
    P2 = cv::Mat(k2 * p2);
  }

  struct Out {
    StereoStatus status = StereoStatus::kMissing;
    cv::Vec2d l_ud, r_ud, l_c, r_c;
    cv::Vec3d world{0, 0, 0};
    double epipolar_px = 0, reprojection_px = 0;
  };

  Out Triangulate(double lu, double lv, double ru, double rv) const {
    Out out;
    out.l_ud = OpenCvUndistort(K1, D1, {lu, lv});
    out.r_ud = OpenCvUndistort(K2, D2, {ru, rv});
    const cv::Matx33d f(F);
    const cv::Vec3d x1(out.l_ud[0], out.l_ud[1], 1.0), x2(out.r_ud[0], out.r_ud[1], 1.0);
    const cv::Vec3d Fx1 = f * x1, Ftx2 = f.t() * x2;
    const double den = std::sqrt(Fx1[0] * Fx1[0] + Fx1[1] * Fx1[1] + Ftx2[0] * Ftx2[0] + Ftx2[1] * Ftx2[1]);
    out.epipolar_px = x2.dot(Fx1) / den;
    if (!(std::abs(out.epipolar_px) <= threshold_px)) {
      out.status = StereoStatus::kEpipolar;
      return out;
    }
    cv::Mat p1(1, 1, CV_64FC2, out.l_ud.val), p2(1, 1, CV_64FC2, out.r_ud.val), n1, n2;
    cv::correctMatches(F, p1, p2, n1, n2);
    out.l_c = n1.at<cv::Vec2d>(0);
    out.r_c = n2.at<cv::Vec2d>(0);
    cv::Vec4d X;
    cv::Mat a(2, 1, CV_64F, out.l_c.val), b(2, 1, CV_64F, out.r_c.val), Xm(4, 1, CV_64F, X.val);
    cv::triangulatePoints(P1, P2, a, b, Xm);
    if (!(std::abs(X[3]) > 1e-12)) {
      out.status = StereoStatus::kBehindCamera;
      return out;
    }
    const cv::Vec3d pc(X[0] / X[3], X[1] / X[3], X[2] / X[3]);
    const cv::Vec3d pr = R * pc + T;
    if (!(pc[2] > 0) || !(pr[2] > 0)) {
      out.status = StereoStatus::kBehindCamera;
      return out;
    }
    out.world = R_world * pc + t_world;
    const double dl = cv::norm(out.l_c - out.l_ud), dr = cv::norm(out.r_c - out.r_ud);
    out.reprojection_px = std::sqrt(0.5 * (dl * dl + dr * dr));
    out.status = StereoStatus::kOk;
    return out;
  }
};

struct Pair {
  cv::Vec2d l, r;
};

bool Inside(const cv::Point2d& p, int w, int h) { return p.x >= 0 && p.y >= 0 && p.x < w && p.y < h; }

// n pairs: a raw pixel uniform over one image (left or right alternately), a point on its
// ray (OpenCV's undistortion) at a random depth -- 10 % behind that camera -- projected
// into the other image with cv::projectPoints; kept if inside it; then pixel noise on both,
// sd per axis uniform in [0, max_noise_px) per pair.
std::vector<Pair> RandomPairs(const StereoCalibration& c, int n, double max_noise_px, std::uint64_t seed) {
  Rng rng(seed);
  const int w = c.image_width, h = c.image_height;
  cv::Mat rvec, rvec_inv;
  cv::Rodrigues(c.R, rvec);
  cv::Rodrigues(c.R.t(), rvec_inv);
  const cv::Mat t_inv = -c.R.t() * c.T;
  std::vector<Pair> out;
  while (static_cast<int>(out.size()) < n) {
    const bool from_left = out.size() % 2 == 0;
    const cv::Mat& K = from_left ? c.K1 : c.K2;
    const cv::Mat& D = from_left ? c.D1 : c.D2;
    const cv::Point2d raw(rng.Uniform(0, w), rng.Uniform(0, h));
    std::vector<cv::Point2d> src{raw}, ray;
    cv::undistortPoints(src, ray, K, D, cv::noArray(), cv::noArray(), kCriteria);
    const double depth = rng.Uniform() < 0.1 ? rng.Uniform(-400, -20) : rng.Uniform(60, 900);
    const std::vector<cv::Point3d> p{{ray[0].x * depth, ray[0].y * depth, depth}};
    const cv::Mat p_other = (from_left ? c.R : c.R.t()) * cv::Mat(cv::Vec3d(p[0].x, p[0].y, p[0].z)) +
                            (from_left ? c.T : t_inv);
    // Behind the first camera, behind the other too: the pair is consistent with the epipolar
    // geometry (a projective relation) and triangulates behind both cameras.
    const double z_other = p_other.at<double>(2);
    if (depth > 0 ? !(z_other > 10) : !(z_other < -10)) continue;
    // Stay inside the cone where the distortion polynomial is monotonic (as lib/sim does).
    if (std::hypot(p_other.at<double>(0), p_other.at<double>(1)) > 1.2 * std::abs(z_other)) continue;
    std::vector<cv::Point2d> proj;
    cv::projectPoints(p, from_left ? rvec : rvec_inv, from_left ? c.T : t_inv, from_left ? c.K2 : c.K1,
                      from_left ? c.D2 : c.D1, proj);
    if (!Inside(proj[0], w, h)) continue;
    Pair pair;
    const double sd = rng.Uniform(0, max_noise_px);
    const cv::Vec2d a(raw.x + sd * rng.Normal(), raw.y + sd * rng.Normal());
    const cv::Vec2d b(proj[0].x + sd * rng.Normal(), proj[0].y + sd * rng.Normal());
    pair.l = from_left ? a : b;
    pair.r = from_left ? b : a;
    out.push_back(pair);
  }
  return out;
}

struct Agreement {
  double undistort_px = 0, corrected_px = 0, world_cm = 0, epipolar_px = 0, reprojection_px = 0;
  int ok = 0, epipolar = 0, behind = 0, status_mismatch = 0;
};

Agreement Compare(const StereoCalibration& c, int n, double max_noise_px, std::uint64_t seed) {
  TriangulationOptions o;
  o.epipolar_threshold_px = 3.0;  // wide: the correction is checked on large displacements too
  auto tri = MakeStereoTriangulator(c, o);
  EXPECT_TRUE(tri.ok()) << tri.error().message;
  const Reference ref(c, tri->threshold_px());
  Agreement g;
  for (const Pair& p : RandomPairs(c, n, max_noise_px, seed)) {
    const Reference::Out r = ref.Triangulate(p.l[0], p.l[1], p.r[0], p.r[1]);
    const StereoPoint s = tri->Triangulate(p.l[0], p.l[1], p.r[0], p.r[1]);
    // Undistortion, both images.
    g.undistort_px = std::max({g.undistort_px, cv::norm(Cv(tri->left_lens().Undistort(E(p.l))) - r.l_ud),
                               cv::norm(Cv(tri->right_lens().Undistort(E(p.r))) - r.r_ud)});
    g.epipolar_px = std::max(g.epipolar_px, std::abs(s.epipolar_px - r.epipolar_px));
    g.status_mismatch += s.status != r.status;
    g.epipolar += r.status == StereoStatus::kEpipolar;
    g.behind += r.status == StereoStatus::kBehindCamera;
    if (r.status == StereoStatus::kEpipolar) continue;
    // Correction of the same (OpenCV-undistorted) pair.
    Eigen::Vector2d l = E(r.l_ud), rr = E(r.r_ud);
    CorrectToEpipolar(tri->fundamental(), l, rr);
    g.corrected_px = std::max({g.corrected_px, cv::norm(Cv(l) - r.l_c), cv::norm(Cv(rr) - r.r_c)});
    if (r.status != StereoStatus::kOk || !s.ok()) continue;
    ++g.ok;
    g.world_cm = std::max(g.world_cm, (s.world_cm - Eigen::Vector3d(r.world[0], r.world[1], r.world[2])).norm());
    g.reprojection_px = std::max(g.reprojection_px, std::abs(s.reprojection_px - r.reprojection_px));
  }
  return g;
}

void ExpectAgreement(const char* rig, const Agreement& g, int n) {
  std::printf("%s: %d pairs (%d ok, %d epipolar, %d behind): max |diff| undistorted %.2e px, corrected %.2e px, "
              "world %.2e cm, Sampson %.2e px, reprojection %.2e px\n",
              rig, n, g.ok, g.epipolar, g.behind, g.undistort_px, g.corrected_px, g.world_cm, g.epipolar_px,
              g.reprojection_px);
  EXPECT_EQ(g.status_mismatch, 0) << rig;
  EXPECT_GT(g.ok, n / 2) << rig;
  EXPECT_GT(g.behind, 0) << rig;    // the behind-camera branch was exercised
  EXPECT_GT(g.epipolar, 0) << rig;  // and the rejection
  EXPECT_LT(g.undistort_px, 1e-8) << rig;
  EXPECT_LT(g.corrected_px, 1e-6) << rig;
  EXPECT_LT(g.world_cm, 1e-6) << rig;
  EXPECT_LT(g.epipolar_px, 1e-8) << rig;
  EXPECT_LT(g.reprojection_px, 1e-6) << rig;
}

constexpr int kPairs = 4000;

TEST(StereoOpenCv, PaperRigAgreesWithOpenCvOverTheWholeImage) {
  ExpectAgreement("paper rig", Compare(PaperCalibration(), kPairs, 1.5, 21), kPairs);
}

TEST(StereoOpenCv, StrongFiveCoefficientDistortionAgreesWithOpenCv) {
  // Barrel distortion moving the image corners by more than 100 px; tangential terms 10x the paper rig's.
  const StereoCalibration c = StrongDistortion({-0.35, 0.18, 0.004, -0.003, -0.04}, {-0.3, 0.12, -0.003, 0.002, 0.02});
  ExpectAgreement("strong k1..k3", Compare(c, kPairs, 1.5, 22), kPairs);
}

TEST(StereoOpenCv, RationalEightCoefficientDistortionAgreesWithOpenCv) {
  const StereoCalibration c = StrongDistortion({-0.2, 0.5, 0.002, 0.001, 0.1, 0.15, 0.4, 0.2},
                                               {0.3, -0.1, -0.002, 0.001, 0.05, 0.6, -0.2, 0.1});
  ExpectAgreement("rational k1..k6", Compare(c, kPairs, 1.5, 23), kPairs);
}

TEST(StereoOpenCv, ThinPrismAndTiltedSensorModelsAgreeWithOpenCv) {
  const StereoCalibration base = StrongDistortion({-0.3, 0.1, 0.002, -0.001, 0.0}, {-0.25, 0.08, -0.001, 0.002, 0.0});
  const StereoCalibration c12 = WithD(base, {-0.3, 0.1, 0.002, -0.001, 0.0, 0, 0, 0, 0.003, -0.001, -0.002, 0.0005},
                                      {-0.25, 0.08, -0.001, 0.002, 0.0, 0, 0, 0, -0.002, 0.001, 0.003, -0.001});
  ExpectAgreement("thin prism (12)", Compare(c12, kPairs, 1.5, 24), kPairs);
  const StereoCalibration c14 =
      WithD(base, {-0.3, 0.1, 0.002, -0.001, 0.0, 0, 0, 0, 0.003, -0.001, -0.002, 0.0005, 0.01, -0.02},
            {-0.25, 0.08, -0.001, 0.002, 0.0, 0, 0, 0, -0.002, 0.001, 0.003, -0.001, -0.015, 0.008});
  ExpectAgreement("tilted sensor (14)", Compare(c14, kPairs, 1.5, 25), kPairs);
  const StereoCalibration c4 = WithD(base, {-0.3, 0.1, 0.002, -0.001}, {-0.25, 0.08, -0.001, 0.002});
  ExpectAgreement("k1 k2 p1 p2 (4)", Compare(c4, kPairs, 1.5, 26), kPairs);
}

// Every raw pixel of a 16 px grid over the image, plus a margin outside it, where OpenCV's
// iteration may stop early (negative radial factor) or not converge in 50 iterations: the
// same iteration gives the same pixels there too. (OpenCV 4.6's loop; releases after
// OpenCV PR 27993 damp the iteration and can differ at exactly those pixels.)
TEST(StereoOpenCv, UndistortionMatchesOpenCvOnAGridIncludingTheFarCorners) {
  const StereoCalibration c = WithD(PaperCalibration(), {-0.45, 0.25, 0.004, -0.003, -0.1, 0.0, 0.0, 0.0},
                                    {0.2, -0.4, 0.002, 0.001, 0.3, 0.1, -0.3, 0.2, 0.001, -0.002, 0.003, 0.0, 0.02, 0.01});
  auto tri = MakeStereoTriangulator(c, TriangulationOptions{});
  ASSERT_TRUE(tri.ok()) << tri.error().message;
  double max_diff = 0;
  int n = 0, unconverged = 0;
  for (double v = -64; v <= 1024 + 64; v += 16)
    for (double u = -64; u <= 1280 + 64; u += 16)
      for (int cam = 0; cam < 2; ++cam) {
        const LensModel& lens = cam == 0 ? tri->left_lens() : tri->right_lens();
        const cv::Mat& K = cam == 0 ? c.K1 : c.K2;
        const cv::Mat& D = cam == 0 ? c.D1 : c.D2;
        const cv::Vec2d ideal = Cv(lens.Undistort({u, v}));
        max_diff = std::max(max_diff, cv::norm(ideal - OpenCvUndistort(K, D, {u, v})));
        // Where OpenCV's iteration did not reach its 1e-10 px (reprojected with cv::projectPoints).
        const cv::Vec3d ray = cv::Matx33d(K).inv() * cv::Vec3d(ideal[0], ideal[1], 1.0);
        std::vector<cv::Point2d> back;
        cv::projectPoints(std::vector<cv::Point3d>{{ray[0], ray[1], ray[2]}}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K,
                          D, back);
        unconverged += std::hypot(back[0].x - u, back[0].y - v) > 1e-6;
        ++n;
      }
  std::printf("undistortion grid: %d pixels (%d where OpenCV's iteration stops > 1e-6 px from the detection), "
              "max |diff| to cv::undistortPoints %.2e px\n",
              n, unconverged, max_diff);
  EXPECT_GT(unconverged, 0);  // the grid reaches where the iteration fails (50 steps, or icdist < 0)
  EXPECT_LT(max_diff, 1e-8);
}

// An empty D is no distortion (cv::undistortPoints' convention); D of any other size is
// refused at Create, naming the field.
TEST(StereoOpenCv, DistortionVectorsOfUnsupportedSizeAreRefusedAtCreate) {
  StereoCalibration c = PaperCalibration();
  c.D1 = cv::Mat();
  auto none = MakeStereoTriangulator(c, TriangulationOptions{});
  ASSERT_TRUE(none.ok()) << none.error().message;
  EXPECT_FALSE(none->left_lens().distorted);
  const Eigen::Vector2d raw(100.5, 900.25);
  EXPECT_LT((none->left_lens().Undistort(raw) - raw).norm(), 1e-12);
  for (int size : {4, 5, 8, 12, 14}) {
    auto t = MakeStereoTriangulator(WithD(c, std::vector<double>(size, 0.01), std::vector<double>(5, 0.0)),
                                        TriangulationOptions{});
    EXPECT_TRUE(t.ok()) << size;
  }
  for (int size : {1, 3, 6, 7, 9, 13, 15}) {
    auto t = MakeStereoTriangulator(WithD(c, std::vector<double>(5, 0.0), std::vector<double>(size, 0.01)),
                                        TriangulationOptions{});
    ASSERT_FALSE(t.ok()) << size;
    EXPECT_NE(t.error().message.find("D2"), std::string::npos) << t.error().message;
    EXPECT_NE(t.error().message.find("4, 5, 8, 12 or 14"), std::string::npos) << t.error().message;
  }
  c.D1 = cv::Mat(cv::Vec<double, 5>(-0.1, std::nan(""), 0, 0, 0)).reshape(1, 1);
  auto nan = MakeStereoTriangulator(c, TriangulationOptions{});
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().message.find("D1"), std::string::npos) << nan.error().message;
}

// Per frame: no heap allocation on any path (missing, epipolar rejection, triangulated).
TEST(StereoOpenCv, TriangulateAllocatesNothing) {
  const StereoCalibration c = PaperCalibration();
  auto tri = MakeStereoTriangulator(c, TriangulationOptions{});
  ASSERT_TRUE(tri.ok());
  const std::vector<Pair> pairs = RandomPairs(c, 500, 0.5, 31);
  std::vector<StereoPoint> out(pairs.size() + 2);
  const long long before = test::Allocations();
  for (size_t i = 0; i < pairs.size(); ++i)
    out[i] = tri->Triangulate(pairs[i].l[0], pairs[i].l[1], pairs[i].r[0], pairs[i].r[1]);
  out[pairs.size()] = tri->Triangulate(std::nan(""), 1, 2, 3);
  out[pairs.size() + 1] = tri->Triangulate(10, 10, 1200, 1000);  // far off the epipolar line
  const long long allocations = test::Allocations() - before;
  EXPECT_EQ(allocations, 0);
  int ok = 0;
  for (const StereoPoint& s : out) ok += s.ok();
  EXPECT_GT(ok, 400);  // the loop did real work
  EXPECT_EQ(out[pairs.size()].status, StereoStatus::kMissing);
  EXPECT_EQ(out[pairs.size() + 1].status, StereoStatus::kEpipolar);
}

}  // namespace
}  // namespace spinstrike

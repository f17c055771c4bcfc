// One camera's ray-cast renderer: ray table, static scene, ball and chessboard frames.
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "spinstrike/render.hpp"

namespace spinstrike {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Board colours (grey levels).
constexpr float kBoardWhite = 215.f, kBoardBlack = 35.f;

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Hash of a lattice point in [0, 1).
double LatticeHash(long long i, long long j, std::uint64_t salt) {
  const std::uint64_t h = SplitMix64(static_cast<std::uint64_t>(i) * 0x8CB92BA72F3D8DD7ULL ^
                                     static_cast<std::uint64_t>(j) * 0xD6E8FEB86659FD93ULL ^ salt);
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Smooth value noise in [0, 1) with lattice spacing `cell` (same units as x, y).
double ValueNoise(double x, double y, double cell, std::uint64_t salt) {
  const double fx = x / cell, fy = y / cell;
  const long long i = static_cast<long long>(std::floor(fx)), j = static_cast<long long>(std::floor(fy));
  double a = fx - static_cast<double>(i), b = fy - static_cast<double>(j);
  a = a * a * (3 - 2 * a);
  b = b * b * (3 - 2 * b);
  const double v00 = LatticeHash(i, j, salt), v10 = LatticeHash(i + 1, j, salt);
  const double v01 = LatticeHash(i, j + 1, salt), v11 = LatticeHash(i + 1, j + 1, salt);
  return (v00 * (1 - a) + v10 * a) * (1 - b) + (v01 * (1 - a) + v11 * a) * b;
}

// Two octaves of value noise, centred on 0 (about -0.5 .. 0.5).
double Texture(double x, double y, double cell, std::uint64_t salt) {
  return 0.65 * (ValueNoise(x, y, cell, salt) - 0.5) + 0.35 * (ValueNoise(x, y, cell / 4.1, salt + 7) - 0.5);
}

cv::Vec3f Grey(double g) { return cv::Vec3f(static_cast<float>(g), static_cast<float>(g), static_cast<float>(g)); }
cv::Vec3f Bgr(double b, double g, double r) {
  return cv::Vec3f(static_cast<float>(b), static_cast<float>(g), static_cast<float>(r));
}

// An axis-aligned box of the scene (world cm).
struct Box {
  Eigen::Vector3d lo, hi;
  int id;
};

// Slab test; entry distance along the ray and the axis of the entry face.
bool HitBox(const Box& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_hit, int* axis) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  int entry_axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < box.lo[k] || o[k] > box.hi[k]) return false;
      continue;
    }
    double ta = (box.lo[k] - o[k]) / d[k], tb = (box.hi[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      entry_axis = k;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (entry_axis < 0) return false;  // origin inside the box
  *t_hit = t0;
  *axis = entry_axis;
  return true;
}

// The static scene in world cm: table (with lines), legs, net posts, launcher, room.
class Scene {
 public:
  explicit Scene(const TableGeometry& g)
      : half_w_(MToCm(g.width_m) / 2), length_(MToCm(g.length_m)), net_y_(MToCm(g.net_y_m)),
        net_h_(MToCm(g.net_height_m)), post_x_(half_w_ + MToCm(g.net_post_overhang_m)), floor_(MToCm(g.floor_z_m)) {
    boxes_.push_back({{-half_w_, 0, -3}, {half_w_, length_, 0}, kTable});
    for (double sx : {-1.0, 1.0})
      for (double y : {25.0, length_ - 25.0})
        boxes_.push_back({{sx * (half_w_ - 18) - 3, y - 3, floor_}, {sx * (half_w_ - 18) + 3, y + 3, -3}, kLeg});
    for (double sx : {-1.0, 1.0})
      boxes_.push_back({{sx * post_x_ - 1.2, net_y_ - 1.2, -3}, {sx * post_x_ + 1.2, net_y_ + 1.2, net_h_ + 0.5}, kPost});
    boxes_.push_back({{-15, 310, 20}, {15, 345, 60}, kLauncher});
    boxes_.push_back({{-3, 322, floor_}, {3, 330, 20}, kLauncher});
  }

  // Opaque surface along the ray: distance (in units of |d|) and colour.
  void Opaque(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_out, cv::Vec3f* colour) const {
    double best = std::numeric_limits<double>::infinity();
    int best_id = -1, best_axis = 0;
    for (const Box& b : boxes_) {
      double t;
      int axis;
      if (HitBox(b, o, d, &t, &axis) && t < best) {
        best = t;
        best_id = b.id;
        best_axis = axis;
      }
    }
    if (best_id >= 0) {
      const Eigen::Vector3d p = o + best * d;
      *t_out = best;
      *colour = BoxColour(best_id, best_axis, p);
      return;
    }
    // The room: exit point of its box.
    const Eigen::Vector3d lo(-500, -450, floor_), hi(500, 750, 300);
    double t_exit = std::numeric_limits<double>::infinity();
    int axis = 2;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-15) continue;
      const double t = ((d[k] > 0 ? hi[k] : lo[k]) - o[k]) / d[k];
      if (t < t_exit) {
        t_exit = t;
        axis = k;
      }
    }
    const Eigen::Vector3d p = o + t_exit * d;
    *t_out = t_exit;
    *colour = RoomColour(axis, p);
  }

  // The net (plane y = net_y between the posts): distance, opacity and colour, or false.
  bool Net(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_out, float* alpha, cv::Vec3f* colour) const {
    if (std::abs(d.y()) < 1e-15) return false;
    const double t = (net_y_ - o.y()) / d.y();
    if (t <= 0) return false;
    const Eigen::Vector3d p = o + t * d;
    if (std::abs(p.x()) > post_x_ || p.z() < 0 || p.z() > net_h_) return false;
    *t_out = t;
    if (p.z() > net_h_ - 1.5) {  // the white top tape
      *alpha = 1.f;
      *colour = Grey(228);
    } else {
      *alpha = 0.42f;  // the mesh, averaged over its threads
      *colour = Bgr(45, 38, 32);
    }
    return true;
  }

 private:
  enum { kTable, kLeg, kPost, kLauncher };

  cv::Vec3f BoxColour(int id, int axis, const Eigen::Vector3d& p) const {
    switch (id) {
      case kTable: {
        if (axis != 2) return Bgr(55, 48, 16);  // the table's edge
        const double line = 2.0;
        const bool white = std::abs(p.x()) > half_w_ - line || p.y() < line || p.y() > length_ - line ||
                           std::abs(p.x()) < 0.15;
        const double n = 10.0 * Texture(p.x(), p.y(), 6.0, 11);
        if (white) return Grey(232 + 0.4 * n);
        return Bgr(92 + n, 78 + n, 24 + 0.5 * n);  // dark blue-green
      }
      case kLeg:
        return Grey(38 + (axis == 0 ? 6 : 0));
      case kPost:
        return Grey(28);
      default: {
        const double n = 8.0 * Texture(p.x() + p.z(), p.y() + p.z(), 5.0, 23);
        return Bgr(70 + n, 64 + n, 58 + n);
      }
    }
  }

  cv::Vec3f RoomColour(int axis, const Eigen::Vector3d& p) const {
    if (axis == 2 && p.z() <= floor_ + 1e-6) {  // floor: 60 cm tiles
      const long long i = static_cast<long long>(std::floor(p.x() / 60.0)),
                      j = static_cast<long long>(std::floor(p.y() / 60.0));
      const double base = ((i + j) & 1) ? 112 : 92;
      const double n = 14.0 * Texture(p.x(), p.y(), 9.0, 31);
      const double gap = (std::abs(p.x() - 60.0 * std::round(p.x() / 60.0)) < 0.6 ||
                          std::abs(p.y() - 60.0 * std::round(p.y() / 60.0)) < 0.6)
                             ? -35
                             : 0;
      return Bgr(base + n + gap + 6, base + n + gap + 2, base + n + gap - 4);
    }
    if (axis == 2) return Grey(205 + 6.0 * Texture(p.x(), p.y(), 40.0, 37));  // ceiling
    const double along = axis == 0 ? p.y() : p.x();
    if (p.z() < floor_ + 12) return Bgr(62, 64, 70);  // skirting board
    const double n = 18.0 * Texture(along, p.z(), 25.0, 41 + axis);
    const bool poster = axis == 1 && p.y() > 0 && std::abs(p.x() - 120) < 45 && std::abs(p.z() - 140) < 35;
    if (poster) return Bgr(150 + n, 60 + n, 40 + n);
    return Bgr(150 + n, 162 + n, 170 + n);
  }

  double half_w_, length_, net_y_, net_h_, post_x_, floor_;
  std::vector<Box> boxes_;
};

}  // namespace

Violations RenderOptions::Validate() const {
  Violations problems;
  if (!(noise_sd >= 0 && noise_sd <= 50)) problems.push_back("--render-noise: expected 0..50 grey levels");
  if (ball_supersample < 1 || ball_supersample > 16) problems.push_back("--render-supersample: expected 1..16");
  if (motion_samples < 1 || motion_samples > 64) problems.push_back("--render-motion-samples: expected 1..64");
  if (background_supersample < 1 || background_supersample > 8)
    problems.push_back("background_supersample: expected 1..8");
  if (!(exposure_ms >= 0 && exposure_ms <= frame_period_ms))
    problems.push_back("cameras.exposure_ms: expected 0 .. the frame period (" + std::to_string(frame_period_ms) +
                       " ms)");
  if (!(ambient >= 0 && ambient <= 1)) problems.push_back("ambient: expected 0..1");
  if (!light_dir_world.allFinite() || light_dir_world.norm() < 1e-9) problems.push_back("light_dir_world: expected a direction");
  return problems;
}

Result<CameraRenderer> CameraRenderer::Create(const PinholeCamera& camera, const TableGeometry& geometry,
                                              const RenderOptions& options) {
  if (Violations v = options.Validate(); !v.empty()) return ViolationError("render settings", v);
  if (camera.width <= 1 || camera.height <= 1) return Error{"render: camera image size must be at least 2x2"};
  CameraRenderer r;
  r.camera_ = camera;
  r.options_ = options;
  r.world_from_cam_ = camera.R_cam_from_world.transpose();
  r.centre_world_cm_ = -r.world_from_cam_ * camera.t_cam_from_world_cm;

  // Ray table: Newton on our own projection, so that ProjectCamera(ray) returns the pixel
  // to 1e-7 px. Each pixel starts from its left neighbour's ray and reuses its Jacobian
  // (the map is smooth), refreshing it when convergence slows.
  const int w = camera.width, h = camera.height;
  r.rays_.create(h, w, CV_64FC2);
  const double eps = 1e-7;
  auto jacobian = [&camera, eps](const Eigen::Vector2d& x) {
    const Eigen::Vector2d f0 = camera.ProjectCamera({x.x(), x.y(), 1.0});
    Eigen::Matrix2d J;
    J.col(0) = (camera.ProjectCamera({x.x() + eps, x.y(), 1.0}) - f0) / eps;
    J.col(1) = (camera.ProjectCamera({x.x(), x.y() + eps, 1.0}) - f0) / eps;
    return J;
  };
  const double fx = camera.K(0, 0), fy = camera.K(1, 1), cx = camera.K(0, 2), cy = camera.K(1, 2);
  for (int v = 0; v < h; ++v) {
    bool have_prev = false;
    Eigen::Vector2d x;
    Eigen::Matrix2d J_inv;
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2d target(u, v);
      if (have_prev) {
        x.x() += 1.0 / fx;
      } else {
        x = {(u - cx) / fx, (v - cy) / fy};
        J_inv = jacobian(x).inverse();
      }
      bool ok = false;
      for (int it = 0; it < 30 && x.allFinite() && J_inv.allFinite(); ++it) {
        const Eigen::Vector2d f = camera.ProjectCamera({x.x(), x.y(), 1.0}) - target;
        if (f.norm() < 1e-7) {
          ok = true;
          break;
        }
        if (it == 3 || it == 10) J_inv = jacobian(x).inverse();
        x -= J_inv * f;
      }
      if (!ok || std::hypot(x.x(), x.y()) > 3.0) {
        have_prev = false;
        r.rays_.at<cv::Vec2d>(v, u) = cv::Vec2d(std::nan(""), std::nan(""));
        continue;
      }
      have_prev = true;
      r.rays_.at<cv::Vec2d>(v, u) = cv::Vec2d(x.x(), x.y());
    }
  }
  r.BuildScene(geometry);
  return r;
}

Eigen::Vector2d CameraRenderer::RayAt(double u, double v) const {
  const int w = rays_.cols, h = rays_.rows;
  const int u0 = std::clamp(static_cast<int>(std::floor(u)), 0, w - 2);
  const int v0 = std::clamp(static_cast<int>(std::floor(v)), 0, h - 2);
  const double a = u - u0, b = v - v0;  // outside [0, 1] at the border: linear extrapolation
  const cv::Vec2d& p00 = rays_.at<cv::Vec2d>(v0, u0);
  const cv::Vec2d& p10 = rays_.at<cv::Vec2d>(v0, u0 + 1);
  const cv::Vec2d& p01 = rays_.at<cv::Vec2d>(v0 + 1, u0);
  const cv::Vec2d& p11 = rays_.at<cv::Vec2d>(v0 + 1, u0 + 1);
  const cv::Vec2d p = (p00 * (1 - a) + p10 * a) * (1 - b) + (p01 * (1 - a) + p11 * a) * b;
  return {p[0], p[1]};
}

void CameraRenderer::BuildScene(const TableGeometry& geometry) {
  const Scene scene(geometry);
  const int w = camera_.width, h = camera_.height, n = options_.background_supersample;
  background_.create(h, w, CV_32FC3);
  depth_.create(h, w, CV_32F);
  net_alpha_.create(h, w, CV_32F);
  net_depth_.create(h, w, CV_32F);
  net_colour_ = Bgr(45, 38, 32);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      cv::Vec3f sum(0, 0, 0);
      float alpha_sum = 0.f;
      float centre_depth = kInf, centre_net = kInf;
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          const double du = (sx + 0.5) / n - 0.5, dv = (sy + 0.5) / n - 0.5;
          const Eigen::Vector2d x = RayAt(u + du, v + dv);
          if (!x.allFinite()) continue;  // outside the valid model: black
          const Eigen::Vector3d d = world_from_cam_ * Eigen::Vector3d(x.x(), x.y(), 1.0);  // |d.z_cam| = 1
          double t_opaque;
          cv::Vec3f colour;
          scene.Opaque(centre_world_cm_, d, &t_opaque, &colour);
          double t_net;
          float alpha;
          cv::Vec3f net_colour;
          if (scene.Net(centre_world_cm_, d, &t_net, &alpha, &net_colour) && t_net < t_opaque) {
            colour = alpha * net_colour + (1.f - alpha) * colour;
            alpha_sum += alpha;
            if (centre_net == kInf) centre_net = static_cast<float>(t_net);
          }
          if (centre_depth == kInf) centre_depth = static_cast<float>(t_opaque);
          sum += colour;
        }
      }
      background_.at<cv::Vec3f>(v, u) = sum * (1.f / static_cast<float>(n * n));
      depth_.at<float>(v, u) = centre_depth;
      net_alpha_.at<float>(v, u) = alpha_sum / static_cast<float>(n * n);
      net_depth_.at<float>(v, u) = centre_net;
    }
  }
}

namespace {
// 65536 standard-normal quantiles at (i + 0.5) / 65536 (tails cut at 4.3 sigma): a noise
// sample is a table entry picked by 16 random bits, ~20x faster than cv::RNG's normals.
const std::vector<float>& NormalQuantiles() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    for (size_t i = 0; i < t.size(); ++i) {
      const double p = (static_cast<double>(i) + 0.5) / static_cast<double>(t.size());
      double lo = -10, hi = 10;  // solve 0.5 erfc(-z / sqrt 2) = p
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      t[i] = static_cast<float>(0.5 * (lo + hi));
    }
    return t;
  }();
  return table;
}
}  // namespace

cv::Mat CameraRenderer::AddNoise(const cv::Mat& image_f, double sd, std::uint64_t seed) const {
  cv::Mat out(image_f.size(), CV_8UC3);
  const std::vector<float>& q = NormalQuantiles();
  const float s = static_cast<float>(sd);
  const int n = image_f.cols * 3;
  for (int v = 0; v < image_f.rows; ++v) {
    const float* in = image_f.ptr<float>(v);
    uchar* o = out.ptr<uchar>(v);
    std::uint64_t state = SplitMix64(seed ^ (static_cast<std::uint64_t>(v) * 0xD1B54A32D192ED03ULL)) | 1ULL;
    for (int i = 0; i < n; i += 4) {
      state ^= state >> 12;  // xorshift64*
      state ^= state << 25;
      state ^= state >> 27;
      const std::uint64_t bits = state * 0x2545F4914F6CDD1DULL;
      for (int k = 0; k < 4 && i + k < n; ++k) {
        const float noise = sd > 0 ? s * q[(bits >> (16 * k)) & 0xFFFF] : 0.f;
        o[i + k] = cv::saturate_cast<uchar>(in[i + k] + noise);
      }
    }
  }
  return out;
}

cv::Mat CameraRenderer::RenderBallNoiseFree(const std::vector<Eigen::Vector3d>& ball_cm, int samples,
                                            double radius_cm) const {
  cv::Mat out = background_.clone();
  struct Sample {
    Eigen::Vector3d c;
    double c2_minus_r2;
    cv::Rect box;
  };
  std::vector<Sample> present;
  const cv::Rect image(0, 0, camera_.width, camera_.height);
  cv::Rect all;
  for (const Eigen::Vector3d& p : ball_cm) {
    const Eigen::Vector3d c = camera_.ToCamera(p);
    if (!(c.z() > radius_cm + 1.0) || std::hypot(c.x(), c.y()) > 1.5 * c.z()) continue;
    const Eigen::Vector2d uv = camera_.ProjectCamera(c);
    const double r = camera_.ApparentRadiusPx(p, radius_cm);
    if (!uv.allFinite() || !std::isfinite(r)) continue;
    const double m = 1.25 * r + 2.0;
    const int u0 = static_cast<int>(std::floor(uv.x() - m)), v0 = static_cast<int>(std::floor(uv.y() - m));
    const int u1 = static_cast<int>(std::ceil(uv.x() + m)), v1 = static_cast<int>(std::ceil(uv.y() + m));
    if (u1 < 0 || v1 < 0 || u0 >= camera_.width || v0 >= camera_.height) continue;
    const cv::Rect box = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1) & image;
    if (box.empty()) continue;
    present.push_back({c, c.squaredNorm() - radius_cm * radius_cm, box});
    all = all.empty() ? box : (all | box);
  }
  if (present.empty()) return out;
  const int n = options_.ball_supersample;
  const Eigen::Vector3d light = (camera_.R_cam_from_world * options_.light_dir_world).normalized();
  const float ambient = static_cast<float>(options_.ambient);
  const cv::Vec3f ball(options_.ball_bgr);
  const float norm = 1.f / static_cast<float>(n * n * samples);
  const int absent = samples - static_cast<int>(present.size());
  for (int v = all.y; v < all.y + all.height; ++v) {
    for (int u = all.x; u < all.x + all.width; ++u) {
      const cv::Vec3f bg = background_.at<cv::Vec3f>(v, u);
      const float depth = depth_.at<float>(v, u);
      const float net_alpha = net_alpha_.at<float>(v, u);
      const float net_depth = net_depth_.at<float>(v, u);
      cv::Vec3f sum = bg * static_cast<float>(n * n * std::max(0, absent));
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          const Eigen::Vector2d x = RayAt(u + (sx + 0.5) / n - 0.5, v + (sy + 0.5) / n - 0.5);
          const Eigen::Vector3d d(x.x(), x.y(), 1.0);
          const double dd = d.squaredNorm();
          for (const Sample& s : present) {
            if (!x.allFinite() || !s.box.contains(cv::Point(u, v))) {
              sum += bg;
              continue;
            }
            const double b = d.dot(s.c);
            const double disc = b * b - dd * s.c2_minus_r2;
            if (disc <= 0) {
              sum += bg;
              continue;
            }
            const double t = (b - std::sqrt(disc)) / dd;  // camera z of the hit (d.z = 1)
            if (t >= depth) {
              sum += bg;
              continue;
            }
            const Eigen::Vector3d normal = (t * d - s.c).normalized();
            const float shade = ambient + (1.f - ambient) * static_cast<float>(std::max(0.0, normal.dot(light)));
            cv::Vec3f c = ball * shade;
            if (net_depth < t) c = net_alpha * net_colour_ + (1.f - net_alpha) * c;
            sum += c;
          }
        }
      }
      out.at<cv::Vec3f>(v, u) = sum * norm;
    }
  }
  return out;
}

cv::Mat CameraRenderer::RenderBall(const std::vector<Eigen::Vector3d>& ball_cm, int samples, double radius_cm,
                                   std::uint64_t noise_seed) const {
  return AddNoise(RenderBallNoiseFree(ball_cm, samples, radius_cm), options_.noise_sd, noise_seed);
}

cv::Mat CameraRenderer::RenderBoard(const ChessboardSpec& board, const Eigen::Isometry3d& cam_from_board,
                                    const ChessboardOptions& options, std::uint64_t noise_seed) const {
  cv::Mat out = background_.clone();
  const double sq = board.square_cm, border = board.border();
  const double x_lo = -sq - border, x_hi = board.cols * sq + border;
  const double y_lo = -sq - border, y_hi = board.rows * sq + border;
  // Bounding box of the outline (edges sampled: distortion bends them).
  double u_min = 1e300, v_min = 1e300, u_max = -1e300, v_max = -1e300;
  const int steps = 32;
  for (int e = 0; e < 4; ++e) {
    for (int k = 0; k <= steps; ++k) {
      const double f = static_cast<double>(k) / steps;
      Eigen::Vector3d pb;
      if (e == 0) pb = {x_lo + f * (x_hi - x_lo), y_lo, 0};
      if (e == 1) pb = {x_lo + f * (x_hi - x_lo), y_hi, 0};
      if (e == 2) pb = {x_lo, y_lo + f * (y_hi - y_lo), 0};
      if (e == 3) pb = {x_hi, y_lo + f * (y_hi - y_lo), 0};
      const Eigen::Vector3d pc = cam_from_board * pb;
      if (pc.z() <= 1.0) continue;
      const Eigen::Vector2d uv = camera_.ProjectCamera(pc);
      u_min = std::min(u_min, uv.x());
      u_max = std::max(u_max, uv.x());
      v_min = std::min(v_min, uv.y());
      v_max = std::max(v_max, uv.y());
    }
  }
  const cv::Rect image(0, 0, camera_.width, camera_.height);
  cv::Rect box;
  if (u_min < u_max) {
    const int u0 = static_cast<int>(std::floor(std::max(-1.0, u_min - 2))),
              v0 = static_cast<int>(std::floor(std::max(-1.0, v_min - 2)));
    const int u1 = static_cast<int>(std::ceil(std::min<double>(camera_.width, u_max + 2))),
              v1 = static_cast<int>(std::ceil(std::min<double>(camera_.height, v_max + 2)));
    box = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1) & image;
  }
  const Eigen::Matrix3d R = cam_from_board.linear();
  const Eigen::Vector3d t = cam_from_board.translation();
  const Eigen::Vector3d normal = R.col(2);
  const double nt = normal.dot(t);
  const int n = options.supersample;
  const float norm = 1.f / static_cast<float>(n * n);
  for (int v = box.y; v < box.y + box.height; ++v) {
    for (int u = box.x; u < box.x + box.width; ++u) {
      const cv::Vec3f bg = background_.at<cv::Vec3f>(v, u);
      const float depth = depth_.at<float>(v, u);
      cv::Vec3f sum(0, 0, 0);
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          const Eigen::Vector2d x = RayAt(u + (sx + 0.5) / n - 0.5, v + (sy + 0.5) / n - 0.5);
          const Eigen::Vector3d d(x.x(), x.y(), 1.0);
          const double denom = normal.dot(d);
          if (!x.allFinite() || std::abs(denom) < 1e-12) {
            sum += bg;
            continue;
          }
          const double s = nt / denom;  // camera z of the hit
          if (s <= 0 || s >= depth) {
            sum += bg;
            continue;
          }
          const Eigen::Vector3d pb = R.transpose() * (s * d - t);
          if (pb.x() < x_lo || pb.x() > x_hi || pb.y() < y_lo || pb.y() > y_hi) {
            sum += bg;
            continue;
          }
          float g = kBoardWhite;
          if (pb.x() >= -sq && pb.x() < board.cols * sq && pb.y() >= -sq && pb.y() < board.rows * sq) {
            const long long i = static_cast<long long>(std::floor(pb.x() / sq));
            const long long j = static_cast<long long>(std::floor(pb.y() / sq));
            if (((i + j) & 1) == 0) g = kBoardBlack;
          }
          sum += cv::Vec3f(g, g, g);
        }
      }
      out.at<cv::Vec3f>(v, u) = sum * norm;
    }
  }
  if (options.blur_sd_px > 0) cv::GaussianBlur(out, out, cv::Size(0, 0), options.blur_sd_px);
  return AddNoise(out, options.noise_sd, noise_seed);
}

std::vector<Eigen::Vector3d> ExposureSamples(const SimulatedThrow* ball, double t_start_ms, double exposure_ms,
                                             int samples) {
  std::vector<Eigen::Vector3d> out;
  if (ball == nullptr) return out;
  const double t0 = SToMs(ball->path.t_begin_s()), t1 = SToMs(ball->path.t_end_s());
  for (int k = 0; k < samples; ++k) {
    const double t = t_start_ms + (k + 0.5) / samples * exposure_ms;
    if (t < t0 || t > t1) continue;
    out.push_back(MToCm(1.0) * ball->path.StateAt(MsToS(t)).p_m);
  }
  return out;
}

}  // namespace spinstrike

// Links the installed spinstrike runtime (spinstrike::runtime, <spinstrike/runtime.hpp>):
// parameters built in code (the paper's Eq. 9-12, uniform fuzzy sets, the default robot),
// one simulated topspin serve through the controller at 60 fps; exits 0 when a strike
// command was planned and committed with joint targets, the parameter folder given as
// argv[1] loads with the installed spinstrike::params and makes a controller that plans the
// same serve, and the installed detector
// (spinstrike::vision) finds an orange disc drawn into a 1280x1024 frame where it is, and the
// runtime's triangulation (spinstrike::triangulation, with spinstrike::runtime) recovers a
// point from its two pixels.
#include <spinstrike/params.hpp>
#include <spinstrike/runtime.hpp>
#include <spinstrike/vision.hpp>

#include <cmath>

#include <algorithm>
#include <cstdio>

using namespace spinstrike;

namespace {

FuzzyVariable Uniform(double lo, double hi, bool descending) {
  FuzzyVariable v;
  v.min = lo;
  v.max = hi;
  const double h = (hi - lo) / (kFuzzySets - 1);
  for (int i = 0; i < kFuzzySets; ++i) {
    const double c = descending ? hi - i * h : lo + i * h;
    MembershipSet& s = v.sets[static_cast<size_t>(i)];
    s = {std::max(lo, c - h), c, c, std::min(hi, c + h)};
  }
  return v;
}

LinearModel Paper(std::vector<double> coef) {
  LinearModel m;
  m.features = PaperFeatures();
  m.coef = std::move(coef);
  return m;
}

// An orange disc (BGR 20, 120, 250) of radius r_px at (u, v) on a grey 1280x1024 frame;
// the detector must find it to a fraction of a pixel.
bool DetectorFindsADisc(double u, double v, double r_px) {
  cv::Mat frame(1024, 1280, CV_8UC3, cv::Scalar(90, 90, 90));
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x)
      if (std::hypot(x - u, y - v) <= r_px) frame.at<cv::Vec3b>(y, x) = cv::Vec3b(20, 120, 250);
  BallDetector detector;
  const Detection d = detector.DetectFullFrame(frame);
  std::printf("detector: %s at (%.2f, %.2f) px, radius %.2f px (drawn at (%.2f, %.2f), %.1f)\n", ToString(d.status),
              d.u_px, d.v_px, d.radius_px, u, v, r_px);
  return d.found && std::hypot(d.u_px - u, d.v_px - v) < 0.5 && std::abs(d.radius_px - r_px) < 1.0;
}

// One topspin serve at 60 fps through a controller made from `p`: planned and committed.
bool StrikesOneServe(const RuntimeParams& p, const char* what) {
  auto created = Controller::Create(p);
  if (!created) {
    std::fprintf(stderr, "%s: %s\n", what, created.error().message.c_str());
    return false;
  }
  Controller& controller = **created;
  BallState s;
  s.p_m = {0.1, 2.6, 0.3};
  s.v_mps = {-0.1, -6.0, 1.0};
  s.w_radps = {150, 0, 0};
  bool planned = false;
  for (int i = 0; i < 40; ++i) {
    const double t = i * 1000.0 / 60.0;
    Eigen::Vector3d x;
    PositionsAt(p.regressors.physics, s, 0.0, &t, 1, &x, BounceMode::kTable, 1.0);
    controller.Update({t, true, x.x(), x.y(), x.z()});
    if (controller.events() & kEventPlanned) planned = true;
    if (controller.state() == ThrowState::kCommitted) break;
  }
  const StrikeCommand& c = controller.command();
  std::printf("%s: spin %s, x_hp %.1f cm, z_hp %.1f cm, contact at %.1f ms, tilt %.1f deg, rail %.1f cm, swing start "
              "%.1f ms (%s)\n",
              what, ToString(c.spin), c.refined.x_hp_cm, c.refined.z_hp_cm, c.t_contact_ms, c.tilt_deg,
              c.plan.rail_x_cm, c.plan.swing_start_ms, ToString(controller.state()));
  return planned && c.ok && controller.state() == ThrowState::kCommitted;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer PARAMS_DIR\n");
    return 2;
  }
  RuntimeParams p;
  Regressors& r = p.regressors;
  r.models[0].paper_z_hp = Paper({34.3083, 0.256, -0.016, 0.028, -0.007, -0.379});
  r.models[0].paper_t_h = Paper({134.079, 0.261, 2.148, 0.006, -0.162, -0.334});
  r.models[1].paper_z_hp = Paper({20.423, 0.457, -0.066, 0.058, -0.003, -0.26});
  r.models[1].paper_t_h = Paper({203.368, -1.082, 2.923, 0.06, -0.286, 0.124});
  r.has_class = {true, true, false};
  p.fuzzy.z_hp_cm = Uniform(0, 60, false);
  p.fuzzy.top.spin_per_s = Uniform(0, 4, false);
  p.fuzzy.top.tilt_deg = Uniform(-30, 0, true);
  p.fuzzy.top.rules = PaperRuleTable(SpinClass::kTop);
  p.fuzzy.back.spin_per_s = Uniform(0, 4, true);
  p.fuzzy.back.tilt_deg = Uniform(0, 40, false);
  p.fuzzy.back.rules = PaperRuleTable(SpinClass::kBack);
  const bool in_code = StrikesOneServe(p, "parameters built in code");
  auto folder = LoadParamFolder(argv[1], {ParamFileKind::kRegressors, ParamFileKind::kFuzzy, ParamFileKind::kRobot});
  if (!folder) std::fprintf(stderr, "%s\n", folder.error().message.c_str());
  const bool from_folder = folder && StrikesOneServe(folder->runtime, "parameter folder");
  const bool detected = DetectorFindsADisc(640.3, 512.7, 8.0);
  // The installed triangulation: a world point seen by two ideal cameras 1 m apart.
  StereoGeometry g;
  g.K1 << 1000, 0, 640, 0, 1000, 512, 0, 0, 1;
  g.K2 = g.K1;
  g.right_from_left.translation() = Eigen::Vector3d(-100, 0, 0);
  g.image_width = 1280, g.image_height = 1024;
  auto tri = StereoTriangulator::Create(g, TriangulationOptions{});
  const Eigen::Vector3d w(10, -20, 300);  // left camera = world frame here
  const Eigen::Vector3d wr = g.right_from_left * w;
  const StereoPoint sp = tri ? tri->Triangulate(640 + 1000 * w.x() / w.z(), 512 + 1000 * w.y() / w.z(),
                                                640 + 1000 * wr.x() / wr.z(), 512 + 1000 * wr.y() / wr.z())
                             : StereoPoint{};
  std::printf("triangulated (%.4f, %.4f, %.4f) cm, %s\n", sp.world_cm.x(), sp.world_cm.y(), sp.world_cm.z(),
              ToString(sp.status));
  const bool triangulated = sp.ok() && (sp.world_cm - w).norm() < 1e-6;
  return in_code && from_folder && detected && triangulated ? 0 : 1;
}

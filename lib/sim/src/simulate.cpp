#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "internal.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike {

namespace internal {

Detection Detect(const PinholeCamera& cam, const Eigen::Vector3d* ball_cm, double radius_cm, const NoiseConfig& noise,
                 Rng& rng, bool* is_false) {
  Detection d;
  *is_false = false;
  // Draw every random number in a fixed order so that one noise setting does not shift
  // the others' streams.
  const double n_u = rng.Normal(), n_v = rng.Normal(), n_r = rng.Normal();
  const double drop = rng.Uniform(), fake = rng.Uniform();
  const double fake_u = rng.Uniform(0, cam.width - 1), fake_v = rng.Uniform(0, cam.height - 1);
  const double fake_r = rng.Uniform(3.0, 12.0);
  if (fake < noise.false_detection_prob) {
    *is_false = true;
    d.valid = true;
    d.u = fake_u;
    d.v = fake_v;
    d.r = fake_r;
    return d;
  }
  if (ball_cm == nullptr || !cam.Sees(*ball_cm, radius_cm) || drop < noise.dropout_prob) return d;
  const Eigen::Vector2d uv = cam.Project(*ball_cm);
  d.valid = true;
  d.u = uv.x() + noise.pixel_sd_px * n_u;
  d.v = uv.y() + noise.pixel_sd_px * n_v;
  d.r = std::max(0.5, cam.ApparentRadiusPx(*ball_cm, radius_cm) + noise.radius_sd_px * n_r);
  return d;
}

}  // namespace internal

namespace {

using internal::Detect;
using internal::Detection;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Linear (DLT) triangulation of undistorted detections into world cm, using the rig's
// true calibration. Used only to write the positions log a robot would record.
bool Triangulate(const StereoCalibration& c, const Detection& l, const Detection& r, Eigen::Vector3d* world_cm) {
  std::vector<cv::Point2d> pl{{l.u, l.v}}, pr{{r.u, r.v}}, nl, nr;
  cv::undistortPoints(pl, nl, c.K1, c.D1);
  cv::undistortPoints(pr, nr, c.K2, c.D2);
  cv::Matx34d P1 = cv::Matx34d::eye();
  cv::Matx34d P2;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) P2(i, j) = c.R.at<double>(i, j);
    P2(i, 3) = c.T.at<double>(i);
  }
  cv::Mat X;
  cv::triangulatePoints(P1, P2, nl, nr, X);
  X.convertTo(X, CV_64F);
  const double w = X.at<double>(3);
  if (std::abs(w) < 1e-12) return false;
  const cv::Vec3d pc(X.at<double>(0) / w, X.at<double>(1) / w, X.at<double>(2) / w);
  if (!(pc[2] > 0.0)) return false;
  const cv::Mat pw = c.R_world * cv::Mat(pc) + c.t_world_cm;
  *world_cm = {pw.at<double>(0), pw.at<double>(1), pw.at<double>(2)};
  return world_cm->allFinite();
}

void Extend(double v, double& lo, double& hi) {
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

std::string Fmt(double v, int decimals = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::string SimulationSummary::BriefReport() const {
  std::ostringstream ss;
  ss << "simulated " << kept << " throws kept of " << attempted << " launched";
  if (!rejected.empty()) {
    ss << " (rejected:";
    for (const auto& [reason, n] : rejected) ss << " " << reason << " " << n;
    ss << ")";
  }
  ss << ", " << frames << " frames";
  return ss.str();
}

std::string SimulationSummary::FullReport() const {
  std::ostringstream ss;
  ss << BriefReport() << "\n";
  ss << "| spin | throws | z_hit cm | x_hit cm | launch-to-plane ms | speed at plane cm/s |\n";
  ss << "|---|---|---|---|---|---|\n";
  for (const auto& [spin, s] : per_spin) {
    ss << "| " << spin << " | " << s.throws << " | " << Fmt(s.z_hit_min_cm) << " .. " << Fmt(s.z_hit_max_cm) << " | "
       << Fmt(s.x_hit_min_cm) << " .. " << Fmt(s.x_hit_max_cm) << " | " << Fmt(s.flight_min_ms) << " .. "
       << Fmt(s.flight_max_ms) << " | " << Fmt(s.speed_hit_min_cm_s, 0) << " .. " << Fmt(s.speed_hit_max_cm_s, 0)
       << " |\n";
  }
  ss << "detections: left " << left_detections << ", right " << right_detections << ", false " << false_detections
     << "\n";
  if (!free_running.empty()) {
    ss << "free-running cameras (frames, with a ball in flight, detections, false):";
    for (size_t i = 0; i < free_running.size(); ++i) {
      const FreeRunningCameraSummary& c = free_running[i];
      ss << (i ? ";" : "") << " " << c.name << " " << c.frames << ", " << c.ball_frames << ", " << c.detections << ", "
         << c.false_detections;
    }
    ss << "\n";
  }
  return ss.str();
}

Result<SimulationSummary> RunSimulation(const Scenario& scenario_in, const SimulationOptions& options) {
  Scenario scenario = scenario_in;
  if (options.throws >= 0) scenario.throws = options.throws;
  if (options.seed >= 0) scenario.seed = static_cast<std::uint64_t>(options.seed);
  if (Status v = ValidateScenario(scenario); !v) return v.error();
  if (Status d = EnsureDirectory(options.out_dir); !d) return d.error();

  const StereoRig rig = MakeRig(scenario.rig);
  StereoCalibration calib = rig.ToCalibration();
  calib.provenance.command = options.command_line;
  calib.provenance.project_version = "";
  if (!scenario.path.empty()) calib.provenance.inputs.emplace_back(scenario.path, HashFile(scenario.path));

  const std::string out = options.out_dir;
  // Logs the controller replays: 17 digits, so a replay sees the closed loop's numbers exactly.
  auto det_csv = CsvWriter::Open(JoinPath(out, "detections.csv"), {"frame", "t_ms", "lu", "lv", "lr", "ru", "rv", "rr"}, 17);
  if (!det_csv) return det_csv.error();
  auto pos_csv = CsvWriter::Open(JoinPath(out, "positions.csv"), {"frame", "t_ms", "x_cm", "y_cm", "z_cm"}, 17);
  if (!pos_csv) return pos_csv.error();
  auto frames_csv = CsvWriter::Open(JoinPath(out, "truth_frames.csv"), TruthFrameColumns());
  if (!frames_csv) return frames_csv.error();
  auto truth_csv = CsvWriter::Open(JoinPath(out, "truth.csv"), TruthColumns());
  if (!truth_csv) return truth_csv.error();

  internal::FreeRunningLog free_log(scenario, scenario.seed);
  Rng launch_rng(scenario.seed);
  Rng noise_rng(scenario.seed ^ 0x9E3779B97F4A7C15ULL);
  const double period_ms = 1000.0 / scenario.rig.fps;
  const double radius_cm = MToCm(scenario.ball.radius_m);
  SimulationSummary summary;
  long long frame = 0;  // next frame to write
  double t_cursor_ms = 0.0;

  std::vector<WorldPoint> observed;  // positions of the throw in flight, for on_throw
  auto frame_time = [period_ms](long long k) { return static_cast<double>(k) * period_ms; };

  // Writes frames [frame, until) with the given throw in flight (or none).
  auto write_frames = [&](long long until, const SimulatedThrow* ball) -> Status {
    for (; frame < until; ++frame) {
      const double tl = frame_time(frame);
      const double tr = tl + rig.right_time_offset_ms;
      Eigen::Vector3d pl, pr;
      BallState sl, sr;
      bool in_l = false, in_r = false;
      if (ball != nullptr) {
        const double t0 = ball->path.t_begin_s(), t1 = ball->path.t_end_s();
        if (MsToS(tl) >= t0 && MsToS(tl) <= t1) {
          sl = ball->path.StateAt(MsToS(tl));
          pl = MToCm(1.0) * sl.p_m;
          in_l = true;
        }
        if (MsToS(tr) >= t0 && MsToS(tr) <= t1) {
          sr = ball->path.StateAt(MsToS(tr));
          pr = MToCm(1.0) * sr.p_m;
          in_r = true;
        }
      }
      bool fake_l = false, fake_r = false;
      const Detection dl = Detect(rig.left, in_l ? &pl : nullptr, radius_cm, scenario.noise, noise_rng, &fake_l);
      const Detection dr = Detect(rig.right, in_r ? &pr : nullptr, radius_cm, scenario.noise, noise_rng, &fake_r);
      det_csv->Row({frame, tl, dl.u, dl.v, dl.r, dr.u, dr.v, dr.r});
      Eigen::Vector3d xw(kNaN, kNaN, kNaN);
      if (dl.valid && dr.valid && !Triangulate(calib, dl, dr, &xw)) xw.setConstant(kNaN);
      pos_csv->Row({frame, tl, xw.x(), xw.y(), xw.z()});
      if (ball != nullptr && options.on_throw && xw.allFinite()) observed.push_back({tl, xw.x(), xw.y(), xw.z()});
      summary.left_detections += dl.valid;
      summary.right_detections += dr.valid;
      summary.false_detections += fake_l + fake_r;
      if (ball != nullptr && (in_l || in_r)) {
        const BallState& s = in_l ? sl : sr;
        const bool vis_l = in_l && rig.left.Sees(pl, radius_cm);
        const bool vis_r = in_r && rig.right.Sees(pr, radius_cm);
        Eigen::Vector2d ul(kNaN, kNaN), ur(kNaN, kNaN);
        double rl = kNaN, rr = kNaN;
        if (vis_l) {
          ul = rig.left.Project(pl);
          rl = rig.left.ApparentRadiusPx(pl, radius_cm);
        }
        if (vis_r) {
          ur = rig.right.Project(pr);
          rr = rig.right.ApparentRadiusPx(pr, radius_cm);
        }
        const bool after_bounce = ball->bounce() != nullptr && MsToS(tl) >= ball->bounce()->t_s;
        frames_csv->Row({frame, tl, ball->index, MToCm(s.p_m.x()), MToCm(s.p_m.y()), MToCm(s.p_m.z()),
                         MToCm(s.v_mps.x()), MToCm(s.v_mps.y()), MToCm(s.v_mps.z()), ul.x(), ul.y(), rl, ur.x(),
                         ur.y(), rr, after_bounce ? 1 : 0});
      }
      if (options.on_frame) {
        FrameTruth ft;
        ft.frame = frame;
        ft.t_left_ms = tl;
        ft.t_right_ms = tr;
        ft.ball = ball;
        if (Status st = options.on_frame(ft); !st) return st;
      }
      ++summary.frames;
    }
    return Status::Ok();
  };

  const long long max_attempts = static_cast<long long>(scenario.throws) * scenario.max_attempts_per_throw;
  while (summary.kept < scenario.throws) {
    if (summary.attempted >= max_attempts) {
      return Error{scenario.path + ": the launcher kept only " + std::to_string(summary.kept) + " of " +
                   std::to_string(summary.attempted) + " serves (" + summary.BriefReport() +
                   "); check launcher speeds and angles"};
    }
    ++summary.attempted;
    const double t_launch = t_cursor_ms + scenario.gap_ms.Sample(launch_rng);
    SimulatedThrow th = LaunchThrow(scenario, launch_rng, t_launch);
    if (th.outcome == ServeOutcome::kKept) {
      // Enough stereo frames before the plane for the point-11 features?
      int visible = 0;
      const long long k0 = static_cast<long long>(std::ceil(t_launch / period_ms));
      for (long long k = k0; frame_time(k) <= SToMs(th.plane()->t_s); ++k) {
        const double tl = frame_time(k);
        const Eigen::Vector3d pl = MToCm(1.0) * th.path.StateAt(MsToS(tl)).p_m;
        const Eigen::Vector3d pr = MToCm(1.0) * th.path.StateAt(MsToS(tl + rig.right_time_offset_ms)).p_m;
        visible += rig.left.Sees(pl, radius_cm) && rig.right.Sees(pr, radius_cm);
      }
      if (visible < scenario.min_visible_frames) th.outcome = ServeOutcome::kNotVisible;
      if (th.outcome == ServeOutcome::kKept) {
        th.index = ++summary.kept;
        const long long first = static_cast<long long>(std::ceil(t_launch / period_ms));
        const long long last = static_cast<long long>(std::floor(th.t_end_ms() / period_ms));
        if (Status st = write_frames(first, nullptr); !st) return st.error();
        observed.clear();
        if (Status st = write_frames(last + 1, &th); !st) return st.error();
        free_log.Advance(t_launch, false, nullptr);
        free_log.Advance(th.t_end_ms(), true, &th);
        if (options.on_throw) {
          if (Status st = options.on_throw(th, observed); !st) return st.error();
        }
        t_cursor_ms = th.t_end_ms();

        const BallState& L = th.launch;
        const FlightEvent& pl = *th.plane();
        const double nan = kNaN;
        truth_csv->Row({th.index, ToString(th.spin), th.launch_deg, th.speed_cm_s, th.azimuth_deg, th.spin_rev_s,
                        th.t_launch_ms, MToCm(L.p_m.x()), MToCm(L.p_m.y()), MToCm(L.p_m.z()), MToCm(L.v_mps.x()),
                        MToCm(L.v_mps.y()), MToCm(L.v_mps.z()), L.w_radps.x(), L.w_radps.y(), L.w_radps.z(),
                        th.bounce() ? SToMs(th.bounce()->t_s) : nan, th.bounce() ? MToCm(th.bounce()->before.p_m.x()) : nan,
                        th.bounce() ? MToCm(th.bounce()->before.p_m.y()) : nan, th.bounce() ? (th.bounce()->rolling ? 1 : 0) : 0,
                        MToCm(pl.before.p_m.x()), MToCm(pl.before.p_m.z()), SToMs(pl.t_s), MToCm(pl.before.v_mps.x()),
                        MToCm(pl.before.v_mps.y()), MToCm(pl.before.v_mps.z()), pl.before.w_radps.x(),
                        pl.before.w_radps.y(), pl.before.w_radps.z(), first, last, visible, th.ball.k_drag_per_m,
                        th.ball.k_magnus_per_rad, th.table.restitution, th.table.friction});
        SpinSummary& ss = summary.per_spin[ToString(th.spin)];
        ++ss.throws;
        Extend(MToCm(pl.before.p_m.z()), ss.z_hit_min_cm, ss.z_hit_max_cm);
        Extend(MToCm(pl.before.p_m.x()), ss.x_hit_min_cm, ss.x_hit_max_cm);
        Extend(SToMs(pl.t_s) - th.t_launch_ms, ss.flight_min_ms, ss.flight_max_ms);
        Extend(MToCm(pl.before.v_mps.norm()), ss.speed_hit_min_cm_s, ss.speed_hit_max_cm_s);
        if (options.progress) options.progress(summary.kept, scenario.throws);
        continue;
      }
    }
    ++summary.rejected[ToString(th.outcome)];
  }
  // A short idle tail so the last throw is followed by empty frames, like a real log.
  if (Status st = write_frames(frame + static_cast<long long>(std::ceil(500.0 / period_ms)), nullptr); !st)
    return st.error();
  free_log.Advance(frame_time(frame - 1), true, nullptr);  // the free-running cameras until the last stereo frame
  summary.free_running = free_log.Summaries();

  for (auto* w : {&*det_csv, &*pos_csv, &*frames_csv, &*truth_csv})
    if (Status st = w->Commit(); !st) return st.error();
  if (Status st = SaveStereoCalibration(JoinPath(out, "stereo.yml"), calib); !st) return st.error();
  if (Status st = WriteFileAtomically(JoinPath(out, "summary.md"), "# Simulation summary\n\n" + summary.FullReport());
      !st)
    return st.error();
  summary.files = {"detections.csv", "positions.csv", "truth.csv", "truth_frames.csv", "stereo.yml", "summary.md"};
  for (auto& f : summary.files) f = JoinPath(out, f);
  if (!free_log.empty())
    if (Status st = free_log.Write(out, calib.provenance, &summary.files); !st) return st.error();
  return summary;
}

}  // namespace spinstrike

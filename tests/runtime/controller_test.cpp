// The controller against a flight whose truth it does not see (the physics model's own
// propagation), and its statuses for bad frames.
#include <gtest/gtest.h>

#include <cmath>

#include "../common/shipped_params.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/evaluate.hpp"

namespace spinstrike {
namespace {


RuntimeParams DefaultParams() { return test::ShippedRuntimeParams(); }

// A topspin serve sampled at 60 fps from t0_ms, with its true plane crossing.
struct Flight {
  std::vector<Frame> frames;
  PlaneCrossing truth;
};
Flight MakeFlight(const RuntimeParams& params, double t0_ms, double w_x = 150.0) {
  Flight f;
  BallState s;
  s.p_m = {0.1, 2.6, 0.3};
  s.v_mps = {-0.1, -6.0, 1.0};
  s.w_radps = {w_x, 0, 0};
  const PhysicsParams& ph = params.regressors.physics;
  f.truth = PropagateToPlane(ph, s, t0_ms, params.regressors.y_hp_cm);
  for (int i = 0; i < 40; ++i) {
    const double t = t0_ms + i * 1000.0 / 60.0;
    if (t > f.truth.t_ms + 30) break;
    Eigen::Vector3d p;
    EXPECT_TRUE(PositionsAt(ph, s, t0_ms, &t, 1, &p, BounceMode::kTable, 1.0));
    f.frames.push_back({t, true, p.x(), p.y(), p.z()});
  }
  return f;
}

TEST(Controller, PlansAtPointElevenAndPredictsTheTrueCrossing) {
  const RuntimeParams params = DefaultParams();
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok()) << c.error().message;
  Controller& ctl = **c;
  const Flight flight = MakeFlight(params, 1000.0);
  ASSERT_TRUE(flight.truth.ok);
  ASSERT_EQ(flight.truth.bounces, 1);
  bool planned = false, committed = false;
  for (size_t i = 0; i < flight.frames.size(); ++i) {
    // Points 1 and 2 are candidates until point 3 confirms them as one ball.
    EXPECT_EQ(ctl.Update(flight.frames[i]), i < 2 ? FrameStatus::kPending : FrameStatus::kAccepted) << "frame " << i;
    if (ctl.events() & kEventPlanned) {
      planned = true;
      EXPECT_EQ(ctl.points(), 11);
    }
    if (ctl.events() & kEventCommitted) committed = true;
    if (i >= 2 && i < 10) {
      EXPECT_EQ(ctl.state(), ThrowState::kTracking);
    }
  }
  ASSERT_TRUE(planned);
  EXPECT_TRUE(committed);
  const StrikeCommand& cmd = ctl.command();
  EXPECT_EQ(cmd.spin, SpinClass::kTop);
  EXPECT_GT(cmd.spin_az_vy_per_s, 0);  // topspin: az < 0, vy < 0
  // The physics predictor sees an exact flight of its own model; from 11 points with the
  // spin prior its contact time is a few ms off, the refined one (after the bounce) is not.
  ASSERT_TRUE(cmd.physics.ok);
  EXPECT_NEAR(cmd.physics.x_hp_cm, flight.truth.x_cm, 1.0);
  EXPECT_NEAR(cmd.physics.z_hp_cm, flight.truth.z_cm, 1.0);
  EXPECT_NEAR(cmd.t11_ms + cmd.physics.t_h_ms, flight.truth.t_ms, 10.0);
  // The refined command aims at the true contact.
  ASSERT_TRUE(cmd.refined.ok);
  EXPECT_NEAR(cmd.t_contact_ms, flight.truth.t_ms, 2.0);
  EXPECT_NEAR(cmd.refined.z_hp_cm, flight.truth.z_cm, 1.0);
  // The joints meet the ball: the racket centre at the contact point at the contact time.
  ASSERT_TRUE(cmd.ok) << ToString(cmd.plan.status);
  EXPECT_LT(cmd.plan.swing_start_ms, cmd.t_contact_ms);
  const RacketState r = RacketAt(params.robot, cmd.plan, cmd.t_contact_ms);
  EXPECT_NEAR(r.centre_cm.x(), cmd.refined.x_hp_cm, 0.5);
  EXPECT_NEAR(r.centre_cm.z(), cmd.refined.z_hp_cm, 0.5);
  EXPECT_LE(cmd.tilt_deg, 0.0);  // topspin closes the face
}

TEST(Controller, BackspinServeIsClassifiedAndOpensTheFace) {
  const RuntimeParams params = DefaultParams();
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok());
  const Flight flight = MakeFlight(params, 0.0, -150.0);
  for (const Frame& f : flight.frames) (*c)->Update(f);
  ASSERT_GE((*c)->command().points, 11);
  EXPECT_EQ((*c)->command().spin, SpinClass::kBack);
  EXPECT_GE((*c)->command().tilt_deg, 0.0);
}

// Plan fits the drag model once when the features' window is points 1..11: the spin class
// and score must be bit-for-bit those of ClassifySpin on the same points (the extract-dataset
// call), and a configuration where the fits differ (a shorter window) still classifies with
// its own fit.
TEST(Controller, PlanSpinEqualsClassifySpinOnTheSamePoints) {
  for (int window : {11, 9}) {
    RuntimeParams params = DefaultParams();
    params.features.window = window;
    auto c = Controller::Create(params);
    ASSERT_TRUE(c.ok()) << c.error().message;
    for (double w_x : {150.0, -150.0, 20.0}) {
      const Flight flight = MakeFlight(params, 0.0, w_x);
      std::vector<WorldPoint> pts;
      uint64_t state = 12345;
      for (const Frame& f : flight.frames) {
        // Deterministic +-0.3 cm noise so the fit has residuals (and a finite sd).
        auto noise = [&state] {
          state = state * 6364136223846793005ull + 1442695040888963407ull;
          return (static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5) * 0.6;
        };
        pts.push_back({f.t_ms, f.x_cm + noise(), f.y_cm + noise(), f.z_cm + noise()});
      }
      ASSERT_GE(pts.size(), 11u);
      const StrikeCommand cmd = (*c)->Plan(pts.data(), static_cast<int>(pts.size()));
      const SpinResult direct = ClassifySpin(pts.data(), 11, params.spin);
      ASSERT_EQ(direct.status, FitStatus::kOk);
      EXPECT_EQ(cmd.spin, direct.spin) << "window " << window << " w_x " << w_x;
      EXPECT_EQ(cmd.spin_score, direct.score) << "window " << window << " w_x " << w_x;
    }
  }
}

// Practice rounds: the offset of the plan's class is added to its fuzzy tilt (within the
// robot's tilt limits), the other class's offset is not used, Reset keeps the setting, and
// 0, 0 is play again.
TEST(Controller, APracticeOffsetIsAddedToTheTiltOfItsClassWithinTheLimits) {
  const RuntimeParams params = DefaultParams();
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok()) << c.error().message;
  const Flight flight = MakeFlight(params, 0.0, 150.0);
  std::vector<WorldPoint> pts;
  for (const Frame& f : flight.frames) pts.push_back({f.t_ms, f.x_cm, f.y_cm, f.z_cm});
  const ThrowDecision play = (*c)->Decide(pts.data(), static_cast<int>(pts.size()));
  ASSERT_TRUE(play.planned && play.last.ok);
  ASSERT_EQ(play.last.plan_spin, SpinClass::kTop);
  EXPECT_EQ(play.last.tilt_offset_deg, 0.0);
  (*c)->SetPracticeTiltOffsets(4.0, -30.0);
  const ThrowDecision practice = (*c)->Decide(pts.data(), static_cast<int>(pts.size()));
  ASSERT_TRUE(practice.last.ok);
  EXPECT_EQ(practice.last.tilt_offset_deg, 4.0);
  EXPECT_NEAR(practice.last.tilt_deg, play.last.tilt_deg + 4.0, 1e-9);
  EXPECT_NEAR(practice.last.plan.tilt_deg, practice.last.tilt_deg, 1e-9) << "the arm gets the offset tilt";
  (*c)->SetPracticeTiltOffsets(200.0, std::nan(""));
  const ThrowDecision clamped = (*c)->Decide(pts.data(), static_cast<int>(pts.size()));
  EXPECT_EQ(clamped.last.tilt_deg, params.robot.tilt_max_deg);
  (*c)->SetPracticeTiltOffsets(0.0, 0.0);
  const ThrowDecision again = (*c)->Decide(pts.data(), static_cast<int>(pts.size()));
  EXPECT_EQ(again.last.tilt_deg, play.last.tilt_deg);
}

// Stereo pixel frames: the flight projected into the paper rig's two cameras (lib/sim's
// camera model with its distortion) and fed as pixels gives the command of the same flight
// fed as the triangulated 3-D points (one code path), close to the 3-D truth; a camera
// missing the ball is no measurement, a pair off the epipolar geometry is rejected, and a
// controller without stereo.yml refuses pixel frames.
TEST(Controller, StereoPixelFramesAreTriangulatedAndPlannedLikeTheirPoints) {
  auto scenario = LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  ASSERT_TRUE(scenario.ok());
  const StereoRig rig = MakeRig(scenario->rig);
  auto geometry = ToStereoGeometry(rig.ToCalibration());
  ASSERT_TRUE(geometry.ok()) << geometry.error().message;
  RuntimeParams params = DefaultParams();
  params.stereo = *geometry;
  auto pixels = Controller::Create(params);
  ASSERT_TRUE(pixels.ok()) << pixels.error().message;
  auto points = Controller::Create(params);
  const Flight flight = MakeFlight(params, 0.0);
  for (const Frame& f : flight.frames) {
    const Eigen::Vector3d p(f.x_cm, f.y_cm, f.z_cm);
    ASSERT_TRUE(rig.left.Sees(p, 2.0) && rig.right.Sees(p, 2.0)) << "t " << f.t_ms;
    const Eigen::Vector2d l = rig.left.Project(p), r = rig.right.Project(p);
    const FrameStatus st = (*pixels)->UpdateStereo(StereoFrame{f.t_ms, l.x(), l.y(), r.x(), r.y()});
    const StereoPoint& s = (*pixels)->last_stereo();
    ASSERT_TRUE(s.ok()) << ToString(s.status);
    EXPECT_LT((s.world_cm - p).norm(), 1e-3);
    EXPECT_EQ(st, (*points)->Update(Frame{f.t_ms, true, s.world_cm.x(), s.world_cm.y(), s.world_cm.z()}));
  }
  const StrikeCommand& a = (*pixels)->command();
  const StrikeCommand& b = (*points)->command();
  ASSERT_TRUE(a.ok);
  EXPECT_EQ(a.spin, b.spin);
  EXPECT_EQ(a.refined.x_hp_cm, b.refined.x_hp_cm);
  EXPECT_EQ(a.refined.z_hp_cm, b.refined.z_hp_cm);
  EXPECT_EQ(a.t_contact_ms, b.t_contact_ms);
  EXPECT_EQ(a.tilt_deg, b.tilt_deg);
  EXPECT_EQ(a.plan.swing_start_ms, b.plan.swing_start_ms);
  EXPECT_NEAR(a.refined.z_hp_cm, flight.truth.z_cm, 1.0);

  const double t = flight.frames.back().t_ms + 5.0;
  const Eigen::Vector2d l = rig.left.Project({0, 100, 30}), r = rig.right.Project({0, 100, 30});
  EXPECT_EQ((*pixels)->UpdateStereo(StereoFrame{t, l.x(), l.y(), std::nan(""), std::nan("")}), FrameStatus::kNoMeasurement);
  EXPECT_EQ((*pixels)->last_stereo().status, StereoStatus::kMissing);
  EXPECT_EQ((*pixels)->UpdateStereo(StereoFrame{t + 5.0, l.x(), l.y(), r.x(), r.y() + 40.0}), FrameStatus::kStereoRejected);
  EXPECT_EQ((*pixels)->last_stereo().status, StereoStatus::kEpipolar);
  EXPECT_EQ((*pixels)->UpdateStereo(StereoFrame{std::nan(""), l.x(), l.y(), r.x(), r.y()}), FrameStatus::kNotFinite);

  auto no_stereo = Controller::Create(DefaultParams());
  ASSERT_TRUE(no_stereo.ok());
  EXPECT_EQ((*no_stereo)->UpdateStereo(StereoFrame{t, l.x(), l.y(), r.x(), r.y()}), FrameStatus::kNoCalibration);
  EXPECT_EQ((*no_stereo)->points(), 0);

  // A geometry that cannot triangulate is a Create error naming stereo.yml.
  params.stereo->right_from_left.translation().setZero();
  auto bad = Controller::Create(params);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("stereo.yml: stereo calibration"), std::string::npos) << bad.error().message;
}

TEST(Controller, BadFramesGetTheirStatusAndLeaveTheTrackIntact) {
  const RuntimeParams params = DefaultParams();
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok());
  Controller& ctl = **c;
  const Flight flight = MakeFlight(params, 500.0);
  for (int i = 0; i < 5; ++i)
    ASSERT_EQ(ctl.Update(flight.frames[static_cast<size_t>(i)]), i < 2 ? FrameStatus::kPending : FrameStatus::kAccepted);
  const double nan = std::nan("");
  Frame f = flight.frames[5];
  f.x_cm = nan;
  EXPECT_EQ(ctl.Update(f), FrameStatus::kNotFinite);
  f = flight.frames[5];
  f.t_ms = nan;
  EXPECT_EQ(ctl.Update(f), FrameStatus::kNotFinite);
  f = flight.frames[3];
  EXPECT_EQ(ctl.Update(f), FrameStatus::kTimeBackwards);
  f = flight.frames[5];
  f.z_cm += 80;  // no ball jumps 80 cm in a frame
  EXPECT_EQ(ctl.Update(f), FrameStatus::kImpossibleJump);
  Frame none;
  none.t_ms = flight.frames[5].t_ms + 1;
  EXPECT_EQ(ctl.Update(none), FrameStatus::kNoMeasurement);
  EXPECT_EQ(ctl.points(), 5);
  EXPECT_EQ(ctl.state(), ThrowState::kTracking);
  for (size_t i = 6; i < 11; ++i) EXPECT_EQ(ctl.Update(flight.frames[i]), FrameStatus::kAccepted);
  EXPECT_EQ(ctl.points(), 10);
}

TEST(Controller, AGapLosesTheTrackAndANewThrowStartsAgain) {
  const RuntimeParams params = DefaultParams();
  auto c = Controller::Create(params);
  ASSERT_TRUE(c.ok());
  Controller& ctl = **c;
  const Flight a = MakeFlight(params, 0.0);
  for (int i = 0; i < 7; ++i) ctl.Update(a.frames[static_cast<size_t>(i)]);
  EXPECT_EQ(ctl.state(), ThrowState::kTracking);
  Frame none;
  none.t_ms = a.frames[6].t_ms + 150;  // longer than max_gap_ms
  ctl.Update(none);
  EXPECT_TRUE(ctl.events() & kEventTrackLost);
  EXPECT_TRUE(ctl.events() & kEventThrowEnded);  // 7 points: a throw, without a command
  EXPECT_EQ(ctl.last_throw_id(), 1);
  EXPECT_FALSE(ctl.last_throw().ok);
  EXPECT_EQ(ctl.state(), ThrowState::kIdle);
  const Flight b = MakeFlight(params, 2000.0);
  EXPECT_EQ(ctl.Update(b.frames[0]), FrameStatus::kPending);
  EXPECT_EQ(ctl.Update(b.frames[1]), FrameStatus::kPending);
  EXPECT_EQ(ctl.Update(b.frames[2]), FrameStatus::kAccepted);
  EXPECT_EQ(ctl.points(), 3);
}

TEST(Controller, CreateListsEveryProblemAtOnce) {
  RuntimeParams p = DefaultParams();
  p.robot.hitting_plane_y_cm = -30;             // not the regressors' plane
  p.fuzzy.z_hp_cm.min = std::nan("");           // non-finite
  p.regressors.refine.deadline_ms = -1;         // out of range
  p.features.point = 9;                         // not the regressors' feature point
  auto c = Controller::Create(p);
  ASSERT_FALSE(c.ok());
  const std::string& m = c.error().message;
  EXPECT_NE(m.find("robot.yml: hitting_plane_y_cm"), std::string::npos) << m;
  EXPECT_NE(m.find("fuzzy.yml: z_hp_cm"), std::string::npos) << m;
  EXPECT_NE(m.find("regressors.yml: refine."), std::string::npos) << m;
  EXPECT_NE(m.find("features: point"), std::string::npos) << m;
}

}  // namespace
}  // namespace spinstrike

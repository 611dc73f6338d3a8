// The gestures in the simulated robot: the second-arm gestures (C_low, C_high, none) while the
// right arm holds the object, the grabbing gesture's hand commands against the reach progress,
// and the readiness motion. Every command sent is checked here again, independently: collision,
// joint limits, speed, and that the controller never runs dry.
#include "../sim/sim_fixture.hpp"

#include "hs/common/rng.hpp"
#include "hs/gesture/gestures.hpp"
#include "hs/motion/base_trajectory.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

namespace hs {
namespace {

using test::floka_model;

const Params& params() {
  static const Params p;
  return p;
}

const BtDatabase& database() {
  static const BtDatabase db(floka_model(), params(), std::filesystem::path(HS_SOURCE_DIR) / "assets/trajectories");
  return db;
}

const KinematicChain& arm(Side side) {
  return database().chain(side);
}

/// Right-arm joints that hold the object (centre on the right handover frame) at `at` (torso
/// frame), by IK from the end of the "centre" base trajectory.
VecX holding(const Vec3& at) {
  const auto& bts = database().all();
  const auto it =
      std::find_if(bts.begin(), bts.end(), [](const auto& b) { return b.name == "centre" && b.arm == Side::kRight; });
  const auto [q, error] = solve_position_ik(arm(Side::kRight), it->points.back().q, at, 300, 0.05);
  EXPECT_LT(error, 1e-3) << "the right arm cannot hold the object at " << at.transpose();
  return q;
}

// Handover poses the left palm can get under without touching the torso (found by a scan of the
// front of the robot; further right or lower the left arm cannot get below the object).
const std::vector<Vec3>& reachable_poses() {
  static const std::vector<Vec3> poses{{0.30, 0.0, -0.05}, {0.35, 0.05, -0.05}, {0.35, 0.0, 0.05}};
  return poses;
}

/// What a run measured.
struct RunStats {
  int commands = 0, checks = 0, collisions = 0, limit_violations = 0;
  double max_gap = 0;             // [s] longest time between two commands
  double peak_speed_ratio = 0;    // commanded step / (speed_fraction * URDF limit), max over joints
  double peak_desired_ratio = 0;  // JTC desired speed / URDF limit, max over joints
  std::vector<SecondArmPhase> phases;
  bool starved = false;
};

/// The simulated robot with the right arm holding the object and the left arm in its ready pose.
struct Rig {
  Params p = params();
  SelfCollisionChecker checker{floka_model(), p.model.collision};  // the stack's: object attached
  SelfCollisionChecker judge{floka_model(), p.model.collision};    // the test's own check
  std::optional<SimRobot> robot;
  double t = 0;

  explicit Rig(const VecX& right_q) {
    checker.attach(held_object(floka_model(), p.model.frames, p.object, Side::kRight));
    judge.attach(held_object(floka_model(), p.model.frames, p.object, Side::kRight));
    VecX q = floka_model().zero_state();
    arm(Side::kRight).insert(right_q, q);
    arm(Side::kLeft).insert(database().ready(Side::kLeft), q);
    robot.emplace(floka_model(), p, q);
  }
  Iso3 object() const { return arm(Side::kRight).fk(arm(Side::kRight).extract(robot->q())); }
  Iso3 left_hand() const { return arm(Side::kLeft).fk(arm(Side::kLeft).extract(robot->q())); }
  VecX left_q() const { return arm(Side::kLeft).extract(robot->q()); }

  /// Runs the gesture for `seconds` at its rate (physics at 1 kHz), checking every command;
  /// `each` is called after every gesture cycle.
  template <class Each>
  RunStats run(SecondArmGesture& g, const SecondArmParams& sp, double seconds, Each&& each) {
    RunStats r;
    const double dt = 1.0 / p.sim.robot.rate;
    const int per_cycle = static_cast<int>(std::lround(p.sim.robot.rate / sp.rate));
    const auto& left = arm(Side::kLeft);
    const VecX vmax = sp.speed_fraction * urdf_speed_limit(left);
    std::optional<double> last_at;
    std::optional<VecX> last_q;
    VecX prev_desired = robot->desired();
    const std::optional<double> free[2] = {std::nullopt, std::nullopt};
    const int cycles = static_cast<int>(std::lround(seconds * sp.rate));
    for (int k = 0; k < cycles; ++k) {
      const auto cmd = g.step(t, robot->q(), object(), sp);
      if (r.phases.empty() || r.phases.back() != g.phase()) r.phases.push_back(g.phase());
      if (cmd) {
        ++r.commands;
        const VecX& target = cmd->points.at(0).positions;
        VecX sent = robot->q();
        left.insert(target, sent);
        ++r.checks;
        if (judge.in_collision(sent)) ++r.collisions;
        if (!left.within_limits(target)) ++r.limit_violations;
        if (last_q) {
          const VecX ratio = (target - *last_q).cwiseAbs().cwiseQuotient(vmax) * sp.rate;
          r.peak_speed_ratio = std::max(r.peak_speed_ratio, ratio.maxCoeff());
        }
        if (last_at) {
          r.max_gap = std::max(r.max_gap, t - *last_at);
          if (t - *last_at >= cmd->points.back().time_from_start) r.starved = true;
        }
        last_at = t;
        last_q = target;
        const auto why = robot->command(t, *cmd);
        EXPECT_FALSE(why) << *why;
      }
      for (int s = 0; s < per_cycle; ++s) {
        t += dt;
        robot->step(t, dt, free);
        const VecX vd = (robot->desired() - prev_desired) / dt;
        prev_desired = robot->desired();
        for (int i = 0; i < left.dof(); ++i) {
          const int v = left.model_variables()[static_cast<std::size_t>(i)];
          r.peak_desired_ratio = std::max(r.peak_desired_ratio, std::abs(vd[v]) / left.max_velocity()[i]);
        }
      }
      // the real (lagging, ringing) arm must not collide either
      ++r.checks;
      if (judge.in_collision(robot->q())) ++r.collisions;
      each(k);
    }
    return r;
  }
  RunStats run(SecondArmGesture& g, const SecondArmParams& sp, double seconds) {
    return run(g, sp, seconds, [](int) {});
  }
};

Vec3 up() {
  return Vec3::UnitZ();
}  // torso joints at zero: the arm root frame is level
double height_over(const Vec3& hand, const Vec3& obj) {
  return (hand - obj).dot(up());
}
double beside(const Vec3& hand, const Vec3& obj) {
  const Vec3 d = hand - obj;
  return (d - d.dot(up()) * up()).norm();
}
double palm_up(const Iso3& hand, const SecondArmParams& sp) {
  return (hand.linear() * sp.palm_normal).dot(up());
}

void expect_clean(const RunStats& r, const char* what) {
  EXPECT_GT(r.commands, 0) << what;
  EXPECT_EQ(r.collisions, 0) << what;
  EXPECT_EQ(r.limit_violations, 0) << what;
  EXPECT_LE(r.peak_speed_ratio, 1.0 + 1e-9) << what << ": a command step faster than the clamp";
  EXPECT_LE(r.peak_desired_ratio, 1.0) << what << ": the JTC was asked to move faster than the URDF allows";
  EXPECT_FALSE(r.starved) << what << ": a command came after the previous one had ended";
}

SecondArmGesture make_gesture(const Rig& rig) {
  return SecondArmGesture(floka_model(), rig.p, Side::kLeft, database().ready(Side::kLeft), rig.checker);
}

TEST(SecondArmGesture, CLowEndsWithThePalmBelowTheObjectAtSeveralHandoverPoses) {
  for (const Vec3& at : reachable_poses()) {
    Rig rig(holding(at));
    SecondArmGesture g = make_gesture(rig);
    SecondArmParams sp = rig.p.gesture.second_arm;
    sp.kind = SecondArmKind::kCLow;
    g.start(rig.t, rig.robot->q(), sp);
    std::optional<double> presenting_at;
    const RunStats r = rig.run(g, sp, 6.0, [&](int) {
      if (g.presenting() && !presenting_at) presenting_at = rig.t;
    });
    expect_clean(r, "c_low");
    const Vec3 obj = rig.object().translation();
    const Iso3 hand = rig.left_hand();
    const double below = -height_over(hand.translation(), obj);
    EXPECT_NEAR(below, sp.low_offset, 0.03) << "at " << at.transpose();
    EXPECT_LT(beside(hand.translation(), obj), 0.03) << "at " << at.transpose();
    EXPECT_GT(palm_up(hand, sp), std::cos(deg_to_rad(25))) << "the palm faces up";
    EXPECT_EQ(g.phase(), SecondArmPhase::kPresent);
    EXPECT_TRUE(g.presenting());
    EXPECT_EQ(r.phases, std::vector<SecondArmPhase>{SecondArmPhase::kPresent});
    std::printf(
        "c_low at (%.2f %.2f %.2f): below %.4f m (want %.2f), beside %.4f m, palm.up %.3f, presenting after "
        "%.2f s, %d commands, %d collision checks, peak step %.2f of the clamp, peak JTC speed %.2f of URDF, "
        "max command gap %.3f s\n",
        at.x(), at.y(), at.z(), below, sp.low_offset, beside(hand.translation(), obj), palm_up(hand, sp),
        presenting_at.value_or(-1), r.commands, r.checks, r.peak_speed_ratio, r.peak_desired_ratio, r.max_gap);
  }
}

TEST(SecondArmGesture, CHighProtectsFromAboveBeforeItPresentsBelow) {
  const Vec3 at = reachable_poses()[1];
  Rig rig(holding(at));
  SecondArmGesture g = make_gesture(rig);
  SecondArmParams sp = rig.p.gesture.second_arm;
  sp.kind = SecondArmKind::kCHigh;
  g.start(rig.t, rig.robot->q(), sp);
  std::optional<double> above_at, below_at;
  double top = -1;
  const RunStats r = rig.run(g, sp, 9.0, [&](int) {
    const Vec3 obj = rig.object().translation();
    const Iso3 hand = rig.left_hand();
    const double h = height_over(hand.translation(), obj), side = beside(hand.translation(), obj);
    top = std::max(top, h);
    // over the object, palm facing down onto it
    if (!above_at && h > sp.high_offset - 0.04 && side < 0.04 && palm_up(hand, sp) < -0.8) above_at = rig.t;
    if (!below_at && h < -(sp.low_offset - 0.04) && side < 0.04 && palm_up(hand, sp) > 0.8) below_at = rig.t;
  });
  expect_clean(r, "c_high");
  ASSERT_TRUE(above_at) << "never over the object; highest " << top << " m";
  ASSERT_TRUE(below_at) << "never below the object";
  EXPECT_LT(*above_at, *below_at);
  EXPECT_EQ(r.phases, (std::vector<SecondArmPhase>{SecondArmPhase::kProtect, SecondArmPhase::kPresent}));
  EXPECT_TRUE(g.presenting());
  std::printf(
      "c_high at (%.2f %.2f %.2f): over the object at %.2f s (highest %.3f m above the centre), below at "
      "%.2f s, final error %.4f m, %d commands, peak step %.2f of the clamp, peak JTC speed %.2f of URDF\n",
      at.x(), at.y(), at.z(), *above_at, top, *below_at, g.error(), r.commands, r.peak_speed_ratio,
      r.peak_desired_ratio);
}

TEST(SecondArmGesture, NoneKeepsTheLeftArmInItsReadyPoseWhileTheRightArmReaches) {
  Rig rig(VecX::Zero(7));
  SecondArmGesture g = make_gesture(rig);
  SecondArmParams sp = rig.p.gesture.second_arm;
  sp.kind = SecondArmKind::kNone;
  g.start(rig.t, rig.robot->q(), sp);
  const auto& bts = database().all();
  ASSERT_FALSE(rig.robot->command(rig.t, bts.front().to_trajectory(arm(Side::kRight), "right_arm")));
  const VecX ready = database().ready(Side::kLeft);
  double worst = 0;
  const RunStats r =
      rig.run(g, sp, 3.0, [&](int) { worst = std::max(worst, (rig.left_q() - ready).cwiseAbs().maxCoeff()); });
  EXPECT_LT(worst, 1e-3) << "the left arm moved from its ready pose";
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LE(r.commands, 1) << "resting in the ready pose needs no commands";
  EXPECT_EQ(g.phase(), SecondArmPhase::kNeutral);
  std::printf("none: left arm within %.2e rad of ready while the right arm ran '%s', %d commands\n", worst,
              bts.front().name.c_str(), r.commands);
}

TEST(SecondArmGesture, FollowsTheMovingObjectWithoutStarvingTheController) {
  const Vec3 from = reachable_poses()[0], to = reachable_poses()[1];
  Rig rig(holding(from));
  SecondArmGesture g = make_gesture(rig);
  SecondArmParams sp = rig.p.gesture.second_arm;
  g.start(rig.t, rig.robot->q(), sp);
  rig.run(g, sp, 4.0);
  // the right arm carries the object to the next pose while the gesture keeps presenting
  ASSERT_FALSE(rig.robot->command(rig.t, test::right_arm_to(floka_model(), holding(to), 2.0)));
  Vec3 first_target = g.target();
  double target_moved = 0;
  const RunStats r =
      rig.run(g, sp, 5.0, [&](int) { target_moved = std::max(target_moved, (g.target() - first_target).norm()); });
  expect_clean(r, "following");
  EXPECT_EQ(rig.robot->starved("left_arm"), 0);
  EXPECT_LT(r.max_gap, sp.command_duration) << "every command before the previous one ends";
  EXPECT_GT(target_moved, 0.8 * (to - from).norm()) << "the target follows the object";
  const Vec3 obj = rig.object().translation();
  EXPECT_NEAR(-height_over(rig.left_hand().translation(), obj), sp.low_offset, 0.03);
  EXPECT_LT(beside(rig.left_hand().translation(), obj), 0.03);
  std::printf(
      "following: target moved %.3f m with the object (%.3f m), max command gap %.3f s (< %.2f s), "
      "final below %.4f m, beside %.4f m\n",
      target_moved, (to - from).norm(), r.max_gap, sp.command_duration,
      -height_over(rig.left_hand().translation(), obj), beside(rig.left_hand().translation(), obj));
}

TEST(SecondArmGesture, StopReturnsToTheReadyPose) {
  Rig rig(holding(reachable_poses()[0]));
  SecondArmGesture g = make_gesture(rig);
  SecondArmParams sp = rig.p.gesture.second_arm;
  g.start(rig.t, rig.robot->q(), sp);
  rig.run(g, sp, 4.0);
  ASSERT_TRUE(g.presenting());
  g.stop();
  EXPECT_EQ(g.phase(), SecondArmPhase::kReturn);
  std::optional<double> idle_at;
  const double stopped = rig.t;
  const RunStats r = rig.run(g, sp, 6.0, [&](int) {
    if (!g.active() && !idle_at) idle_at = rig.t;
  });
  expect_clean(r, "return");
  ASSERT_TRUE(idle_at) << "the return never ended";
  EXPECT_LT((rig.left_q() - database().ready(Side::kLeft)).cwiseAbs().maxCoeff(), 0.005);
  std::printf("return: back in the ready pose %.2f s after stop(), within %.2e rad\n", *idle_at - stopped,
              (rig.left_q() - database().ready(Side::kLeft)).cwiseAbs().maxCoeff());
}

TEST(SecondArmGesture, ACommandThatWouldCollideIsWithheldAndTheArmHolds) {
  Rig rig(holding(reachable_poses()[0]));
  SecondArmGesture g = make_gesture(rig);
  SecondArmParams sp = rig.p.gesture.second_arm;
  g.start(rig.t, rig.robot->q(), sp);
  rig.run(g, sp, 4.0);
  ASSERT_EQ(g.withheld(), 0);
  // the right hand (with the object) jumps onto the left palm: every next step would collide
  VecX q = rig.robot->q();
  const auto [right, error] = solve_position_ik(arm(Side::kRight), arm(Side::kRight).extract(q),
                                                rig.left_hand().translation() + Vec3(0, 0, 0.03), 300, 0.05);
  ASSERT_LT(error, 0.02);
  arm(Side::kRight).insert(right, q);
  ASSERT_TRUE(rig.checker.in_collision(q));
  const VecX before = g.reference();
  const auto cmd = g.step(rig.t, q, arm(Side::kRight).fk(right), sp);
  EXPECT_FALSE(cmd);
  EXPECT_EQ(g.withheld(), 1);
  EXPECT_FALSE(g.collision().empty());
  EXPECT_EQ(g.reference(), before) << "the reference holds at the last checked command";
  std::printf("withheld: '%s'\n", g.collision().c_str());
}

TEST(SecondArmGesture, OutOfReachPresentsAsCloseAsItCanWithoutCollision) {
  // the thesis's base trajectories end far right and low for the left arm: it cannot get under
  for (const auto& bt : database().all()) {
    if (bt.arm != Side::kRight) continue;
    Rig rig(bt.points.back().q);
    SecondArmGesture g = make_gesture(rig);
    SecondArmParams sp = rig.p.gesture.second_arm;
    g.start(rig.t, rig.robot->q(), sp);
    const RunStats r = rig.run(g, sp, 6.0);
    expect_clean(r, bt.name.c_str());
    EXPECT_FALSE(g.presenting()) << "it must not claim readiness it cannot show";
    EXPECT_GT(g.error(), sp.arrive_tolerance) << "the error is reported";
    EXPECT_GE(g.clearance(), sp.clearance - 0.002) << "held clear while stretched towards it";
    std::printf("c_low at the end of BT '%s': %.3f m short of below the object, clearance %.3f m\n", bt.name.c_str(),
                g.error(), g.clearance());
  }
}

// --- grabbing gesture -------------------------------------------------------------------------

struct Event {
  double t, progress;
  HandCommand::Action action;
};

std::vector<Event> run_grab(GrabbingGesture& g, const GrabbingParams& gp, double reach_time, double seconds,
                            SimRobot* robot = nullptr, double* peak = nullptr, double* final_closure = nullptr) {
  std::vector<Event> out;
  const double dt = 0.01;
  const std::optional<double> free[2] = {std::nullopt, std::nullopt};
  for (int k = 0; k * dt < seconds; ++k) {
    const double t = k * dt, progress = std::min(1.0, t / reach_time);
    for (const HandCommand& c : g.step(t, progress, gp)) {
      EXPECT_EQ(c.side, Side::kRight);
      EXPECT_DOUBLE_EQ(c.stiffness, gp.stiffness);
      out.push_back({t, progress, c.action});
      if (robot) robot->command(t, c);
    }
    if (robot) {
      for (int s = 1; s <= 10; ++s) robot->step(t + s * 0.001, 0.001, free);
      if (peak) *peak = std::max(*peak, robot->hand_closure(Side::kRight));
    }
  }
  if (robot && final_closure) *final_closure = robot->hand_closure(Side::kRight);
  return out;
}

TEST(GrabbingGesture, OpensGrabsAndIsOpenAgainAtTheRightProgress) {
  const GrabbingParams gp = params().gesture.grabbing;
  SimRobot robot(floka_model(), params(), floka_model().zero_state());
  GrabbingGesture g;
  g.start(0.0, Side::kRight, 0.0, gp);
  double peak = 0, final_closure = 1;
  const double reach = 2.5;  // [s] a slow reach: the whole grab fits before ready_at
  const auto ev = run_grab(g, gp, reach, 3.0, &robot, &peak, &final_closure);
  using A = HandCommand::Action;
  ASSERT_EQ(ev.size(), 4u);
  EXPECT_EQ(ev[0].action, A::kOpen);
  EXPECT_GE(ev[0].progress, gp.open_at);
  EXPECT_EQ(ev[1].action, A::kClose);
  EXPECT_GE(ev[1].progress, gp.grab_at);
  EXPECT_LT(ev[1].progress, gp.grab_at + 0.01);
  EXPECT_EQ(ev[2].action, A::kStop);
  EXPECT_NEAR(ev[2].t - ev[1].t, gp.grab_closure * gp.hand_time, 0.011);
  EXPECT_EQ(ev[3].action, A::kOpen);
  EXPECT_NEAR(ev[3].t - ev[2].t, gp.grab_hold, 0.011);
  EXPECT_TRUE(g.ready());
  EXPECT_EQ(g.grabs_done(), 1);
  const double max = robot.hand_max(Side::kRight);
  EXPECT_NEAR(peak, gp.grab_closure * max, 0.01 * max) << "the grab closes the hand by grab_closure";
  EXPECT_DOUBLE_EQ(final_closure, 0.0) << "open again, ready to close at the handover";
  std::printf(
      "grabbing: open at progress %.2f, close at %.2f (t %.2f s), stop after %.2f s, open after %.2f s; "
      "peak closure %.3f rad (%.1f %% of %.2f), open at the end\n",
      ev[0].progress, ev[1].progress, ev[1].t, ev[2].t - ev[1].t, ev[3].t - ev[2].t, peak, 100 * peak / max, max);
}

TEST(GrabbingGesture, AFastReachAbortsTheGrabAndLeavesTheHandOpen) {
  GrabbingParams gp = params().gesture.grabbing;
  SimRobot robot(floka_model(), params(), floka_model().zero_state());
  GrabbingGesture g;
  g.start(0.0, Side::kRight, 0.0, gp);
  double final_closure = 1;
  const double reach = 0.6;  // [s] progress 0.9 comes 0.36 s after the grab started at 0.3 (it takes 0.48 s)
  const auto ev = run_grab(g, gp, reach, 3.0, &robot, nullptr, &final_closure);
  using A = HandCommand::Action;
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[1].action, A::kClose);
  EXPECT_EQ(ev[2].action, A::kOpen) << "no stop: the grab is cut short";
  EXPECT_GE(ev[2].progress, gp.ready_at);
  EXPECT_LT(ev[2].progress, gp.ready_at + 0.02);
  EXPECT_TRUE(g.ready());
  EXPECT_DOUBLE_EQ(final_closure, 0.0);
  // and once ready nothing more comes
  EXPECT_TRUE(g.step(5.0, 1.0, gp).empty());
}

TEST(GrabbingGesture, AClosedHandOpensFullyBeforeItGrabsAndProgressNeverGoesBack) {
  GrabbingParams gp = params().gesture.grabbing;
  gp.grabs = 2;
  GrabbingGesture g;
  g.start(0.0, Side::kRight, 1.0, gp);  // closed: hand_time to open
  std::vector<Event> ev;
  for (int k = 0; k < 800; ++k) {
    const double t = k * 0.01;
    const double progress = t < 3.5 ? t / 6.0 : 0.2;  // then the goal moves away: progress drops back
    for (const auto& c : g.step(t, progress, gp)) ev.push_back({t, g.progress(), c.action});
  }
  using A = HandCommand::Action;
  const std::vector<A> expected{A::kOpen, A::kClose, A::kStop, A::kOpen, A::kClose, A::kStop, A::kOpen};
  ASSERT_EQ(ev.size(), expected.size());
  for (std::size_t i = 0; i < ev.size(); ++i) EXPECT_EQ(ev[i].action, expected[i]) << i;
  EXPECT_GE(ev[1].t - ev[0].t, gp.hand_time - 1e-9) << "the first grab waits until the hand is open";
  EXPECT_GE(ev[4].t - ev[3].t, gp.grab_closure * gp.hand_time + gp.grab_pause - 1e-9) << "reopened, then a pause";
  EXPECT_NEAR(g.progress(), 3.49 / 6.0, 1e-9) << "progress is monotone";
  EXPECT_EQ(g.grabs_done(), 2);
  EXPECT_TRUE(g.ready());
}

// --- readiness motion -------------------------------------------------------------------------

TEST(ReadinessMotion, RaisesTheForearmAndReturnsToItsStartWithinTheLimits) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const auto& chain = arm(side);
    const ReadinessParams rp = params().gesture.readiness;
    SelfCollisionChecker checker(floka_model(), params().model.collision);
    VecX q0 = floka_model().zero_state();
    chain.insert(database().ready(side), q0);
    const std::string controller = side == Side::kRight ? "right_arm" : "left_arm";
    const ReadinessMotion m = readiness_motion(chain, controller, q0, checker, rp);
    ASSERT_TRUE(m.trajectory) << m.reason;
    ASSERT_EQ(m.trajectory->points.size(), 2u);
    EXPECT_EQ(m.trajectory->controller, controller);
    SimRobot robot(floka_model(), params(), q0);
    ASSERT_FALSE(robot.command(0.0, *m.trajectory));
    const Vec3 start = chain.fk(chain.extract(q0)).translation();
    double rise = 0, peak_ratio = 0;
    VecX prev = robot.desired();
    const std::optional<double> free[2] = {std::nullopt, std::nullopt};
    int collisions = 0;
    for (int k = 1; k <= static_cast<int>((m.duration + 1.0) * 1000); ++k) {
      robot.step(k * 0.001, 0.001, free);
      const VecX vd = (robot.desired() - prev) / 0.001;
      prev = robot.desired();
      for (int i = 0; i < chain.dof(); ++i)
        peak_ratio = std::max(peak_ratio, std::abs(vd[chain.model_variables()[static_cast<std::size_t>(i)]]) /
                                              std::min(rp.joint_speed_limit, chain.max_velocity()[i]));
      rise = std::max(rise, chain.fk(chain.extract(robot.q())).translation().z() - start.z());
      if (k % 10 == 0 && checker.in_collision(robot.q())) ++collisions;
    }
    const double back = (chain.extract(robot.q()) - chain.extract(q0)).cwiseAbs().maxCoeff();
    EXPECT_GT(rise, 0.03) << "a legible lift of the hand";
    EXPECT_LT(back, 0.005) << "back where it started";
    EXPECT_LE(peak_ratio, 1.02) << "within the readiness speed limit";
    EXPECT_EQ(collisions, 0);
    EXPECT_TRUE(chain.within_limits(m.peak));
    std::printf("readiness (%s): hand up %.3f m, back within %.2e rad after %.2f s, peak speed %.2f of the limit\n",
                std::string(to_string(side)).c_str(), rise, back, m.duration, peak_ratio);
  }
}

TEST(ReadinessMotion, StretchesWhenTooFastAndRefusesACollidingPath) {
  const auto& chain = arm(Side::kRight);
  SelfCollisionChecker checker(floka_model(), params().model.collision);
  VecX q0 = floka_model().zero_state();
  chain.insert(database().ready(Side::kRight), q0);
  ReadinessParams rp = params().gesture.readiness;
  rp.elbow_lift = 0.8;
  rp.joint_speed_limit = 0.2;
  const ReadinessMotion slow = readiness_motion(chain, "right_arm", q0, checker, rp);
  ASSERT_TRUE(slow.trajectory);
  EXPECT_NEAR(slow.duration, 2 * 1.5 * 0.8 / 0.2, 1e-9) << "each half: 1.5 |delta| / v_max";
  // random right-arm poses (seeded): wherever a motion is made its path is free, and some
  // poses near the body are refused because raising the forearm would hit it
  Rng rng(11);
  int made = 0, refused = 0;
  for (int k = 0; k < 300 && (made < 20 || refused < 3); ++k) {
    VecX q(7);
    for (int i = 0; i < 7; ++i) q[i] = rng.uniform(chain.lower()[i], chain.upper()[i]);
    VecX robot = floka_model().zero_state();
    chain.insert(q, robot);
    if (checker.in_collision(robot)) continue;
    const ReadinessMotion m = readiness_motion(chain, "right_arm", robot, checker, params().gesture.readiness);
    if (!m.trajectory) {
      ++refused;
      EXPECT_NE(m.reason.find("collide"), std::string::npos) << m.reason;
      continue;
    }
    ++made;
    for (int s = 0; s <= 40; ++s) {
      VecX on = robot;
      chain.insert(q + (m.peak - q) * (s / 40.0), on);
      EXPECT_FALSE(checker.in_collision(on)) << "pose " << k;
    }
  }
  EXPECT_GE(made, 20);
  EXPECT_GE(refused, 1) << "no pose was refused: the collision check never bit";
  std::printf("readiness from random poses: %d made, %d refused for collision\n", made, refused);
}

}  // namespace
}  // namespace hs

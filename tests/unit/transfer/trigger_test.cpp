// The transfer triggers and the transfer logic: the force chain on synthetic F/T streams and in
// the simulated robot, the visual trigger's run, staleness and offset, giver/receiver/regrasp.
#include "../model/model_fixture.hpp"

#include "hs/common/rng.hpp"
#include "hs/motion/base_trajectory.hpp"
#include "hs/sim/scenario.hpp"
#include "hs/sim/world.hpp"
#include "hs/transfer/force_trigger.hpp"
#include "hs/transfer/transfer.hpp"
#include "hs/transfer/visual_trigger.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hs {
namespace {

constexpr double kSensorRate = 1000.0;

// A synthetic wrist: bias + white noise (seeded), plus a pull in x that rises as a raised cosine
// from `t0` over `rise` seconds to `pull` newtons; fed at 1 kHz up to `until`.
struct Wrist {
  Rng rng{11};
  double pull = 2.0, t0 = 1.0, rise = 0.05, noise = 0.03;
  double force(Seconds t) {
    double f = 0.0;
    if (t >= t0) f = t >= t0 + rise ? pull : pull * 0.5 * (1 - std::cos(kPi * (t - t0) / rise));
    return f + noise * rng.normal();
  }
};

std::optional<Seconds> run_pull(ForceTrigger& trigger, Wrist& wrist, Seconds until, bool moving, bool carrying) {
  VecX q = VecX::Zero(7), target = VecX::Constant(7, 0.05);
  trigger.set_joints(q);
  for (int k = 0; k < static_cast<int>(until * kSensorRate); ++k) {
    const Seconds t = k / kSensorRate;
    if (moving && k % 10 == 0) trigger.add_command(t, target, 0.25);  // a stream of AT commands
    WrenchSample w;
    w.stamp = t;
    w.force = Vec3(3.0 + wrist.force(t), -1.0 + wrist.noise * wrist.rng.normal(), 9.0);
    trigger.add_wrench(w);
    if (k % 10 == 9) trigger.update(carrying);
  }
  return trigger.triggered_at();
}

TEST(ForceTrigger, ATwoNewtonPullTriggersWithinABoundedTime) {
  const ForceTriggerParams p;
  ForceTrigger trigger(p, kSensorRate);
  Wrist wrist;
  const auto t = run_pull(trigger, wrist, 2.0, false, false);
  ASSERT_TRUE(t) << "signal " << trigger.signal();
  EXPECT_GT(*t, wrist.t0) << "no trigger before the pull (noise alone)";
  EXPECT_LT(*t - wrist.t0, 0.15) << "low-pass + SG centre delay (60 ms) + the rise";
}

// While the arm follows its commands the divisor grows (robot-induced forces are suppressed): the
// same 2 N pull no longer triggers, twice the force does (the thesis: in-motion handover needs more
// force from the person).
TEST(ForceTrigger, TheCommandedMotionAsksForMoreForce) {
  const ForceTriggerParams p;
  ForceTrigger weak(p, kSensorRate), strong(p, kSensorRate);
  Wrist two, four;
  four.pull = 4.0;
  EXPECT_FALSE(run_pull(weak, two, 2.0, true, false)) << "signal " << weak.signal();
  EXPECT_GT(weak.arm_term(), 0.9) << "the joints lag the commands: the arm term saturates";
  const auto t = run_pull(strong, four, 2.0, true, false);
  ASSERT_TRUE(t);
  EXPECT_LT(*t - four.t0, 0.15);
}

TEST(ForceTrigger, NoiseAndASlowDriftDoNotTrigger) {
  const ForceTriggerParams p;
  ForceTrigger trigger(p, kSensorRate);
  Wrist wrist;
  wrist.rise = 3.0;  // 2 N over 3 s: a drift, not a pull
  wrist.t0 = 0.5;
  EXPECT_FALSE(run_pull(trigger, wrist, 4.0, false, false));
  EXPECT_LT(trigger.signal(), p.threshold);
}

TEST(ForceTrigger, CarryingRaisesTheThreshold) {
  ForceTriggerParams p;
  ForceTrigger trigger(p, kSensorRate);
  EXPECT_DOUBLE_EQ(trigger.threshold(true), 1.5 * trigger.threshold(false));
  // a pull that is just enough while receiving is not enough while giving (carrying)
  Wrist weak;
  weak.pull = 1.3;
  weak.noise = 0.0;
  ForceTrigger receiving(p, kSensorRate), giving(p, kSensorRate);
  EXPECT_TRUE(run_pull(receiving, weak, 2.0, false, false));
  Wrist weak2 = weak;
  EXPECT_FALSE(run_pull(giving, weak2, 2.0, false, true));
}

// The robot's own fast motion (a whole BT from the zero pose) in the simulated robot, the person far
// away: the wrist sees the hand's inertia and the object's weight shaking, and must not trigger.
TEST(ForceTrigger, NoTriggerFromRobotInducedForcesDuringAFastBt) {
  const RobotModel& model = test::floka();
  const Params params;
  const Scenario scenario =
      load_scenario(std::filesystem::path(HS_SOURCE_DIR) / "config/scenarios/task02_random_take.yaml");
  const BtDatabase db(model, params, std::filesystem::path(HS_SOURCE_DIR) / params.motion.bt.directory);
  for (const auto& bt : db.all()) {
    if (bt.arm != Side::kRight) continue;
    SimWorld world(model, params, scenario, 3);
    ForceTrigger trigger(params.transfer.force, params.sim.robot.rate);
    Commands c;
    c.trajectories.push_back(bt.to_trajectory(db.chain(Side::kRight), "right_arm"));
    world.send(c);
    trigger.add_command(0.0, bt.points.back().q, bt.duration());
    const auto& chain = db.chain(Side::kRight);
    double peak = 0;
    while (world.now() < bt.duration() + 0.5) {
      const SensorBatch b = world.advance(world.now() + 0.01);
      if (!b.joints.empty()) trigger.set_joints(chain.extract(b.joints.back().position));
      for (const auto& w : b.wrenches)
        if (w.side == Side::kRight) trigger.add_wrench(w);
      trigger.update(true);  // the robot carries the object in this task
      peak = std::max(peak, trigger.signal());
      ASSERT_LT(world.human().truth().contact_time, 0.0) << "the person must not touch the object here";
    }
    EXPECT_FALSE(trigger.triggered_at()) << bt.name << ": robot-induced forces triggered (signal " << peak << ")";
    EXPECT_LT(peak, trigger.threshold(true)) << bt.name;
    EXPECT_GT(peak, 0.0);
  }
}

const Vec3 kTorso(0.44, 0.0, 1.04);  // the robot's torso for the approach frame

TEST(VisualTrigger, TriggersAfterTheRunAndIgnoresStaleAndRepeatedUpdates) {
  VisualTriggerParams p;
  p.consecutive = 5;
  p.hand_offset = Vec3::Zero();
  Iso3 hf = Iso3::Identity();
  hf.translation() = Vec3(0.5, -0.2, 1.0);
  const Vec3 near = hf.translation() + Vec3(0.01, 0.01, 0.0);
  const Vec3 far = hf.translation() + Vec3(1.0, 0.0, 0.0);
  VisualTrigger v;
  Seconds now = 0;
  // one tracker update 33 ms after the last, captured 20 ms (or `age`) before it arrives
  const auto tick = [&](VisualTrigger& trig, const Vec3& hand, double age = 0.02) {
    now += 0.033;
    return trig.update(now, now - age, hand, hf, kTorso, p);
  };
  for (int k = 0; k < 4; ++k) EXPECT_FALSE(tick(v, near));
  EXPECT_EQ(v.run(), 4);
  // a stale update (captured 0.6 s before it arrives) is neither counted nor breaks the run
  EXPECT_FALSE(tick(v, far, 0.6));
  EXPECT_EQ(v.ignored_stale(), 1);
  EXPECT_EQ(v.run(), 4);
  // the same capture seen again is not a new update
  now += 0.033;
  const Seconds capture = now - 0.02;
  EXPECT_TRUE(v.update(now, capture, near, hf, kTorso, p)) << "the fifth near update in a row";
  EXPECT_DOUBLE_EQ(*v.triggered_at(), now);
  EXPECT_EQ(v.run(), 5);
  v.update(now + 0.033, capture, near, hf, kTorso, p);
  EXPECT_EQ(v.run(), 5) << "a repeated capture is not counted";
  // a far update breaks a run
  VisualTrigger w;
  for (int k = 0; k < 4; ++k) tick(w, near);
  tick(w, near + Vec3(0.1, 0, 0));
  EXPECT_EQ(w.run(), 0);
  EXPECT_FALSE(w.triggered_at());
}

TEST(VisualTrigger, TheOffsetIsInTheApproachFrame) {
  // x towards the robot's torso (horizontally), z up: the same shift whatever the wrist does
  VisualTriggerParams p;
  p.consecutive = 1;
  p.hand_offset = Vec3(0.04, 0.01, -0.06);
  const Vec3 torso(0.44, 0.0, 1.04);
  const Vec3 hand(1.0, 0.3, 1.0);  // in front of the robot and to its left
  const Vec3 x = Vec3(torso.x() - hand.x(), torso.y() - hand.y(), 0.0).normalized();
  const Vec3 expected = 0.04 * x + 0.01 * Vec3::UnitZ().cross(x) - 0.06 * Vec3::UnitZ();
  EXPECT_LT((object_from_hand(p, hand, torso) - expected).norm(), 1e-12);
  EXPECT_NEAR(object_from_hand(p, hand, torso).z(), -0.06, 1e-12) << "down is down";
  for (const double turn : {0.0, 1.0, 2.5}) {
    Iso3 hf = Iso3::Identity();
    hf.linear() = Eigen::AngleAxisd(turn, Vec3(1, 1, 0).normalized()).toRotationMatrix();
    hf.translation() = hand + expected;
    VisualTrigger v;
    EXPECT_TRUE(v.update(1.0, 0.99, hand, hf, torso, p)) << turn;
    EXPECT_NEAR(*v.distance(), 0.0, 1e-12) << "the robot's wrist does not turn the offset";
  }
  VisualTrigger w;
  Iso3 beside = Iso3::Identity();
  beside.translation() = hand - expected;  // the hand's far side
  EXPECT_FALSE(w.update(1.0, 0.99, hand, beside, torso, p));
  EXPECT_NEAR(*w.distance(), 2 * expected.norm(), 1e-12);
}

TEST(TransferLogic, TheGiverOpensOnTheFirstTriggerWithItsCause) {
  const GraspParams g;
  TransferLogic t;
  t.start(1.0, Side::kRight, true);
  TransferLogic::Inputs in;
  EXPECT_TRUE(t.step(1.1, in, g).empty());
  in.force = 0.5;  // fired before this handover began: not counted
  EXPECT_TRUE(t.step(1.2, in, g).empty());
  in.force = 1.25;
  const auto c = t.step(1.3, in, g);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].action, HandCommand::Action::kOpen);
  EXPECT_EQ(t.state(), TransferState::kReleasing);
  ASSERT_EQ(t.triggers().size(), 1u);
  EXPECT_EQ(t.triggers()[0].cause, TransferCause::kForce);
  EXPECT_DOUBLE_EQ(t.triggers()[0].t, 1.25);
  t.step(1.3 + g.release_time + 0.01, in, g);
  EXPECT_EQ(t.state(), TransferState::kReleased);
  // both triggers in one cycle, and the operator's
  TransferLogic b;
  b.start(0.0, Side::kLeft, true);
  TransferLogic::Inputs both;
  both.visual = 0.40;
  both.force = 0.42;
  b.step(0.45, both, g);
  EXPECT_EQ(b.triggers().at(0).cause, TransferCause::kBoth);
  EXPECT_DOUBLE_EQ(b.triggers().at(0).t, 0.40);
  TransferLogic o;
  o.start(0.0, Side::kRight, true);
  TransferLogic::Inputs op;
  op.operator_trigger = true;
  o.step(0.3, op, g);
  EXPECT_EQ(o.triggers().at(0).cause, TransferCause::kOperator);
}

TEST(TransferLogic, TheReceiverClosesSoftlyVerifiesOrAsksForARegrasp) {
  const GraspParams g;
  TransferLogic t;
  t.start(0.0, Side::kRight, false);
  TransferLogic::Inputs in;
  in.visual = 0.5;
  const auto c = t.step(0.5, in, g);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].action, HandCommand::Action::kClose);
  EXPECT_DOUBLE_EQ(c[0].stiffness, g.receive_stiffness);
  EXPECT_EQ(t.state(), TransferState::kGrasping);
  // the fingers close on nothing: open again, regrasp, monitor again
  in.hand_closed = true;
  const auto o = t.step(2.0, in, g);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].action, HandCommand::Action::kOpen);
  EXPECT_TRUE(t.regrasp_requested());
  EXPECT_EQ(t.state(), TransferState::kMonitoring);
  EXPECT_TRUE(t.take_regrasp());
  EXPECT_FALSE(t.regrasp_requested());
  // the old trigger does not count again; a new one closes again, and resistance verifies
  in.hand_closed = false;
  EXPECT_TRUE(t.step(2.1, in, g).empty());
  in.visual = 2.2;
  EXPECT_EQ(t.step(2.2, in, g).size(), 1u);
  in.hand_effort = g.verify_effort + 0.1;
  t.step(2.5, in, g);
  EXPECT_EQ(t.state(), TransferState::kVerified);
  EXPECT_EQ(t.triggers().size(), 2u);
  EXPECT_EQ(t.regrasps(), 1);
}

}  // namespace
}  // namespace hs

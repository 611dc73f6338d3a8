// Whole reaches in the simulated robot: the BT then the AT by trajectory replacement, converging
// to reachable goals, never beyond the limits, never sending a colliding command.
#include "../model/model_fixture.hpp"

#include "hs/common/rng.hpp"
#include "hs/sim/sim_robot.hpp"
#include "hs/stack/reach_trial.hpp"

#include <gtest/gtest.h>

namespace hs {
namespace {

const Params& params() {
  static const Params p;
  return p;
}

const BtDatabase& database() {
  static const BtDatabase db(test::floka(), params(), std::filesystem::path(HS_SOURCE_DIR) / params().motion.bt.directory);
  return db;
}

// The thesis's BT as it was made (not fitted to the goal): the AT has to carry the hand there.
const Params& unfitted() {
  static const Params p = [] {
    Params q;
    q.motion.bt.fit_to_goal = false;
    return q;
  }();
  return p;
}

TEST(Reach, ConvergesToReachableGoalsNearEachBt) {
  const RobotModel& model = test::floka();
  SelfCollisionChecker checker(model, params().model.collision);
  for (const auto& bt : database().all()) {
    // a goal 8-12 cm off the BT's end: the AT has to carry the hand there
    const Vec3 goal = bt.p_final() + Vec3(0.05, bt.arm == Side::kRight ? -0.06 : 0.06, 0.06);
    const ReachTrial r = run_reach_trial(model, unfitted(), database(), checker, bt.arm, goal, model.zero_state());
    EXPECT_EQ(r.outcome, ReachStatus::kReached) << bt.name << (bt.mirrored ? " (left)" : "") << ": " << r.reason;
    EXPECT_LE(r.final_error, params().motion.at.converge_distance) << bt.name;
    EXPECT_EQ(r.colliding_commands, 0);
    EXPECT_LE(r.limit_excess, 1e-9);
    // the AT commands within its clamp; the JTC's cubic blending of the moving reference may
    // overshoot that a little, but never the URDF limits
    EXPECT_LE(r.at_speed_ratio, 1.0 + 1e-9) << bt.name;
    EXPECT_LE(r.jtc_at_speed_ratio, 1.1) << bt.name;
    EXPECT_LE(r.urdf_speed_ratio, 1.0 + 1e-6) << bt.name << ": never above the URDF speed limits";
    EXPECT_LE(r.bt_speed_ratio, 1.0 + 1e-6) << bt.name << ": the BT spline peaks within the URDF limits";
    EXPECT_EQ(r.starved, 0) << "no gap in which the controller stops";
    EXPECT_GT(r.commands, 10);
  }
}

// The other orientation strategy, and the adaption at 1 kHz instead of 100 Hz.
TEST(Reach, ConvergesWithEitherOrientationStrategyAndAtOneKilohertz) {
  const RobotModel& model = test::floka();
  SelfCollisionChecker checker(model, params().model.collision);
  struct Variant {
    AdaptionOrientation orientation;
    double rate;
  };
  for (const Variant v : {Variant{AdaptionOrientation::kAwayFromShoulder, 100.0},
                          Variant{AdaptionOrientation::kKeepBtEnd, 1000.0}}) {
    Params p = unfitted();
    p.motion.at.orientation = v.orientation;
    p.motion.at.rate = v.rate;
    for (const auto& bt : database().all()) {
      if (bt.arm != Side::kRight) continue;
      const Vec3 goal = bt.p_final() + Vec3(0.05, -0.06, 0.06);
      const ReachTrial r = run_reach_trial(model, p, database(), checker, bt.arm, goal, model.zero_state());
      EXPECT_EQ(r.outcome, ReachStatus::kReached) << bt.name << " at " << v.rate << " Hz: " << r.reason;
      EXPECT_EQ(r.colliding_commands, 0);
      EXPECT_LE(r.at_speed_ratio, 1.0 + 1e-9);
      EXPECT_LE(r.urdf_speed_ratio, 1.0 + 1e-6);
      EXPECT_EQ(r.starved, 0);
      if (v.rate > 500) {
        EXPECT_GT(r.commands, 500) << "one command per millisecond of adaption";
      }
    }
  }
}

TEST(Reach, RejectsGoalsWithoutIkBeforeAnythingMoves) {
  const RobotModel& model = test::floka();
  SelfCollisionChecker checker(model, params().model.collision);
  const ReachTrial r = run_reach_trial(model, params(), database(), checker, Side::kRight, Vec3(1.2, -0.2, 0.2),
                                       model.zero_state());
  EXPECT_EQ(r.outcome, ReachStatus::kRejected);
  EXPECT_EQ(r.commands, 0);
  EXPECT_NE(r.reason.find("no IK solution"), std::string::npos);
}

// Property: over random goals in the §7 box, whatever the outcome, no command that was sent
// collides, no target leaves the joint limits, and the AT never exceeds its speed clamp.
TEST(Reach, NeverSendsACollidingCommandOverRandomGoals) {
  const RobotModel& model = test::floka();
  SelfCollisionChecker checker(model, params().model.collision);
  SelfCollisionChecker carrying(model, params().model.collision);
  carrying.attach(held_object(model, params().model.frames, params().object, Side::kRight));
  Rng rng(7);
  int outcomes[7] = {};
  for (int k = 0; k < 60; ++k) {
    const Vec3 goal(rng.uniform(0.2, 0.7), rng.uniform(-0.6, 0.4), rng.uniform(-0.2, 0.8));
    const SelfCollisionChecker& c = k % 2 ? carrying : checker;
    const ReachTrial r = run_reach_trial(model, params(), database(), c, Side::kRight, goal, model.zero_state());
    ++outcomes[static_cast<int>(r.outcome)];
    EXPECT_EQ(r.colliding_commands, 0) << "goal " << goal.transpose();
    EXPECT_LE(r.limit_excess, 1e-9);
    EXPECT_LE(r.at_speed_ratio, 1.0 + 1e-9) << "goal " << goal.transpose();
    EXPECT_LE(r.urdf_speed_ratio, 1.0 + 1e-6) << "goal " << goal.transpose();
    EXPECT_TRUE(r.outcome == ReachStatus::kRejected || r.outcome == ReachStatus::kReached ||
                r.outcome == ReachStatus::kCollisionStop || r.outcome == ReachStatus::kTimeout);
  }
  EXPECT_GT(outcomes[static_cast<int>(ReachStatus::kReached)], 5) << "some goals are reached";
  EXPECT_GT(outcomes[static_cast<int>(ReachStatus::kRejected)], 5) << "some are out of reach";
}

// Blending: the AT's first command replaces the BT 0.2 s before its end; the controller's desired
// joint positions and velocities are continuous across the switch and it never stops in between.
TEST(Reach, TheAdaptionTakesOverWithoutAGap) {
  const RobotModel& model = test::floka();
  const Params& p = params();
  SelfCollisionChecker checker(model, p.model.collision);
  const BaseTrajectory& bt = database().all().front();
  const KinematicChain& chain = database().chain(bt.arm);
  const Vec3 goal = bt.p_final() + Vec3(0.08, -0.04, 0.05);
  SimRobot robot(model, p, model.zero_state());
  Reach reach(database(), bt.arm, checker);
  const double dt = 1.0 / p.sim.robot.rate;
  const std::optional<double> free_hands[2];
  auto bt_cmd = reach.start(0.0, goal, robot.q(), p.motion);
  ASSERT_TRUE(bt_cmd) << reach.reason();
  ASSERT_FALSE(robot.command(0.0, *bt_cmd));
  EXPECT_NEAR(reach.blend_time(), bt.duration() - p.motion.at.blend_before_end, 1e-12);
  std::vector<VecX> desired;
  std::vector<Seconds> times;
  Seconds first_at = -1;
  Seconds next = 0;
  for (Seconds t = 0; t < bt.duration() + 0.5;) {
    if (t + 1e-9 >= next) {
      if (auto c = reach.step(t, robot.q(), p.motion)) {
        if (first_at < 0) first_at = t;
        ASSERT_FALSE(robot.command(t, *c));
      }
      next += 1.0 / p.motion.at.rate;
    }
    t += dt;
    robot.step(t, dt, free_hands);
    desired.push_back(chain.extract(robot.desired()));
    times.push_back(t);
  }
  ASSERT_GE(first_at, 0.0);
  EXPECT_NEAR(first_at, reach.blend_time(), 1.0 / p.motion.at.rate + 1e-9) << "the AT takes over at the blend time";
  EXPECT_LT(first_at, bt.duration()) << "before the BT ends";
  EXPECT_EQ(robot.starved("right_arm"), 0);
  // continuity around the switch: per-step position change bounded by the speed limits, velocity
  // change per step bounded (no jump), and the arm still moving when the AT takes over
  double max_dv = 0, speed_at_switch = 0;
  for (std::size_t k = 2; k < desired.size(); ++k) {
    if (std::abs(times[k] - first_at) > 0.1) continue;
    const VecX v1 = (desired[k] - desired[k - 1]) / dt, v0 = (desired[k - 1] - desired[k - 2]) / dt;
    for (int i = 0; i < v1.size(); ++i) EXPECT_LE(std::abs(v1[i]), chain.max_velocity()[i] * 1.3) << i;
    max_dv = std::max(max_dv, (v1 - v0).cwiseAbs().maxCoeff());
    if (std::abs(times[k] - first_at) < dt) speed_at_switch = v1.norm();
  }
  EXPECT_LT(max_dv, 0.02) << "rad/s per 1 ms step: velocity continuous across the switch";
  EXPECT_GT(speed_at_switch, 0.05) << "the arm is still moving at the switch (no stop in between)";
}

TEST(Reach, AMovingGoalIsFollowed) {
  const RobotModel& model = test::floka();
  const Params& p = params();
  SelfCollisionChecker checker(model, p.model.collision);
  const BaseTrajectory& bt = database().all().front();
  const KinematicChain& chain = database().chain(bt.arm);
  SimRobot robot(model, p, model.zero_state());
  Reach reach(database(), bt.arm, checker);
  const double dt = 1.0 / p.sim.robot.rate;
  const std::optional<double> free_hands[2];
  Vec3 goal = bt.p_final() + Vec3(0.03, 0.0, 0.03);
  const auto bt_cmd = reach.start(0.0, goal, robot.q(), p.motion);
  ASSERT_TRUE(bt_cmd) << reach.reason();
  ASSERT_FALSE(robot.command(0.0, *bt_cmd));
  Seconds next = 0;
  for (Seconds t = 0; t < 5.0;) {
    if (t + 1e-9 >= next) {
      if (t > 1.0 && t < 2.0) {
        goal += Vec3(0.0, 0.0, 0.1 / p.motion.at.rate);  // the OTP rises 10 cm in a second
        reach.set_goal(goal);
      }
      if (auto c = reach.step(t, robot.q(), p.motion)) {
        ASSERT_FALSE(robot.command(t, *c));
      }
      next += 1.0 / p.motion.at.rate;
    }
    t += dt;
    robot.step(t, dt, free_hands);
  }
  EXPECT_EQ(reach.status(), ReachStatus::kReached) << reach.reason();
  EXPECT_LT((chain.fk(chain.extract(robot.q())).translation() - goal).norm(), p.motion.at.converge_distance);
}

// The fit: every BT, sent for a goal 8-12 cm off its end, ends on the goal itself, or as near as the
// shoulder's speed limit allows (the hand-made BTs run it at the limit); its first waypoint moved
// only by the minimum-jerk share of its time; and the hand is there about when the BT ends,
// instead of after the slow adaption of the thesis's fixed BT end.
TEST(Reach, TheBaseTrajectoryIsFittedToEndOnTheGoal) {
  const RobotModel& model = test::floka();
  SelfCollisionChecker checker(model, params().model.collision);
  int on_goal = 0;
  for (const auto& bt : database().all()) {
    const KinematicChain& chain = database().chain(bt.arm);
    const Vec3 goal = bt.p_final() + Vec3(0.05, bt.arm == Side::kRight ? -0.06 : 0.06, 0.06);
    Reach reach(database(), bt.arm, checker);
    ASSERT_TRUE(reach.start(0.0, goal, model.zero_state(), params().motion)) << reach.reason();
    const BaseTrajectory& chosen = *reach.base_trajectory();  // the nearest BT, not always `bt`
    const BaseTrajectory& sent = reach.sent_trajectory();
    ASSERT_EQ(sent.points.size(), chosen.points.size());
    const double off = (chain.fk(sent.points.back().q).translation() - goal).norm();
    const double own = (chosen.p_final() - goal).norm();
    EXPECT_LT(off, 0.7 * own) << bt.name << " -> " << chosen.name;
    if (off < params().motion.bt.ik_tolerance) ++on_goal;
    const VecX shift = sent.points.back().q - chosen.points.back().q;
    const double u = chosen.points.front().duration / chosen.duration();
    const double share = u * u * u * (10 - 15 * u + 6 * u * u);
    EXPECT_LT((sent.points.front().q - chosen.points.front().q - share * shift).cwiseAbs().maxCoeff(), 1e-9) << bt.name;

    const ReachTrial fitted = run_reach_trial(model, params(), database(), checker, bt.arm, goal, model.zero_state());
    const ReachTrial plain = run_reach_trial(model, unfitted(), database(), checker, bt.arm, goal, model.zero_state());
    EXPECT_EQ(fitted.outcome, ReachStatus::kReached) << bt.name << ": " << fitted.reason;
    EXPECT_EQ(plain.outcome, ReachStatus::kReached) << bt.name << ": " << plain.reason;
    EXPECT_LE(fitted.bt_speed_ratio, 1.0 + 1e-6) << bt.name << ": the fitted spline stays within the URDF limits";
    EXPECT_EQ(fitted.colliding_commands, 0);
    EXPECT_EQ(fitted.starved, 0);
    if (off < params().motion.at.converge_distance) {
      EXPECT_LE(fitted.time, chosen.duration() + 0.1) << bt.name << ": there when the BT ends";
    }
    EXPECT_LT(fitted.time, plain.time - 0.2) << bt.name << ": the adaption alone takes longer";
  }
  EXPECT_GE(on_goal, 8) << "of 12 BTs end on the goal";
}

// A goal that moves while the BT runs shifts the waypoints still ahead: the one being approached
// is sent again unchanged (the JTC goes on where it is), the last one ends on the new goal.
TEST(Reach, AGoalMovedDuringTheBaseTrajectoryRefitsTheWaypointsAhead) {
  const RobotModel& model = test::floka();
  const Params& p = params();
  SelfCollisionChecker checker(model, p.model.collision);
  const BaseTrajectory& bt = database().all().front();
  ASSERT_GE(bt.points.size(), 3U);
  const KinematicChain& chain = database().chain(bt.arm);
  Reach reach(database(), bt.arm, checker);
  const Vec3 goal = bt.p_final() + Vec3(0.04, 0.0, 0.03);
  ASSERT_TRUE(reach.start(0.0, goal, model.zero_state(), p.motion)) << reach.reason();
  const BaseTrajectory before = reach.sent_trajectory();
  // the goal has not moved: nothing new is sent
  EXPECT_FALSE(reach.step(0.2, model.zero_state(), p.motion));
  const Vec3 moved = goal + Vec3(0.0, -0.03, 0.02);
  reach.set_goal(moved);
  const Seconds now = 0.2;
  const auto again = reach.step(now, model.zero_state(), p.motion);
  ASSERT_TRUE(again);
  EXPECT_EQ(reach.refits(), 1);
  ASSERT_EQ(again->points.size(), bt.points.size());
  EXPECT_NEAR(again->points.front().time_from_start, bt.points.front().duration - now, 1e-12);
  EXPECT_LT((again->points.front().positions - before.points.front().q).cwiseAbs().maxCoeff(), 1e-12)
      << "the waypoint being approached stays";
  EXPECT_LT((chain.fk(again->points.back().positions).translation() - moved).norm(), p.motion.bt.ik_tolerance);
  EXPECT_NEAR(again->points.back().time_from_start, bt.duration() - now, 1e-12);
  // moved by less than refit_distance: nothing
  reach.set_goal(moved + Vec3(0.0, 0.0, 0.5 * p.motion.bt.refit_distance));
  EXPECT_FALSE(reach.step(0.3, model.zero_state(), p.motion));
  // in the last segment nothing is left to shift: the AT follows
  reach.set_goal(goal);
  EXPECT_FALSE(reach.step(bt.duration() - bt.points.back().duration + 0.05, model.zero_state(), p.motion));
  EXPECT_EQ(reach.refits(), 1);
}

}  // namespace
}  // namespace hs

// The motion stage in the simulated world: the person gives the bottle, the tracker and the OTP
// prediction run on the simulated depth camera, and the robot reaches towards the predicted OTP
// with every command re-checked.
#include "hs/sim/scenario.hpp"
#include "hs/sim/world.hpp"
#include "hs/stack/motion_stage.hpp"

namespace hs {
namespace {

TEST(MotionStage, ReachesTowardsThePredictedOtpInTheSimulatedWorld) {
  const RobotModel& model = test::floka();
  const Params& p = params();
  const Scenario scenario =
      load_scenario(std::filesystem::path(HS_SOURCE_DIR) / "config/scenarios/task01_random_give.yaml");
  SimWorld world(model, p, scenario, 1);
  PerceptionStage perception(model, p);
  PredictionStage prediction(model, p);
  MotionStage motion(model, p, std::filesystem::path(HS_SOURCE_DIR) / p.motion.bt.directory);
  MotionStage idle(model, p, std::filesystem::path(HS_SOURCE_DIR) / p.motion.bt.directory);
  SelfCollisionChecker checker(model, p.model.collision);
  int sent = 0;
  double closest = 1e9;
  while (world.now() < 6.0) {
    const SensorBatch b = world.advance(world.now() + 0.01);
    perception.consume(b, world.now(), std::nullopt);
    prediction.consume(b, perception);
    const VecX& q = perception.scene_builder().joint_positions();
    const Commands c = motion.step(world.now(), q, prediction, true);
    EXPECT_TRUE(idle.step(world.now(), q, prediction, false).empty()) << "no reach requested: nothing sent";
    for (const auto& t : c.trajectories) {
      // the arm on the OTP's side receives (the person's right hand is on the robot's left)
      ASSERT_EQ(t.controller, arm_controller(motion.arm()));
      const KinematicChain& arm = database().chain(motion.arm());
      VecX check = q;
      for (const auto& point : t.points) {
        arm.insert(point.positions, check);
        EXPECT_FALSE(checker.in_collision(check)) << "a sent command collides at t = " << world.now();
      }
      ++sent;
    }
    if (!c.empty()) world.send(c);
    if (motion.reach().active()) closest = std::min(closest, motion.reach().error());
  }
  EXPECT_NE(motion.reach().status(), ReachStatus::kIdle) << motion.reach().reason();
  EXPECT_GT(sent, 20) << "the BT and a stream of AT commands";
  EXPECT_FALSE(motion.reach().bt_trace().empty());
  EXPECT_FALSE(motion.reach().at_trace().empty());
  EXPECT_LT(closest, 0.10) << "the hand came close to the predicted OTP";
  Scene scene;
  motion.fill(scene);
  EXPECT_FALSE(scene.bt_trace.empty());
  EXPECT_EQ(world.robot().starved(arm_controller(motion.arm())), 0);
}

}  // namespace
}  // namespace hs

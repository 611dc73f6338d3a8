#include "sim_fixture.hpp"

#include <gtest/gtest.h>

namespace hs {
namespace {

using test::floka_model;

struct RobotRig {
  Params p;
  SimRobot robot;
  double t = 0;
  explicit RobotRig(Params params = Params{}) : p(params), robot(floka_model(), p, floka_model().zero_state()) {}
  void run(double seconds, std::optional<double> right_limit = std::nullopt) {
    const double dt = 1.0 / p.sim.robot.rate;
    const std::optional<double> limits[2] = {right_limit, std::nullopt};
    for (int k = 0; k < static_cast<int>(std::lround(seconds / dt)); ++k) {
      t += dt;
      robot.step(t, dt, limits);
    }
  }
  int var(const char* name) const { return *floka_model().variable_index(name); }
};

TEST(SimRobot, RejectsInvalidTrajectoriesAndNothingMoves) {
  RobotRig rig;
  const VecX before = rig.robot.q();
  VecX q = test::present_pose();
  q[3] = 2.6;  // elbow beyond 132.8 deg
  auto why = rig.robot.command(0, test::right_arm_to(floka_model(), q, 1.0));
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("right_arm_j3 target 2.6 outside"), std::string::npos) << *why;
  JointTrajectory t = test::right_arm_to(floka_model(), test::present_pose(), 1.0);
  t.joints[2] = "neck_pan";
  why = rig.robot.command(0, t);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("'neck_pan' does not belong"), std::string::npos) << *why;
  t = test::right_arm_to(floka_model(), test::present_pose(), 1.0);
  t.controller = "tail";
  EXPECT_TRUE(rig.robot.command(0, t));
  t = test::right_arm_to(floka_model(), test::present_pose(), 1.0);
  t.points[0].positions[1] = std::nan("");
  EXPECT_TRUE(rig.robot.command(0, t));
  t = test::right_arm_to(floka_model(), test::present_pose(), 0.0);
  EXPECT_TRUE(rig.robot.command(0, t)) << "time_from_start 0 must be rejected";
  rig.run(1.0);
  EXPECT_TRUE(rig.robot.q().isApprox(before));
}

TEST(SimRobot, SeriesElasticJointsLagAndRingAfterStops) {
  for (double zeta : {0.45, 1.5}) {
    Params p;
    p.sim.robot.damping_ratio = zeta;
    RobotRig rig(p);
    VecX q = VecX::Zero(7);
    q[3] = 0.8;
    ASSERT_FALSE(rig.robot.command(0, test::right_arm_to(floka_model(), q, 0.8)));
    const int elbow = rig.var("right_arm_j3");
    double max_lag = 0, peak = 0;
    for (int k = 0; k < 2000; ++k) {
      rig.run(0.001);
      max_lag = std::max(max_lag, rig.robot.desired()[elbow] - rig.robot.q()[elbow]);
      peak = std::max(peak, rig.robot.q()[elbow]);
    }
    EXPECT_GT(max_lag, 0.01) << "the elastic joint trails the desired motion";
    if (zeta < 1) EXPECT_GT(peak, 0.8 + 0.002) << "ringing: the joint overshoots after the stop";
    else EXPECT_LT(peak, 0.8 + 0.001);
    EXPECT_NEAR(rig.robot.q()[elbow], 0.8, 2e-3);
  }
}

TEST(SimRobot, NeverExceedsVelocityAndAccelerationLimits) {
  RobotRig rig;
  VecX q = VecX::Zero(7);
  q << 2.0, 1.0, 0.8, 2.0, 1.5, 0.8, 0.8;
  ASSERT_FALSE(rig.robot.command(0, test::right_arm_to(floka_model(), q, 0.2)));  // far too fast
  const double dt = 0.001, amax = rig.p.sim.robot.max_acceleration;
  VecX prev = rig.robot.qd();
  for (int k = 0; k < 3000; ++k) {
    rig.run(dt);
    for (int i = 0; i < floka_model().num_variables(); ++i) {
      const auto& lim = floka_model().variable_limits(i);
      ASSERT_LE(std::abs(rig.robot.qd()[i]), (lim.velocity > 0 ? lim.velocity : 1.0) + 1e-9) << i;
      ASSERT_GE(rig.robot.q()[i], lim.lower - 1e-12);
      ASSERT_LE(rig.robot.q()[i], lim.upper + 1e-12);
      if (floka_model().variable_names()[static_cast<std::size_t>(i)].starts_with("right_arm")) {
        ASSERT_LE(std::abs(rig.robot.qd()[i] - prev[i]) / dt, amax + 1e-6) << i;
      }
    }
    prev = rig.robot.qd();
  }
}

TEST(SimRobot, HandsCloseInTheirTimeAndStopOnTheObject) {
  RobotRig rig;
  rig.robot.command(0, HandCommand{Side::kRight, HandCommand::Action::kClose, 1.0});
  rig.run(2.35);
  EXPECT_LT(rig.robot.hand_closure(Side::kRight), rig.robot.hand_max(Side::kRight));
  rig.run(0.1);
  EXPECT_DOUBLE_EQ(rig.robot.hand_closure(Side::kRight), rig.robot.hand_max(Side::kRight));
  EXPECT_FALSE(rig.robot.hand_blocked(Side::kRight));
  const double free_effort = rig.robot.effort()[rig.robot.hand_variable(Side::kRight)];

  RobotRig soft;
  soft.robot.command(0, HandCommand{Side::kRight, HandCommand::Action::kClose, 0.3});
  soft.run(2.9);
  EXPECT_LT(soft.robot.hand_closure(Side::kRight), soft.robot.hand_max(Side::kRight));
  soft.run(0.15);
  EXPECT_DOUBLE_EQ(soft.robot.hand_closure(Side::kRight), soft.robot.hand_max(Side::kRight));

  RobotRig blocked;
  blocked.robot.command(0, HandCommand{Side::kRight, HandCommand::Action::kClose, 0.3});
  blocked.run(3.5, 0.9);
  EXPECT_DOUBLE_EQ(blocked.robot.hand_closure(Side::kRight), 0.9);
  EXPECT_TRUE(blocked.robot.hand_blocked(Side::kRight));
  EXPECT_GT(blocked.robot.effort()[blocked.robot.hand_variable(Side::kRight)], 5 * free_effort)
      << "the fingers' resistance tells an object from an empty hand";
}

TEST(SimRobot, EmergencyStopHoldsTheArmAndKeepsTheGrasp) {
  RobotRig rig;
  rig.robot.command(0, HandCommand{Side::kRight, HandCommand::Action::kClose, 1.0});
  ASSERT_FALSE(rig.robot.command(0, test::right_arm_to(floka_model(), test::present_pose(), 1.5)));
  rig.run(0.7, 0.8);
  rig.robot.emergency_stop(rig.t);
  rig.run(0.3, 0.8);  // the arm brakes to a halt where it is
  const VecX held = rig.robot.q();
  const double grasp = rig.robot.hand_closure(Side::kRight);
  EXPECT_TRUE(rig.robot.command(rig.t, test::right_arm_to(floka_model(), VecX::Zero(7), 1.0)));
  rig.robot.command(rig.t, HandCommand{Side::kRight, HandCommand::Action::kOpen, 1.0});
  rig.run(2.0, 0.8);
  for (int i = 0; i < held.size(); ++i)
    EXPECT_NEAR(rig.robot.q()[i], held[i], 0.02) << floka_model().variable_names()[static_cast<std::size_t>(i)];
  EXPECT_DOUBLE_EQ(rig.robot.hand_closure(Side::kRight), grasp);
  rig.robot.release_stop();
  EXPECT_FALSE(rig.robot.command(rig.t, test::right_arm_to(floka_model(), VecX::Zero(7), 1.0)));
}

}  // namespace
}  // namespace hs

#include "hs/sim/jtc.hpp"

#include <gtest/gtest.h>

namespace hs {
namespace {

TrajectoryPoint point(double q, double t) {
  TrajectoryPoint p;
  p.positions = VecX::Constant(1, q);
  p.time_from_start = t;
  return p;
}

TEST(Jtc, ReplacementIsContinuousInPositionAndVelocity) {
  JointTrajectoryController jtc(VecX::Zero(1));
  jtc.replace(0.0, {point(0.5, 0.5), point(1.0, 1.0)});
  for (double t_switch : {0.13, 0.43, 0.77}) {
    JointTrajectoryController c = jtc;
    const JtcSample before = c.sample(t_switch);
    c.replace(t_switch, {point(-0.5, 0.8)});
    const JtcSample after = c.sample(t_switch);
    EXPECT_NEAR(after.position[0], before.position[0], 1e-12);
    EXPECT_NEAR(after.velocity[0], before.velocity[0], 1e-9);
    // and just after the switch nothing jumps
    const JtcSample soon = c.sample(t_switch + 1e-4);
    EXPECT_NEAR(soon.position[0], before.position[0], 1e-3 * 1e-1 + std::abs(before.velocity[0]) * 2e-4);
    EXPECT_NEAR(soon.velocity[0], before.velocity[0], 0.01);
  }
}

TEST(Jtc, ATrajectoryThatEndsStopsAtItsLastPoint) {
  JointTrajectoryController jtc(VecX::Zero(1));
  jtc.replace(1.0, {point(0.3, 0.2)});
  EXPECT_TRUE(jtc.active(1.1));
  EXPECT_GT(jtc.sample(1.1).velocity[0], 0.5);
  EXPECT_FALSE(jtc.active(1.25));
  const JtcSample end = jtc.sample(1.25);
  EXPECT_DOUBLE_EQ(end.position[0], 0.3);
  EXPECT_DOUBLE_EQ(end.velocity[0], 0.0);
}

TEST(Jtc, FilledVelocitiesKeepMonotonePathsMonotone) {
  JointTrajectoryController jtc(VecX::Zero(1));
  jtc.replace(0.0, {point(0.2, 0.2), point(0.6, 0.4), point(0.7, 0.6), point(0.4, 0.8)});
  double last = -1;
  for (double t = 0.0; t <= 0.6; t += 0.005) {
    const double q = jtc.sample(t).position[0];
    EXPECT_GE(q, last - 1e-12) << t;
    last = q;
  }
  EXPECT_NEAR(jtc.sample(0.6).velocity[0], 0.0, 1e-12);  // turning point: zero velocity
}

TEST(Jtc, CountsCommandsThatArriveAfterTheLastOneRanOut) {
  JointTrajectoryController jtc(VecX::Zero(1));
  double t = 0.0;
  for (int k = 0; k < 50; ++k, t += 0.01) jtc.replace(t, {point(0.01 * k, 0.05)});  // in time
  EXPECT_EQ(jtc.starved_count(), 0);
  for (int k = 0; k < 5; ++k, t += 0.08) jtc.replace(t, {point(0.5 + 0.01 * k, 0.05)});  // each one late
  EXPECT_EQ(jtc.starved_count(), 4);
}

}  // namespace
}  // namespace hs

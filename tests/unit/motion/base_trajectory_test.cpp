#include "../model/model_fixture.hpp"

#include "hs/common/error.hpp"
#include "hs/common/rng.hpp"
#include "hs/motion/base_trajectory.hpp"

#include <gtest/gtest.h>

namespace hs {
namespace {

const std::filesystem::path kBtDir = std::filesystem::path(HS_SOURCE_DIR) / Params{}.motion.bt.directory;

const BtDatabase& database() {
  static const BtDatabase db(test::floka(), Params{}, kBtDir);
  return db;
}

std::string parse_error(const std::string& text) {
  try {
    parse_base_trajectory(text, "bad.bt", {database().chain(Side::kRight), database().chain(Side::kLeft)});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BaseTrajectories, TheShippedOnesLoadAndCoverTheFront) {
  const auto& db = database();
  int right = 0, left = 0;
  for (const auto& bt : db.all()) {
    (bt.arm == Side::kRight ? right : left) += 1;
    // the thesis's 1.5 s, longer only where the shoulder's 30 deg/s needs it
    EXPECT_GE(bt.duration(), 1.5 - 1e-9) << bt.name;
    EXPECT_LE(bt.duration(), 2.0) << bt.name;
    EXPECT_GT(bt.p_final().x(), 0.3) << bt.name << ": in front of the robot";
    EXPECT_TRUE(db.chain(bt.arm).within_limits(bt.points.back().q)) << bt.name;
    // gesture-like: the shoulder (j0) leads, the wrist (j4) comes last: at every waypoint before
    // the end the shoulder has done a clearly larger share of its motion than the wrist
    const auto& last = bt.points.back().q;
    for (std::size_t k = 0; k + 1 < bt.points.size(); ++k) {
      const auto& q = bt.points[k].q;
      const double shoulder = std::abs(q[0]) / std::max(1e-9, std::abs(last[0]));
      const double wrist = std::abs(q[4]) / std::max(1e-9, std::abs(last[4]));
      EXPECT_GE(shoulder, wrist + 0.15) << bt.name << " point " << k;
    }
    EXPECT_LE(std::abs(bt.points.front().q[4]), 1e-9) << bt.name << ": the wrist waits for the first segment";
    // and every segment's spline peaks within the URDF speed limits (checked on load)
    for (std::size_t k = 0; k < bt.points.size(); ++k) ASSERT_EQ(bt.points[k].velocity.size(), 7) << bt.name;
    EXPECT_TRUE(bt.points.back().velocity.isZero()) << bt.name << ": it ends at rest";
  }
  EXPECT_GE(right, 3);
  EXPECT_EQ(left, right) << "every right-arm BT is mirrored for the left arm";
}

TEST(BaseTrajectories, MirroringGivesTheSymmetricPose) {
  const auto& db = database();
  for (const auto& bt : db.all()) {
    if (!bt.mirrored) continue;
    const auto it = std::find_if(db.all().begin(), db.all().end(),
                                 [&](const BaseTrajectory& o) { return !o.mirrored && o.name == bt.name; });
    ASSERT_NE(it, db.all().end());
    ASSERT_EQ(it->points.size(), bt.points.size());
    for (std::size_t i = 0; i < bt.points.size(); ++i) {
      const Vec3 a = db.chain(it->arm).fk(it->points[i].q).translation();
      const Vec3 b = db.chain(bt.arm).fk(bt.points[i].q).translation();
      EXPECT_NEAR(a.x(), b.x(), 1e-9);
      EXPECT_NEAR(a.y(), -b.y(), 1e-9);
      EXPECT_NEAR(a.z(), b.z(), 1e-9);
      EXPECT_EQ(it->points[i].duration, bt.points[i].duration);
    }
  }
}

TEST(BaseTrajectories, SelectionPicksTheNearestFinalPosition) {
  const auto& db = database();
  BaseTrajectoryParams p;
  for (const auto& bt : db.all()) {
    // a goal just off this BT's end (minus the offset): this BT must win
    const Vec3 goal = bt.p_final() - p.p_offset + Vec3(0.01, -0.01, 0.01);
    const auto s = db.select(bt.arm, goal, p);
    ASSERT_TRUE(s) << bt.name;
    EXPECT_EQ(db.all()[static_cast<std::size_t>(s->index)].name, bt.name);
    EXPECT_EQ(db.all()[static_cast<std::size_t>(s->index)].arm, bt.arm);
    // and eq 7.1 holds against every other BT of the arm
    for (const auto& other : db.all())
      if (other.arm == bt.arm) {
        EXPECT_LE(s->epsilon, (other.p_final() - (goal + p.p_offset)).norm() + 1e-12);
      }
    const Vec3 reached = db.chain(bt.arm).fk(s->ik_solution).translation();
    EXPECT_LT((reached - goal).norm(), p.ik_tolerance);
    EXPECT_TRUE(db.chain(bt.arm).within_limits(s->ik_solution));
  }
}

TEST(BaseTrajectories, GoalsWithoutAnIkSolutionAreRejected) {
  const auto& db = database();
  BaseTrajectoryParams p;
  EXPECT_FALSE(db.select(Side::kRight, Vec3(1.5, -0.2, 0.0), p)) << "out of reach";
  EXPECT_FALSE(db.select(Side::kRight, Vec3(-0.7, -0.2, 0.3), p)) << "behind the robot";
  EXPECT_FALSE(db.select(Side::kRight, Vec3(0.3, -0.2, 1.0), p)) << "far above";
  EXPECT_TRUE(db.select(Side::kRight, Vec3(0.5, -0.2, 0.0), p));
  EXPECT_TRUE(db.select(Side::kLeft, Vec3(0.5, 0.2, 0.0), p));
}

TEST(BaseTrajectories, BadFilesNameFileAndLine) {
  const std::string head = "name x\narm right\nunits deg\n";
  struct Case {
    std::string text, expect;
  };
  for (const Case& c : {
           Case{head + "point 0.5 1 2 3\n", "bad.bt:4: expected a duration and 7 joint values, got 4 numbers"},
           Case{head + "point -0.5 0 0 0 0 0 0 0\n", "bad.bt:4: segment duration"},
           Case{head + "point 0 0 0 0 0 0 0 0\n", "must be positive"},
           Case{head + "point 0.5 0 0 0 170 0 0 0\n", "bad.bt:4: right_arm_j3 = 170 deg is outside its limits"},
           Case{head + "point 0.5 0 0 0 x 0 0 0\n", "bad.bt:4: 'x' is not a number"},
           Case{head + "speed 3\n", "bad.bt:4: unknown key 'speed'"},
           Case{head + "point 0.1 0 0 0 60 0 0 0\n", "bad.bt:4: right_arm_j3 peaks at 900 deg/s in the segment to this point"},
           Case{head + "point 1 0 0 0 30 0 0 0\npoint 0.1 0 0 0 0 0 0 0\n", "bad.bt:5: right_arm_j3 peaks at 450"},
           Case{"name x\narm middle\n", "bad.bt:2: arm 'middle'"},
           Case{"arm right\npoint 0.5 0 0 0 0 0 0 0\n", "bad.bt: no 'name'"},
           Case{"name x\narm right\n", "no 'point' lines"},
           Case{"name x\narm right\npoint 0.5 0 0 0 0 0 0 0\nunits deg\n", "bad.bt:4: 'units' must come before"},
       }) {
    const std::string e = parse_error(c.text);
    EXPECT_NE(e.find(c.expect), std::string::npos) << "got: " << e << "\nexpected: " << c.expect;
  }
  EXPECT_THROW(BtDatabase(test::floka(), Params{}, "/nonexistent"), InputError);
}

TEST(BaseTrajectories, TheReadyPoseIsLoadedAndMirrored) {
  const auto& db = database();
  const VecX& right = db.ready(Side::kRight);
  const VecX& left = db.ready(Side::kLeft);
  ASSERT_EQ(right.size(), 7);
  EXPECT_NEAR(right[3], 20.0 * kPi / 180.0, 1e-12) << "assets/trajectories/ready.pose";
  const Vec3 a = db.chain(Side::kRight).fk(right).translation(), b = db.chain(Side::kLeft).fk(left).translation();
  EXPECT_NEAR(a.x(), b.x(), 1e-9);
  EXPECT_NEAR(a.y(), -b.y(), 1e-9);
  EXPECT_NEAR(a.z(), b.z(), 1e-9);
  const std::array<KinematicChain, 2> arms{db.chain(Side::kRight), db.chain(Side::kLeft)};
  const auto error = [&](const std::string& text) {
    try {
      parse_arm_pose(text, "bad.pose", arms);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("name r\narm right\npose 0 0 0\n").find("bad.pose:3: expected 7 joint values, got 3"),
            std::string::npos);
  EXPECT_NE(error("name r\narm right\npose 0 0 0 0 0 0 0\npose 0 0 0 0 0 0 0\n").find("bad.pose:4: a pose file holds one"),
            std::string::npos);
  EXPECT_NE(error("name r\narm right\npoint 0 0 0 0 0 0 0\n").find("bad.pose:3: unknown key 'point'"), std::string::npos);
}

TEST(BaseTrajectories, TheCommandAccumulatesTheDurations) {
  const auto& db = database();
  const BaseTrajectory& bt = db.all().front();
  const JointTrajectory t = bt.to_trajectory(db.chain(bt.arm), "right_arm");
  ASSERT_EQ(t.points.size(), bt.points.size());
  EXPECT_NEAR(t.points.back().time_from_start, bt.duration(), 1e-12);
  EXPECT_EQ(t.joints, db.chain(bt.arm).variable_names());
}

TEST(PositionIk, ValidationAcceptsReachableGoalsInFrontWithinTheLimits) {
  const auto& db = database();
  const auto& chain = db.chain(Side::kRight);
  Rng rng(3);
  int front = 0, accepted = 0;
  for (int k = 0; k < 400 && front < 100; ++k) {
    VecX q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) q[i] = rng.uniform(chain.lower()[i], chain.upper()[i]);
    const Vec3 goal = chain.fk(q).translation();  // reachable by construction
    if (goal.x() < 0.2 || goal.x() > 0.7 || goal.z() < -0.2) continue;  // the reach map's front region
    ++front;
    const auto s = db.select(Side::kRight, goal, BaseTrajectoryParams{});
    if (!s) continue;
    ++accepted;
    EXPECT_TRUE(chain.within_limits(s->ik_solution));
    EXPECT_LT((chain.fk(s->ik_solution).translation() - goal).norm(), BaseTrajectoryParams{}.ik_tolerance);
  }
  EXPECT_GE(front, 50);
  EXPECT_GE(accepted, front * 9 / 10) << "reachable goals in front pass the validation";
}

}  // namespace
}  // namespace hs

// The adaption's pieces: eq 7.5 against its closed form, the orientation strategies, the speed
// clamp, and a colliding command that is withheld.
#include "../model/model_fixture.hpp"

#include "hs/common/rng.hpp"
#include "hs/model/kdl_reference.hpp"
#include "hs/motion/adaption.hpp"
#include "hs/motion/arm_validity.hpp"

#include <gtest/gtest.h>
#include <kdl/chainiksolvervel_wdls.hpp>

namespace hs {
namespace {

const Params& params() {
  static const Params p;
  return p;
}

const KinematicChain& right_arm() {
  static const KinematicChain c =
      test::floka().chain(params().model.frames.torso_upper, params().model.frames.handover_right);
  return c;
}

VecX arm_q(std::initializer_list<double> deg) {
  VecX q(static_cast<Eigen::Index>(deg.size()));
  int i = 0;
  for (double d : deg) q[i++] = d * kPi / 180.0;
  return q;
}

TEST(Dls, MatchesTheClosedFormAndTheNormalEquations) {
  const auto& chain = right_arm();
  Iso3 tip;
  Mat6X j(6, chain.dof());
  chain.fk_jacobian(arm_q({20, -5, 10, 60, 80, 10, 0}), tip, j);
  Vec6 e;
  e << 0.03, -0.02, 0.05, 0.1, -0.05, 0.02;
  const double lambda = 0.1;
  // position only: J^T (J J^T + l^2 I)^-1 e == (J^T J + l^2 I)^-1 J^T e
  const auto jp = j.topRows<3>();
  const VecX a = dls_step(j, e, lambda, 0.0);
  const Eigen::MatrixXd n = jp.transpose() * jp + lambda * lambda * Eigen::MatrixXd::Identity(chain.dof(), chain.dof());
  const VecX b = n.ldlt().solve(jp.transpose() * e.head<3>());
  EXPECT_LT((a - b).norm(), 1e-10);
  // weighted 6-D task: the same identity on the weighted rows
  const double w = 0.3;
  Mat6X jw = j;
  jw.bottomRows<3>() *= w;
  Vec6 ew = e;
  ew.tail<3>() *= w;
  const Eigen::MatrixXd nw = jw.transpose() * jw + lambda * lambda * Eigen::MatrixXd::Identity(chain.dof(), chain.dof());
  EXPECT_LT((dls_step(j, e, lambda, w) - nw.ldlt().solve(jw.transpose() * ew)).norm(), 1e-10);
  // a small step moves the hand along the error, to first order
  const VecX q0 = arm_q({20, -5, 10, 60, 80, 10, 0});
  const Vec3 small(0.002, -0.001, 0.0015);
  Vec6 es;
  es << small, Vec3::Zero();
  const Vec3 moved = chain.fk(q0 + dls_step(j, es, 0.01, 0.0)).translation() - tip.translation();
  EXPECT_LT((moved - small).norm(), 0.1 * small.norm());
}

TEST(Dls, AgreesWithKdlsWeightedDampedLeastSquares) {
  const auto& chain = right_arm();
  const KDL::Chain kdl = kdl_chain(test::floka(), chain.root(), chain.tip());
  KDL::ChainIkSolverVel_wdls wdls(kdl);
  // KDL damps only when the smallest singular value falls below eps, scaled by how far below:
  // with eps far above every singular value it damps always, by lambda, like eq 7.5
  wdls.setLambda(0.1);
  wdls.setEps(1e9);
  Rng rng(5);
  for (int k = 0; k < 50; ++k) {
    VecX q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) q[i] = rng.uniform(chain.lower()[i], chain.upper()[i]);
    Vec6 e;
    for (int i = 0; i < 6; ++i) e[i] = rng.uniform(-0.1, 0.1);
    Iso3 tip;
    Mat6X j(6, chain.dof());
    chain.fk_jacobian(q, tip, j);
    KDL::JntArray out(kdl.getNrOfJoints());
    const KDL::Twist twist(KDL::Vector(e[0], e[1], e[2]), KDL::Vector(e[3], e[4], e[5]));
    ASSERT_GE(wdls.CartToJnt(to_kdl(q), twist, out), 0);
    VecX theirs(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) theirs[i] = out(static_cast<unsigned>(i));
    EXPECT_LT((dls_step(j, e, 0.1, 1.0) - theirs).norm(), 1e-8 * (1 + theirs.norm())) << "pose " << k;
  }
}

TEST(Dls, StaysBoundedAtTheStretchedArmSingularity) {
  const auto& chain = right_arm();
  Iso3 tip;
  Mat6X j(6, chain.dof());
  chain.fk_jacobian(VecX::Zero(chain.dof()), tip, j);  // arm straight down: elbow singular
  Vec6 e;
  e << 0.0, 0.0, -0.05, 0, 0, 0;  // further along the stretched arm: no joint can do it
  const VecX dq = dls_step(j, e, 0.1, 0.0);
  EXPECT_TRUE(dq.allFinite());
  EXPECT_LT(dq.cwiseAbs().maxCoeff(), 0.05 / 0.1) << "damping bounds the step by |e| / (2 lambda)";
}

TEST(Orientation, ErrorIsTheRotationVector) {
  const Mat3 a = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  const Mat3 b = Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized()).toRotationMatrix() * a;
  const Vec3 e = orientation_error(a, b);
  EXPECT_NEAR(e.norm(), 0.5, 1e-12);
  EXPECT_LT((e.normalized() - Vec3(1, 1, 0).normalized()).norm(), 1e-12);
  EXPECT_LT(orientation_error(a, a).norm(), 1e-12);
}

TEST(Orientation, KeepOrFaceAwayFromTheShoulder) {
  const auto& chain = right_arm();
  const Iso3 end = chain.fk(arm_q({13, 0, 0, 55, 90, 0, 0}));
  const Vec3 shoulder = chain.first_joint_position();
  EXPECT_NEAR(shoulder.y(), -0.18465, 1e-9);
  const Vec3 goal = end.translation() + Vec3(0.0, 0.25, 0.1);  // towards the robot's midline
  const Mat3 keep = adaption_orientation(AdaptionOrientation::kKeepBtEnd, end, shoulder, goal);
  EXPECT_LT((keep - end.linear()).norm(), 1e-12);
  const Mat3 away = adaption_orientation(AdaptionOrientation::kAwayFromShoulder, end, shoulder, goal);
  EXPECT_NEAR((away * away.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
  // the axis that pointed most along shoulder -> hand now points along shoulder -> goal
  const Vec3 to = (goal - shoulder).normalized();
  double best = 0;
  for (int k = 0; k < 3; ++k) best = std::max(best, std::abs(away.col(k).dot(to)));
  EXPECT_NEAR(best, 1.0, 1e-9);
  // and the turn is the smallest that does it: no more than the angle between the two directions
  const Vec3 from = (end.translation() - shoulder).normalized();
  const double turned = Eigen::AngleAxisd(away * end.linear().transpose()).angle();
  EXPECT_LE(turned, std::acos(std::clamp(from.dot(to), -1.0, 1.0)) + 0.5);
}

TEST(Orientation, UprightTurnsTheObjectAxisOntoTheVerticalTheShortestWay) {
  const auto& chain = right_arm();
  Iso3 end = chain.fk(arm_q({13, 0, 0, 55, 90, 0, 0}));
  const Vec3 shoulder = chain.first_joint_position(), goal = end.translation();
  for (const Vec3& vertical : {Vec3(Vec3::UnitZ()), Vec3(Vec3(0.3, 0.0, 1.0).normalized())}) {  // upright, pitched torso
    for (const double tilt : {0.2, 0.7, 2.6}) {  // 2.6 rad: nearly upside down, the nearer end turns up
      Iso3 e = end;
      e.linear() = Eigen::AngleAxisd(tilt, Vec3(1, 1, 0).normalized()).toRotationMatrix();
      const Mat3 up = adaption_orientation(AdaptionOrientation::kUpright, e, shoulder, goal, vertical);
      EXPECT_NEAR((up * up.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(std::abs(up.col(2).dot(vertical)), 1.0, 1e-12) << "the object's axis is vertical";
      const double off = std::acos(std::min(1.0, std::abs(e.linear().col(2).dot(vertical))));
      EXPECT_NEAR(Eigen::AngleAxisd(up * e.linear().transpose()).angle(), off, 1e-9) << "by the smallest turn";
    }
  }
}

TEST(Adaption, StepsTowardsTheGoalWithinTheSpeedClampAndTheLimits) {
  const RobotModel& model = test::floka();
  const auto& chain = right_arm();
  SelfCollisionChecker checker(model, params().model.collision);
  AdaptionParams p;
  const VecX q = arm_q({13, 0, 0, 55, 90, 0, 0});
  const Iso3 end = chain.fk(q);
  const Vec3 goal = end.translation() + Vec3(0.15, 0.05, 0.1);
  VecX robot = model.zero_state();
  chain.insert(q, robot);
  Adaption at(chain, "right_arm", checker);
  at.start(goal, q, end);
  const auto s = at.step(robot, p);
  ASSERT_TRUE(s.command);
  EXPECT_EQ(s.command->controller, "right_arm");
  ASSERT_EQ(s.command->points.size(), 1u);
  EXPECT_DOUBLE_EQ(s.command->points[0].time_from_start, p.command_duration);
  const VecX dq = s.target - q;
  const VecX limit = adaption_speed_limit(chain, p) / p.rate;
  for (int i = 0; i < dq.size(); ++i) EXPECT_LE(std::abs(dq[i]), limit[i] + 1e-12) << i;
  EXPECT_NEAR((dq.cwiseAbs().cwiseQuotient(limit)).maxCoeff(), 1.0, 1e-9) << "a far goal: the clamp binds";
  {
    // nothing to turn (keep_bt_end, the BT's own orientation): the reserve goes back to the position
    AdaptionParams keep = p;
    keep.orientation = AdaptionOrientation::kKeepBtEnd;
    Adaption a0(chain, "right_arm", checker);
    a0.start(goal, q, end);
    const auto s0 = a0.step(robot, keep);
    EXPECT_NEAR(((s0.target - q).cwiseAbs().cwiseQuotient(limit)).maxCoeff(), 1.0, 1e-9) << "all of the speed";
  }
  EXPECT_TRUE(chain.within_limits(s.target));
  EXPECT_LT((goal - chain.fk(s.target).translation()).norm(), (goal - end.translation()).norm()) << "closer";
  EXPECT_NEAR(s.position_error, 0.15 * std::sqrt(1 + 1.0 / 9 + 4.0 / 9), 1e-9);
  EXPECT_LT((at.reference() - s.target).norm(), 1e-15) << "the reference moved to the command";
  // many cycles: the reference converges onto the goal, every step within the clamp
  VecX prev = at.reference();
  for (int k = 0; k < 1500; ++k) {
    chain.insert(at.reference(), robot);  // an ideal arm on its reference
    const auto sk = at.step(robot, p);
    ASSERT_TRUE(sk.command);
    EXPECT_LE(((sk.target - prev).cwiseAbs() - limit).maxCoeff(), 1e-12);
    prev = sk.target;
  }
  EXPECT_LT((goal - chain.fk(at.reference()).translation()).norm(), 0.005);
  // the runtime velocity scale slows the motion down (below the clamp)
  AdaptionParams slow = p;
  slow.velocity_scale = 0.02;
  Adaption at2(chain, "right_arm", checker);
  at2.start(goal, q, end);
  chain.insert(q, robot);
  const auto s2 = at2.step(robot, slow);
  EXPECT_LT((s2.target - q).cwiseAbs().maxCoeff(), 0.5 * dq.cwiseAbs().maxCoeff());
}

TEST(Adaption, ThePositionComesFirstAndTheOrientationOnlyInWhatItLeavesFree) {
  // strict priority: the orientation goal (and the posture) act in the position's null space, so
  // the hand's step towards the goal is the same with or without them; with a weighted compromise
  // of the two goals (eq 7.5 on the stacked error) the orientation pulls the hand off its line
  const RobotModel& model = test::floka();
  const auto& chain = right_arm();
  SelfCollisionChecker checker(model, params().model.collision);
  const VecX q = arm_q({34, 6, 20, 50, 90, 0, 0});  // high_front's last point
  Iso3 end = chain.fk(q);
  const Vec3 goal = end.translation() + Vec3(0.006, 0.008, -0.004);  // near: the clamp leaves room
  end.linear() = end.linear() * Eigen::AngleAxisd(0.6, Vec3(0, 1, 1).normalized()).toRotationMatrix();  // an orientation to turn to
  VecX robot = model.zero_state();
  chain.insert(q, robot);
  AdaptionParams with, without;
  with.rotation_priority = 0.3;
  without.rotation_priority = 0.0;
  without.posture_gain = 0.0;
  with.joint_speed_limit = without.joint_speed_limit = 1.0;
  Adaption a(chain, "right_arm", checker), b(chain, "right_arm", checker);
  a.start(goal, q, end);
  b.start(goal, q, end);
  const auto sa = a.step(robot, with), sb = b.step(robot, without);
  ASSERT_TRUE(sa.command && sb.command);
  Iso3 tip;
  Mat6X j(6, chain.dof());
  chain.fk_jacobian(q, tip, j);
  const Vec3 hand_a = j.topRows<3>() * (sa.target - q), hand_b = j.topRows<3>() * (sb.target - q);
  EXPECT_GT(hand_b.norm(), 1e-4) << "the hand moves";
  EXPECT_LT((hand_a - hand_b).norm(), 1e-9 + 1e-6 * hand_b.norm()) << "the same hand step";
  EXPECT_GT((sa.target - sb.target).norm(), 1e-5) << "the orientation did act, in the null space";
  // the weighted compromise from the same state does move the hand differently
  Vec6 e;
  e.head<3>() = goal - tip.translation();
  e.tail<3>() = orientation_error(tip.linear(), end.linear());
  const double share = with.goal_damping / with.rate / with.command_duration;
  const VecX weighted = dls_step(j, share * e, with.damping, with.rotation_priority);
  const VecX position = dls_step(j, share * e, with.damping, 0.0);
  EXPECT_GT((j.topRows<3>() * weighted - j.topRows<3>() * position).norm(), 1e-3 * (j.topRows<3>() * position).norm());
}

TEST(Adaption, TurnsTheHandUprightAndStillReachesTheGoal) {
  // the BT ended with the grasp axis 22 degrees off the vertical, the goal 0.15 m away (the speed
  // clamp binds): upright, the hand arrives with its axis vertical; keeping the BT's orientation
  // it arrives as tilted as it left
  const RobotModel& model = test::floka();
  const auto& chain = right_arm();
  SelfCollisionChecker checker(model, params().model.collision);
  const VecX q = arm_q({13, 0, 0, 55, 90, 0, 0});
  const Iso3 end = chain.fk(q);
  const Vec3 goal = end.translation() + Vec3(0.1, 0.05, 0.1);
  const auto tilt = [&](const VecX& qq) { return std::acos(std::min(1.0, std::abs(chain.fk(qq).linear().col(2).z()))); };
  const auto run = [&](AdaptionOrientation orientation, int cycles) {
    AdaptionParams p;
    p.orientation = orientation;
    Adaption at(chain, "right_arm", checker);
    at.start(goal, q, end);
    VecX robot = model.zero_state();
    for (int k = 0; k < cycles; ++k) {
      chain.insert(at.reference(), robot);
      if (!at.step(robot, p).command) break;
    }
    return at.reference();
  };
  ASSERT_GT(tilt(q), 0.3);
  const VecX up = run(AdaptionOrientation::kUpright, 1000), keep = run(AdaptionOrientation::kKeepBtEnd, 1000);
  EXPECT_LT((goal - chain.fk(up).translation()).norm(), 0.005);
  EXPECT_LT((goal - chain.fk(keep).translation()).norm(), 0.005);
  EXPECT_LT(tilt(up), 0.05) << "upright at the goal";
  EXPECT_NEAR(tilt(keep), tilt(q), 0.02) << "the BT's orientation kept";
}

TEST(Adaption, ACommandInCollisionIsWithheldWithItsReason) {
  const RobotModel& model = test::floka();
  const auto& chain = right_arm();
  SelfCollisionChecker checker(model, params().model.collision);
  AdaptionParams p;
  p.joint_speed_limit = 3.0;  // big steps, to get into the torso quickly
  p.command_duration = 0.02;
  const VecX q = arm_q({30, 5, -40, 90, 0, 0, 0});  // the hand in front of the chest
  VecX robot = model.zero_state();
  chain.insert(q, robot);
  ASSERT_FALSE(checker.in_collision(robot)) << "the start must be free";
  const Iso3 here = chain.fk(q);
  Adaption at(chain, "right_arm", checker);
  at.start(here.translation() + Vec3(-0.4, 0.25, 0.0), q, here);  // a goal inside the torso
  bool withheld = false;
  for (int k = 0; k < 400 && !withheld; ++k) {
    const VecX before = at.reference();
    const auto s = at.step(robot, p);
    if (!s.command) {
      withheld = true;
      EXPECT_FALSE(s.collision.empty());
      VecX target = robot;
      chain.insert(s.target, target);
      EXPECT_TRUE(checker.in_collision(target)) << "withheld only when the target really collides";
      EXPECT_EQ(at.reference(), before) << "the reference holds at the last checked command";
      break;
    }
    VecX sent = robot;
    chain.insert(s.target, sent);
    EXPECT_FALSE(checker.in_collision(sent));
  }
  EXPECT_TRUE(withheld) << "a goal inside the torso must end in a withheld command";
}

// The velocity damper (keep_clear): near the body a step towards it is bent so that the gap
// shrinks no faster than share * (gap - clearance) — to first order — while a step away from it,
// or any step far from the body, passes unchanged.
TEST(Damper, BendsOnlyTheStepsThatCloseTheGapTooFast) {
  const RobotModel& model = test::floka();
  const auto& chain = right_arm();
  const CollisionParams cp = params().model.collision;
  const SelfCollisionChecker clearance(model, arm_pairs_only(model, moved_by(model, chain), cp));
  VecX robot = model.zero_state();
  const VecX q = arm_q({30, 5, -40, 90, 0, 0, 0});  // the hand in front of the chest
  const double share = 0.05, gap_clearance = 0.01, influence = 0.5;
  const GapConstraint c = gap_constraint(chain, clearance, robot, q, share, gap_clearance, influence);
  ASSERT_TRUE(c.active) << "within the influence distance";
  ASSERT_GT(c.gap, gap_clearance);
  const VecX towards = -0.02 * c.gradient.normalized();  // straight at the body
  double gap = 0;
  const VecX bent = keep_clear(chain, clearance, robot, q, towards, share, gap_clearance, influence, &gap);
  EXPECT_DOUBLE_EQ(gap, c.gap);
  EXPECT_NEAR(c.gradient.dot(bent), c.floor, 1e-12) << "exactly at the damper's bound";
  EXPECT_GT(c.gradient.dot(bent), c.gradient.dot(towards));
  // to first order the new gap: measured
  VecX moved = robot;
  chain.insert(q + bent, moved);
  EXPECT_GT(clearance.min_distance(moved), c.gap + c.floor - 2e-3);
  const VecX away = -towards;
  EXPECT_LT((keep_clear(chain, clearance, robot, q, away, share, gap_clearance, influence) - away).norm(), 1e-15);
  // beyond the influence distance nothing is bent
  EXPECT_LT((keep_clear(chain, clearance, robot, q, towards, share, gap_clearance, 0.5 * c.gap) - towards).norm(), 1e-15);
}

}  // namespace
}  // namespace hs

#include "model_fixture.hpp"

#include "hs/common/error.hpp"
#include "hs/model/collision.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hs {
namespace {

using test::floka;

VecX with_joints(std::initializer_list<std::pair<const char*, double>> values) {
  const RobotModel& m = floka();
  VecX q = m.zero_state();
  for (const auto& [name, v] : values) q[*m.variable_index(name)] = v;
  return q;
}

bool has_pair(const std::vector<LinkPair>& pairs, const std::string& a, const std::string& b) {
  for (const auto& [x, y] : pairs)
    if ((x == a && y == b) || (x == b && y == a)) return true;
  return false;
}

AttachedObject bottle(const RobotModel& m) {
  const Params p;
  const AttachedObject o = held_object(m, p.model.frames, p.object, Side::kRight);
  // the hand it sits in: the mount and every finger link, nothing of the arm
  EXPECT_EQ(o.link, m.require_link("handover_frame_right"));
  for (const char* name : {"handmount_right", "right_index_proximal", "right_thumb_distal"}) {
    const int l = m.require_link(name);
    EXPECT_NE(std::find(o.allowed_links.begin(), o.allowed_links.end(), l), o.allowed_links.end()) << name;
  }
  EXPECT_EQ(std::find(o.allowed_links.begin(), o.allowed_links.end(), m.require_link("right_forearm")),
            o.allowed_links.end());
  return o;
}

TEST(SelfCollision, FlokaZeroPoseIsFreeAndNoPairIsSkipped) {
  const SelfCollisionChecker checker(floka(), CollisionParams{});
  EXPECT_TRUE(checker.disabled_at_zero().empty());
  EXPECT_GT(checker.num_checked_pairs(), 300u);
  EXPECT_FALSE(checker.in_collision(floka().zero_state()));
  LinkPair closest;
  EXPECT_GT(checker.min_distance(floka().zero_state(), &closest), 0.001) << closest.first << ":" << closest.second;
}

TEST(SelfCollision, UpperArmPressedIntoTheTorso) {
  const SelfCollisionChecker checker(floka(), CollisionParams{});
  const VecX q = with_joints({{"right_arm_j1", deg_to_rad(-24)}});
  EXPECT_TRUE(checker.in_collision(q));
  EXPECT_TRUE(has_pair(checker.colliding_pairs(q), "torso_upper", "right_upper_arm"));
  EXPECT_EQ(checker.min_distance(q), 0.0);
}

TEST(SelfCollision, CrossedForearms) {
  const SelfCollisionChecker checker(floka(), CollisionParams{});
  // upper arms forward, humerus turned in, elbows at 90 deg: both forearms point to the midline
  const double in = deg_to_rad(-85);
  const VecX one = with_joints({{"right_arm_j0", kPi / 2}, {"right_arm_j2", in}, {"right_arm_j3", kPi / 2}});
  const VecX both = with_joints({{"right_arm_j0", kPi / 2}, {"right_arm_j2", in}, {"right_arm_j3", kPi / 2},
                                 {"left_arm_j0", kPi / 2}, {"left_arm_j2", in}, {"left_arm_j3", kPi / 2}});
  EXPECT_FALSE(checker.in_collision(one));
  const auto pairs = checker.colliding_pairs(both);
  ASSERT_FALSE(pairs.empty());
  bool right_left = false;
  for (const auto& [a, b] : pairs)
    right_left |= (a.starts_with("right") || a.ends_with("right")) != (b.starts_with("right") || b.ends_with("right"));
  EXPECT_TRUE(right_left);
}

TEST(SelfCollision, PaddingInflatesShapes) {
  CollisionParams thin;
  thin.padding = 0.0;
  thin.allow_colliding_at_zero = false;
  const SelfCollisionChecker exact(floka(), thin);
  const double gap = exact.min_distance(floka().zero_state());
  ASSERT_GT(gap, 0.0);
  CollisionParams padded = thin;
  padded.padding = gap / 2 + 0.001;
  EXPECT_TRUE(SelfCollisionChecker(floka(), padded).in_collision(floka().zero_state()));
  padded.padding = gap / 2 - 0.001;
  EXPECT_FALSE(SelfCollisionChecker(floka(), padded).in_collision(floka().zero_state()));
}

TEST(SelfCollision, AllowedPairsAreNotChecked) {
  CollisionParams p;
  p.allowed_pairs = {"torso_upper:right_upper_arm"};
  const SelfCollisionChecker checker(floka(), p);
  const VecX q = with_joints({{"right_arm_j1", deg_to_rad(-24)}});
  EXPECT_FALSE(has_pair(checker.colliding_pairs(q), "torso_upper", "right_upper_arm"));
  p.allowed_pairs = {"torso_upper-right_upper_arm"};
  EXPECT_THROW(SelfCollisionChecker checker_bad(floka(), p), InputError);
  p.allowed_pairs = {"torso_upper:nolink"};
  EXPECT_THROW(SelfCollisionChecker checker_bad(floka(), p), InputError);
}

TEST(SelfCollision, CarriedObjectIsCheckedAgainstTheBodyButNotTheHoldingHand) {
  const RobotModel& m = floka();
  SelfCollisionChecker checker(m, CollisionParams{});
  checker.attach(bottle(m));
  ASSERT_TRUE(checker.has_attached());
  const VecX hold = with_joints({{"right_hand_close", 1.0}, {"right_arm_j3", kPi / 2}});
  EXPECT_FALSE(checker.in_collision(hold)) << "fingers around the object are allowed";

  // random arm poses: attaching the object never removes a collision, and some poses collide only
  // because of the object (and then the object is named)
  const SelfCollisionChecker bare(m, CollisionParams{});
  const KinematicChain arm = m.chain("torso_upper", "handover_frame_right");
  std::mt19937 rng(5);
  int object_only = 0;
  for (int k = 0; k < 3000; ++k) {
    VecX q(7);
    for (int i = 0; i < 7; ++i) q[i] = std::uniform_real_distribution<double>(arm.lower()[i], arm.upper()[i])(rng);
    VecX full = m.zero_state();
    arm.insert(q, full);
    const bool without = bare.in_collision(full), with = checker.in_collision(full);
    EXPECT_TRUE(with || !without);
    if (with && !without) {
      ++object_only;
      bool named = false;
      for (const auto& [a, b] : checker.colliding_pairs(full)) named |= a == "object" || b == "object";
      EXPECT_TRUE(named);
    }
  }
  EXPECT_GT(object_only, 10);
  checker.detach();
  EXPECT_FALSE(checker.has_attached());
}

}  // namespace
}  // namespace hs

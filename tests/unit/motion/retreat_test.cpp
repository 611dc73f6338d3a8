// The retreat planner from many adaption end states, free and slightly in collision, with and
// without the carried bottle: every plan reaches the ready pose along segments this test re-checks
// itself; escapes, safe stops and determinism. Prints the planning-time figures.
#include "../model/model_fixture.hpp"

#include "hs/model/collision.hpp"
#include "hs/motion/retreat.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <sstream>

namespace hs {
namespace {

using test::floka;

// The ready pose of the right arm (assets/trajectories/ready.pose: j3 = 20 deg).
VecX ready_pose() {
  VecX q = VecX::Zero(7);
  q[3] = 0.35;
  return q;
}

// The right arm with its own checker and planner; `carrying` attaches the bottle and closes the hand.
struct Arm {
  explicit Arm(bool carrying)
      : chain(floka().chain(params.model.frames.torso_upper, params.model.frames.handover_right)),
        checker(floka(), params.model.collision),
        planner(chain, "right_arm", checker),
        robot(floka().zero_state()) {
    if (carrying) {
      checker.attach(held_object(floka(), params.model.frames, params.object, Side::kRight));
      robot[*floka().variable_index("right_hand_close")] = 1.0;
    }
  }

  // Independent of the planner's own checks: the state inserted into the robot, the limits, FCL.
  bool valid(const VecX& q) const {
    if (!chain.within_limits(q)) return false;
    VecX full = robot;
    chain.insert(q, full);
    return !checker.in_collision(full);
  }
  // Both ends and the states in between at most `resolution` apart (every joint).
  bool segment_valid(const VecX& a, const VecX& b, double resolution) const {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / resolution)));
    for (int i = 0; i <= n; ++i)
      if (!valid(a + (b - a) * (static_cast<double>(i) / n))) return false;
    return true;
  }
  VecX with_arm(const VecX& q) const {
    VecX full = robot;
    chain.insert(q, full);
    return full;
  }

  Params params;
  KinematicChain chain;
  SelfCollisionChecker checker;
  RetreatPlanner planner;
  VecX robot;  ///< the whole robot; the arm's part is replaced per start
};

Arm& bare_arm() {
  static Arm arm(false);
  return arm;
}
Arm& carrying_arm() {
  static Arm arm(true);
  return arm;
}

// An adaption end state: where the arm is when the retreat starts, and what the adaption recorded.
struct Start {
  VecX q;
  std::vector<VecX> recorded;  ///< the adaption's commands, oldest first (may be empty)
  bool colliding = false;
};

// Joint ranges of plausible reaches (thesis 7.2: the hand in front, elbow bent, the wrist turned
// towards the human), inside the URDF limits; and of high reaches with the upper arm raised beside
// the head, from where the straight line down to the ready pose often sweeps through the body.
constexpr double kReachLow[7] = {-0.2, -0.3, -1.0, 0.2, -0.3, -0.8, -0.8};
constexpr double kReachHigh[7] = {2.2, 0.8, 1.0, 2.0, 2.4, 0.8, 0.8};
constexpr double kHighReachLow[7] = {1.9, -0.35, -1.4, 0.0, -0.3, -1.0, -1.0};
constexpr double kHighReachHigh[7] = {2.8, -0.1, 1.4, 1.2, 3.0, 1.0, 1.0};

// Seeded adaption end states: valid reach states (one in eight a high reach) with the hand in front
// of the robot; one in four is then moved along a random joint-space direction until it just enters
// collision (bisection to the boundary), then 1-3 % of that distance deeper, as sensor noise leaves
// the arm. Half of those come with the recorded adaption path that led there (0.02 rad apart).
std::vector<Start> make_starts(const Arm& arm, int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal;
  std::vector<Start> out;
  while (static_cast<int>(out.size()) < count) {
    const bool high = unit(rng) < 0.125;
    VecX q0(7);
    for (int i = 0; i < 7; ++i) {
      const double lo = high ? kHighReachLow[i] : kReachLow[i], hi = high ? kHighReachHigh[i] : kReachHigh[i];
      q0[i] = lo + (hi - lo) * unit(rng);
    }
    if (!arm.chain.within_limits(q0) || arm.chain.fk(q0).translation().x() < 0.2 || !arm.valid(q0)) continue;
    if (unit(rng) >= 0.25) {
      out.push_back({q0, {}, false});
      continue;
    }
    // random directions until one enters collision inside the limits (marching out 0.02 rad at a
    // time), then bisection to the boundary
    for (int attempt = 0; attempt < 50; ++attempt) {
      VecX d(7);
      for (int i = 0; i < 7; ++i) d[i] = normal(rng);
      d /= d.cwiseAbs().maxCoeff();
      double lo = 0, hi = -1;
      for (double t = 0.02; t <= 1.5; t += 0.02) {
        if (!arm.chain.within_limits(q0 + t * d)) break;
        if (!arm.valid(q0 + t * d)) {
          hi = t;
          break;
        }
        lo = t;
      }
      if (hi < 0) continue;
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        (arm.valid(q0 + mid * d) ? lo : hi) = mid;
      }
      const double t = hi * (1.0 + 0.01 + 0.02 * unit(rng));
      Start s{q0 + t * d, {}, true};
      if (!arm.chain.within_limits(s.q) || arm.valid(s.q)) continue;
      if (unit(rng) < 0.5)
        for (double r = 0; r < t; r += 0.02) s.recorded.push_back(q0 + r * d);
      out.push_back(std::move(s));
      break;
    }
  }
  return out;
}

bool same_path(const std::vector<VecX>& a, const std::vector<VecX>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k] != b[k]) return false;
  return true;
}

// What the many-starts tests tally.
struct Figures {
  std::vector<double> wall;
  int planned = 0, at_ready = 0, safe_stops = 0;
  int escapes_along_path = 0, escapes_by_search = 0;
  int straight = 0, planner = 0;
  std::size_t most_planner_states = 0;  ///< longest planned path (states after the escape)
  double longest_trajectory_s = 0;

  std::string str() const {
    std::vector<double> w = wall;
    std::sort(w.begin(), w.end());
    std::ostringstream s;
    s << w.size() << " starts: " << planned << " planned, " << at_ready << " at ready, " << safe_stops
      << " safe stops; escapes " << escapes_along_path << " along the adaption path, " << escapes_by_search
      << " by search; " << straight << " straight line, " << planner << " RRTConnect; planning time median "
      << (w.empty() ? 0.0 : 1e3 * w[w.size() / 2]) << " ms, max " << (w.empty() ? 0.0 : 1e3 * w.back())
      << " ms; at most " << most_planner_states << " states after the escape; longest trajectory "
      << longest_trajectory_s << " s";
    return s.str();
  }
};

// Every property of a plan from `start` the retreat promises, checked independently.
void check_plan(const Arm& arm, const Start& start, const VecX& ready, const RetreatParams& p, const RetreatPlan& plan,
                const std::string& what, Figures& figures) {
  figures.wall.push_back(plan.planning_wall_s);
  if (plan.status == RetreatPlan::Status::kSafeStop) {
    ++figures.safe_stops;
    ADD_FAILURE() << what << ": safe stop: " << plan.reason;
    return;
  }
  if (plan.status == RetreatPlan::Status::kAtReady) {
    ++figures.at_ready;
    return;
  }
  ++figures.planned;
  const auto& path = plan.path;
  ASSERT_GE(path.size(), 2u) << what;
  EXPECT_EQ(path.front(), start.q) << what;
  EXPECT_EQ(path.back(), ready) << what << ": ends exactly in the ready pose";
  const auto e = static_cast<std::size_t>(plan.escape_states);
  ASSERT_LT(e, path.size()) << what;
  if (start.colliding) {
    EXPECT_GE(e, 1u) << what;
    const auto& r = start.recorded;
    ++(std::find(r.begin(), r.end(), path[1]) != r.end() ? figures.escapes_along_path : figures.escapes_by_search);
  } else {
    EXPECT_EQ(e, 0u) << what;
  }
  for (std::size_t k = 0; k < e; ++k) EXPECT_FALSE(arm.valid(path[k])) << what << ": escape state " << k;
  for (std::size_t k = 0; k <= e; ++k)
    EXPECT_LE((path[k] - start.q).cwiseAbs().maxCoeff(), p.escape_radius + 1e-12) << what << ": escape " << k;
  for (std::size_t k = e; k < path.size(); ++k) EXPECT_TRUE(arm.valid(path[k])) << what << ": state " << k;
  for (std::size_t k = e + 1; k < path.size(); ++k)
    EXPECT_TRUE(arm.segment_valid(path[k - 1], path[k], p.resolution)) << what << ": segment " << k;
  (path.size() - e == 2 ? figures.straight : figures.planner) += 1;
  figures.most_planner_states = std::max(figures.most_planner_states, path.size() - e);
  EXPECT_EQ(plan.reason.find("RRTConnect") != std::string::npos, path.size() - e > 2) << what << ": " << plan.reason;

  // the trajectory: one point per state after the start, at rest at each, the rest-to-rest cubic's
  // peak (1.5 x mean) within min(speed, URDF limit) per joint
  const auto& t = plan.trajectory;
  EXPECT_EQ(t.controller, "right_arm");
  EXPECT_EQ(t.joints, arm.chain.variable_names());
  ASSERT_EQ(t.points.size(), path.size() - 1) << what;
  double before = 0;
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const TrajectoryPoint& tp = t.points[k];
    EXPECT_EQ(tp.positions, path[k + 1]);
    EXPECT_TRUE(tp.velocities.size() == 7 && tp.velocities.isZero());
    const double dt = tp.time_from_start - before;
    before = tp.time_from_start;
    EXPECT_GE(dt, 0.05 - 1e-12) << what;
    for (int i = 0; i < 7; ++i) {
      const double limit = std::min(p.speed, arm.chain.max_velocity()[i]);
      EXPECT_LE(1.5 * std::abs(path[k + 1][i] - path[k][i]) / dt, limit + 1e-9) << what << ": joint " << i;
    }
  }
  figures.longest_trajectory_s = std::max(figures.longest_trajectory_s, before);
}

TEST(Retreat, ReadyPoseIsValidWithAndWithoutTheBottle) {
  EXPECT_TRUE(bare_arm().valid(ready_pose()));
  EXPECT_TRUE(carrying_arm().valid(ready_pose()));
  EXPECT_TRUE(bare_arm().planner.valid(bare_arm().robot, ready_pose()));
  EXPECT_EQ(to_string(RetreatPlan::Status::kAtReady), "at_ready");
  EXPECT_EQ(to_string(RetreatPlan::Status::kPlanned), "planned");
  EXPECT_EQ(to_string(RetreatPlan::Status::kSafeStop), "safe_stop");
}

TEST(Retreat, FromManyAdaptionEndStatesEveryPlanReachesTheReadyPose) {
  const RetreatParams p;
  for (const bool carrying : {false, true}) {
    const Arm& arm = carrying ? carrying_arm() : bare_arm();
    const auto starts = make_starts(arm, carrying ? 50 : 200, carrying ? 29u : 17u);
    Figures figures;
    int colliding = 0;
    for (std::size_t n = 0; n < starts.size(); ++n) {
      const Start& s = starts[n];
      colliding += s.colliding;
      const RetreatPlan plan = arm.planner.plan(arm.with_arm(s.q), ready_pose(), s.recorded, p);
      check_plan(arm, s, ready_pose(), p, plan, (carrying ? "bottle start " : "start ") + std::to_string(n), figures);
    }
    EXPECT_EQ(figures.safe_stops, 0);
    EXPECT_EQ(figures.planned + figures.at_ready, static_cast<int>(starts.size()));
    EXPECT_GE(colliding, static_cast<int>(starts.size()) / 8) << "enough starts in collision";
    EXPECT_EQ(figures.escapes_along_path + figures.escapes_by_search, colliding);
    EXPECT_GT(figures.escapes_along_path, 0);
    EXPECT_GT(figures.escapes_by_search, 0);
    const std::string label = carrying ? "with_bottle" : "bare";
    std::cout << "[ retreat  ] " << label << ": " << figures.str() << "\n";
    RecordProperty(label, figures.str());
  }
}

// The right arm at the ready pose pressed into the torso (j1 towards its lower limit): the boundary
// of the collision along j1 by bisection.
double torso_contact_j1(const Arm& arm) {
  double lo = arm.chain.lower()[1], hi = 0.0;  // lo collides, hi is free
  VecX q = ready_pose();
  q[1] = lo;
  EXPECT_FALSE(arm.valid(q));
  for (int k = 0; k < 40; ++k) {
    q[1] = 0.5 * (lo + hi);
    (arm.valid(q) ? hi : lo) = q[1];
  }
  return hi;
}

TEST(Retreat, CollidingStartEscapesBackAlongTheRecordedPath) {
  const Arm& arm = bare_arm();
  RetreatParams p;
  const double contact = torso_contact_j1(arm);
  ASSERT_GT(contact, arm.chain.lower()[1] + 0.03);
  // the adaption pushed j1 down 0.01 rad per command; noise left the arm 0.025 rad into the torso
  VecX start = ready_pose();
  start[1] = contact - 0.025;
  std::vector<VecX> recorded;
  for (double j1 = 0.0; j1 > start[1] + 0.005; j1 -= 0.01) {
    recorded.push_back(ready_pose());
    recorded.back()[1] = j1;
  }
  ASSERT_FALSE(arm.valid(start));
  VecX robot = arm.with_arm(start);
  bool torso_pair = false;
  for (const auto& [a, b] : arm.checker.colliding_pairs(robot)) torso_pair |= a == "torso_upper" || b == "torso_upper";
  EXPECT_TRUE(torso_pair);

  const RetreatPlan plan = arm.planner.plan(robot, ready_pose(), recorded, p);
  ASSERT_EQ(plan.status, RetreatPlan::Status::kPlanned) << plan.reason;
  EXPECT_NE(plan.reason.find("adaption path"), std::string::npos) << plan.reason;
  // start, the two or three recorded states still in the torso, then the first free recorded one
  ASSERT_GE(plan.escape_states, 3);
  EXPECT_LE(plan.escape_states, 4);
  const auto e = static_cast<std::size_t>(plan.escape_states);
  EXPECT_EQ(plan.path[0], start);
  std::ptrdiff_t previous = static_cast<std::ptrdiff_t>(recorded.size());
  for (std::size_t k = 1; k <= e; ++k) {
    const auto it = std::find(recorded.begin(), recorded.end(), plan.path[k]);
    ASSERT_NE(it, recorded.end()) << "escape state " << k << " is a recorded one";
    EXPECT_EQ(it - recorded.begin(), previous - 1) << "walked back one recorded state at a time";
    previous = it - recorded.begin();
  }
  EXPECT_FALSE(arm.valid(plan.path[e - 1]));
  EXPECT_TRUE(arm.valid(plan.path[e]));
  EXPECT_GE(plan.path[e][1], contact) << "the first free recorded state is past the contact";
  EXPECT_LT(plan.path[e][1], contact + 0.01 + 1e-12);
  EXPECT_EQ(plan.path.back(), ready_pose());
  Figures figures;
  check_plan(arm, {start, recorded, true}, ready_pose(), p, plan, "torso", figures);
  EXPECT_EQ(figures.escapes_along_path, 1);

  // without the recorded path: the nearest free state, one search step (resolution) past the contact
  const RetreatPlan searched = arm.planner.plan(robot, ready_pose(), {}, p);
  ASSERT_EQ(searched.status, RetreatPlan::Status::kPlanned) << searched.reason;
  EXPECT_EQ(searched.escape_states, 1);
  EXPECT_NE(searched.reason.find("nearest free state"), std::string::npos) << searched.reason;
  const double moved = (searched.path[1] - start).cwiseAbs().maxCoeff();
  EXPECT_GE(moved, 0.025 - p.resolution);
  EXPECT_LE(moved, 0.025 + p.resolution);
  check_plan(arm, {start, {}, true}, ready_pose(), p, searched, "torso, searched", figures);
  EXPECT_EQ(figures.escapes_by_search, 1);
}

TEST(Retreat, DeepCollisionWithoutEscapeIsASafeStopNamingThePair) {
  const Arm& arm = bare_arm();
  RetreatParams p;
  p.escape_radius = 0.0;
  VecX start = ready_pose();
  start[1] = arm.chain.lower()[1];  // the upper arm deep in the torso
  const RetreatPlan plan = arm.planner.plan(arm.with_arm(start), ready_pose(), {}, p);
  EXPECT_EQ(plan.status, RetreatPlan::Status::kSafeStop);
  EXPECT_NE(plan.reason.find("torso_upper:right_upper_arm"), std::string::npos) << plan.reason;
  EXPECT_NE(plan.reason.find("escape_radius"), std::string::npos) << plan.reason;
  EXPECT_TRUE(plan.trajectory.points.empty());
  ASSERT_EQ(plan.path.size(), 1u);
  EXPECT_EQ(plan.path[0], start);
  EXPECT_EQ(plan.escape_states, 0);
}

TEST(Retreat, ReadyPoseInCollisionIsASafeStop) {
  const Arm& arm = bare_arm();
  VecX bad_ready = ready_pose();
  bad_ready[1] = arm.chain.lower()[1];
  ASSERT_FALSE(arm.valid(bad_ready));
  VecX start = ready_pose();
  start[0] = 0.5;
  start[3] = 1.2;
  ASSERT_TRUE(arm.valid(start));
  const RetreatPlan plan = arm.planner.plan(arm.with_arm(start), bad_ready, {}, RetreatParams{});
  EXPECT_EQ(plan.status, RetreatPlan::Status::kSafeStop);
  EXPECT_NE(plan.reason.find("ready pose is in collision"), std::string::npos) << plan.reason;
  EXPECT_TRUE(plan.trajectory.points.empty());
  EXPECT_EQ(plan.path.size(), 1u);
}

TEST(Retreat, StartAtTheReadyPoseNeedsNothing) {
  const Arm& arm = bare_arm();
  const RetreatParams p;
  const VecX start = ready_pose() + VecX::Constant(7, 0.9 * p.ready_tolerance);
  const RetreatPlan plan = arm.planner.plan(arm.with_arm(start), ready_pose(), {}, p);
  EXPECT_EQ(plan.status, RetreatPlan::Status::kAtReady);
  ASSERT_EQ(plan.path.size(), 1u);
  EXPECT_EQ(plan.path[0], start);
  EXPECT_TRUE(plan.trajectory.points.empty());
  // just outside the tolerance: a (short, straight) retreat
  const VecX near = ready_pose() + VecX::Constant(7, 1.5 * p.ready_tolerance);
  const RetreatPlan moved = arm.planner.plan(arm.with_arm(near), ready_pose(), {}, p);
  EXPECT_EQ(moved.status, RetreatPlan::Status::kPlanned) << moved.reason;
  EXPECT_EQ(moved.path.size(), 2u);
  ASSERT_EQ(moved.trajectory.points.size(), 1u);
  // rest to rest: 1.5 x the largest change over the speed (above the 0.05 s minimum here)
  EXPECT_NEAR(moved.trajectory.points[0].time_from_start, std::max(0.05, 1.5 * 1.5 * p.ready_tolerance / p.speed), 1e-12);
}

TEST(Retreat, TheSamePlanTwiceIsIdentical) {
  const Arm& arm = bare_arm();
  const RetreatParams p;
  // the first starts of the random set that need the planner, and that need the escape search
  std::vector<Start> cases;
  bool have_planner = false, have_search = false;
  for (const Start& s : make_starts(arm, 200, 99)) {
    const bool blocked = !s.colliding && !arm.segment_valid(s.q, ready_pose(), p.resolution);
    if ((blocked && !have_planner) || (s.colliding && s.recorded.empty() && !have_search)) cases.push_back(s);
    have_planner |= blocked;
    have_search |= s.colliding && s.recorded.empty();
  }
  ASSERT_TRUE(have_planner && have_search);
  const RetreatPlanner other(arm.chain, "right_arm", bare_arm().checker);
  for (const Start& s : cases) {
    const RetreatPlan a = arm.planner.plan(arm.with_arm(s.q), ready_pose(), s.recorded, p);
    const RetreatPlan b = arm.planner.plan(arm.with_arm(s.q), ready_pose(), s.recorded, p);
    const RetreatPlan c = other.plan(arm.with_arm(s.q), ready_pose(), s.recorded, p);
    ASSERT_EQ(a.status, RetreatPlan::Status::kPlanned) << a.reason;
    EXPECT_TRUE(same_path(a.path, b.path));
    EXPECT_TRUE(same_path(a.path, c.path));
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.escape_states, c.escape_states);
    ASSERT_EQ(a.trajectory.points.size(), c.trajectory.points.size());
    for (std::size_t k = 0; k < a.trajectory.points.size(); ++k)
      EXPECT_EQ(a.trajectory.points[k].time_from_start, c.trajectory.points[k].time_from_start);
  }
}

}  // namespace
}  // namespace hs

// The handover state machine on scripted inputs: the phase sequence of each HType, the in-motion
// shortcut, regrasp, timeouts and recovery, the emergency stop from every state, and a way out of
// every state.
#include "hs/behavior/behavior.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <set>

namespace hs {
namespace {

constexpr double kDt = 0.01;

/// Steps a behaviour with inputs a script edits at each tick.
struct Driver {
  BehaviorParams params;
  HandoverBehavior behavior{params};
  BehaviorInputs in;
  BehaviorDecision last;
  int readiness = 0, monitoring_starts = 0, retreat_starts = 0;

  explicit Driver(BehaviorParams p = {}) : params(p), behavior(p) { in.arm_at_ready = true; }
  BehaviorDecision tick() {
    in.now += kDt;
    last = behavior.step(in);
    readiness += last.readiness_motion;
    monitoring_starts += last.start_monitoring;
    retreat_starts += last.start_retreat;
    in.operator_start = in.emergency_stop = in.emergency_release = false;  // one-shot buttons
    return last;
  }
  /// Ticks until the phase is `phase` (at most `limit` seconds); false when it never came.
  bool until(HandoverPhase phase, double limit = 60.0) {
    for (double t = 0; t < limit; t += kDt)
      if (tick().phase == phase) return true;
    return false;
  }
  HandoverPhase phase() const { return behavior.phase(); }
};

/// A person walks up to 0.9 m, reaches out; the reach runs its BT and adapts.
void approach_and_reach(Driver& d) {
  d.in.person_distance = 4.0;
  d.in.person_bearing = 0.2;
  d.in.face_height = 1.5;
  d.tick();
  ASSERT_EQ(d.phase(), HandoverPhase::kIdle);
  d.in.person_distance = 2.5;
  ASSERT_TRUE(d.until(HandoverPhase::kApproach, 0.1));
  d.in.person_distance = 1.0;
  d.in.person_engaged = true;
  ASSERT_TRUE(d.until(HandoverPhase::kBaseReach, 0.1));
  d.in.onset = true;
  d.in.static_otp = true;
  d.tick();
  d.in.reach_base = true;
  d.in.arm_at_ready = false;
  for (int i = 0; i < 50; ++i) d.tick();
  d.in.reach_base = false;
  d.in.reach_adapting = true;
  ASSERT_TRUE(d.until(HandoverPhase::kAdapt, 0.1));
}

/// Brings a fresh driver into `phase` by a normal course of events.
void drive_to(Driver& d, HandoverPhase phase) {
  if (phase == HandoverPhase::kIdle) return;
  if (phase == HandoverPhase::kApproach) {
    d.in.person_distance = 2.0;
    ASSERT_TRUE(d.until(phase, 0.1));
    return;
  }
  if (phase == HandoverPhase::kBaseReach) {
    d.in.person_distance = 1.0;
    d.in.person_engaged = true;
    ASSERT_TRUE(d.until(phase, 0.1));
    return;
  }
  approach_and_reach(d);
  if (phase == HandoverPhase::kAdapt) return;
  d.in.trigger = TransitionCause::kVisual;
  ASSERT_TRUE(d.until(HandoverPhase::kTransfer, 0.1));
  d.in.trigger.reset();
  if (phase == HandoverPhase::kTransfer) return;
  d.in.released = true;
  ASSERT_TRUE(d.until(HandoverPhase::kRetreat, 0.1));
  d.in.released = false;
  d.in.reach_adapting = false;
  if (phase == HandoverPhase::kRetreat) return;
  if (phase == HandoverPhase::kHeld) {
    d.in.retreat_safe_stop = true;
    d.in.retreat_reason = "no path";
    ASSERT_TRUE(d.until(phase, 0.1));
    d.in.retreat_safe_stop = false;
    return;
  }
  if (phase == HandoverPhase::kStopped) {
    d.in.emergency_stop = true;
    d.tick();
    ASSERT_EQ(d.phase(), phase);
  }
}

TEST(Behavior, RobotGivesOnTheHumansInitiative) {
  Driver d;
  d.in.robot_carries = true;
  approach_and_reach(d);
  EXPECT_EQ(d.readiness, 1) << "one readiness motion at the end of the approach";
  EXPECT_EQ(d.monitoring_starts, 1);
  EXPECT_TRUE(d.last.monitor);
  EXPECT_TRUE(d.last.track_hands);
  EXPECT_EQ(d.last.gaze_role, GazeRole::kGiver);
  d.in.trigger = TransitionCause::kForce;
  d.tick();
  ASSERT_EQ(d.phase(), HandoverPhase::kTransfer);
  EXPECT_EQ(d.last.gaze_phase, GazePhase::kTransfer);
  d.in.trigger.reset();
  d.in.released = true;
  d.tick();
  ASSERT_EQ(d.phase(), HandoverPhase::kRetreat);
  EXPECT_TRUE(d.last.start_retreat);
  d.in.released = false;
  d.in.robot_carries = false;
  d.tick();
  EXPECT_FALSE(d.last.start_retreat) << "the retreat is started once";
  d.in.arm_at_ready = true;
  d.tick();
  EXPECT_EQ(d.phase(), HandoverPhase::kIdle);
  EXPECT_EQ(d.retreat_starts, 1);
  EXPECT_EQ(d.behavior.completed(), 1);
  for (int i = 0; i < 200; ++i) d.tick();
  EXPECT_EQ(d.phase(), HandoverPhase::kIdle) << "the same person is not approached again at once";
  d.in.person_distance = 5.0;  // they leave
  d.tick();
  d.in.person_distance = 2.5;  // and come back
  d.tick();
  EXPECT_EQ(d.phase(), HandoverPhase::kApproach);

  const std::vector<HandoverPhase> expected{HandoverPhase::kApproach, HandoverPhase::kBaseReach, HandoverPhase::kAdapt,
                                            HandoverPhase::kTransfer, HandoverPhase::kRetreat, HandoverPhase::kIdle};
  const auto& tr = d.behavior.transitions();
  ASSERT_EQ(tr.size(), expected.size() + 1) << "and the approach of the person coming back";
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(tr[i].to, expected[i]) << i;
  EXPECT_EQ(tr[3].cause, TransitionCause::kForce);
  EXPECT_EQ(tr[4].cause, TransitionCause::kReleased);
  for (std::size_t i = 1; i < tr.size(); ++i) EXPECT_GE(tr[i].t, tr[i - 1].t);
}

TEST(Behavior, HumanInitiativeWaitsForTheOnsetRobotInitiativeReachesProactively) {
  for (const auto initiative : {BehaviorInitiative::kHuman, BehaviorInitiative::kRobot}) {
    BehaviorParams p;
    p.initiative = initiative;
    Driver d(p);
    drive_to(d, HandoverPhase::kBaseReach);
    d.in.static_otp = true;
    for (int i = 0; i < 100; ++i) d.tick();
    EXPECT_EQ(d.last.reach, initiative == BehaviorInitiative::kRobot) << to_string(d.phase());
    EXPECT_EQ(d.last.proactive, initiative == BehaviorInitiative::kRobot);
    d.in.onset = true;
    d.tick();
    EXPECT_TRUE(d.last.reach) << "the onset starts the reach in both";
  }
}

TEST(Behavior, TheOperatorStartsAHandoverAndTheReachWithoutAPerson) {
  Driver d;
  d.in.operator_start = true;
  d.tick();
  ASSERT_EQ(d.phase(), HandoverPhase::kBaseReach);
  EXPECT_EQ(d.behavior.transitions().back().cause, TransitionCause::kOperator);
  EXPECT_EQ(d.readiness, 0) << "no readiness motion without an approach";
  d.in.static_otp = true;
  d.tick();
  EXPECT_TRUE(d.last.reach);
  EXPECT_TRUE(d.last.proactive);
}

TEST(Behavior, InMotionTriggerGoesStraightToTheTransfer) {
  Driver d;
  drive_to(d, HandoverPhase::kBaseReach);
  d.in.onset = true;
  d.in.reach_base = true;
  d.tick();
  d.in.trigger = TransitionCause::kForce;
  d.tick();
  EXPECT_EQ(d.phase(), HandoverPhase::kTransfer);
  EXPECT_EQ(d.behavior.transitions().back().from, HandoverPhase::kBaseReach);
}

TEST(Behavior, RegraspGoesBackToTheAdaptionThenGivesUp) {
  BehaviorParams p;
  p.max_regrasps = 2;
  Driver d(p);
  approach_and_reach(d);
  const int starts = d.monitoring_starts;
  for (int k = 0; k < 3; ++k) {
    d.in.trigger = TransitionCause::kVisual;
    ASSERT_TRUE(d.until(HandoverPhase::kTransfer, 0.1));
    d.in.trigger.reset();
    d.tick();
    EXPECT_FALSE(d.last.reach) << "the arm holds while the hand closes";
    d.in.regrasp = true;
    d.tick();
    d.in.regrasp = false;
    if (k < 2) {
      EXPECT_EQ(d.phase(), HandoverPhase::kAdapt) << "regrasp " << k;
      EXPECT_TRUE(d.last.reach) << "the adaption goes on without a new BT";
    }
  }
  EXPECT_EQ(d.phase(), HandoverPhase::kRetreat);
  EXPECT_EQ(d.behavior.transitions().back().detail, "gave up");
  EXPECT_EQ(d.monitoring_starts, starts) << "the transfer logic re-arms itself on a regrasp";
}

TEST(Behavior, EmergencyStopFromEveryStateHoldsAndReleasesSafely) {
  for (int s = 0; s < kHandoverPhaseCount; ++s) {
    const auto phase = static_cast<HandoverPhase>(s);
    Driver d;
    drive_to(d, phase);
    ASSERT_EQ(d.phase(), phase);
    d.in.emergency_stop = true;
    d.tick();
    EXPECT_EQ(d.phase(), HandoverPhase::kStopped) << to_string(phase);
    EXPECT_TRUE(d.last.hold);
    EXPECT_FALSE(d.last.reach);
    EXPECT_FALSE(d.last.monitor) << "no trigger can open the hand while stopped";
    EXPECT_FALSE(d.last.start_retreat);
    // nothing but the release leaves it
    d.in.trigger = TransitionCause::kForce;
    d.in.released = d.in.verified = d.in.regrasp = true;
    d.in.operator_start = true;
    for (int i = 0; i < 3000; ++i) d.tick();
    EXPECT_EQ(d.phase(), HandoverPhase::kStopped) << to_string(phase);
    d.in.trigger.reset();
    d.in.released = d.in.verified = d.in.regrasp = false;
    d.in.emergency_release = true;
    d.tick();
    const auto expected = d.in.arm_at_ready ? HandoverPhase::kIdle : HandoverPhase::kRetreat;
    EXPECT_EQ(d.phase(), expected) << to_string(phase);
    EXPECT_EQ(d.last.start_retreat, expected == HandoverPhase::kRetreat);
  }
}

TEST(Behavior, EveryStateHasAWayOut) {
  // from each state, the state's own exits without operator help: timeouts and the modules' reports
  std::set<HandoverPhase> visited;
  for (int s = 0; s < kHandoverPhaseCount; ++s) {
    const auto phase = static_cast<HandoverPhase>(s);
    Driver d;
    drive_to(d, phase);
    visited.insert(d.phase());
    // the world goes quiet: nobody there, no reports
    d.in.person_distance.reset();
    d.in.onset = d.in.reach_base = d.in.reach_adapting = false;
    if (phase == HandoverPhase::kStopped) d.in.emergency_release = true;
    if (phase == HandoverPhase::kHeld) d.in.operator_start = true;
    bool left = false;
    for (double t = 0; t < 120.0 && !left; t += kDt) {
      d.tick();
      left = d.phase() != phase;
      if (phase == HandoverPhase::kRetreat && t > 1.0) d.in.arm_at_ready = true;
    }
    if (phase == HandoverPhase::kIdle) {
      EXPECT_FALSE(left) << "idle waits for someone";
      d.in.person_distance = 2.0;
      d.tick();
      left = d.phase() != phase;
    }
    EXPECT_TRUE(left) << to_string(phase) << " was never left";
    visited.insert(d.phase());
  }
  EXPECT_EQ(visited.size(), static_cast<std::size_t>(kHandoverPhaseCount));
}

TEST(Behavior, TimeoutsAndFailuresRecover) {
  {  // nobody reaches out
    Driver d;
    drive_to(d, HandoverPhase::kBaseReach);
    ASSERT_TRUE(d.until(HandoverPhase::kIdle, d.params.onset_timeout + 1.0));
    EXPECT_EQ(d.behavior.transitions().back().cause, TransitionCause::kTimeout);
  }
  {  // the reach stops on a collision: the arm is out, it retreats
    Driver d;
    approach_and_reach(d);
    d.in.reach_failed = true;
    d.in.reach_reason = "collision_stop: torso_upper - right_forearm";
    d.tick();
    EXPECT_EQ(d.phase(), HandoverPhase::kRetreat);
    EXPECT_EQ(d.behavior.transitions().back().detail, d.in.reach_reason);
  }
  {  // the person never comes close enough
    Driver d;
    approach_and_reach(d);
    ASSERT_TRUE(d.until(HandoverPhase::kRetreat, d.params.reach_timeout + 1.0));
    EXPECT_EQ(d.behavior.transitions().back().cause, TransitionCause::kTimeout);
  }
  {  // a transfer that never completes
    Driver d;
    drive_to(d, HandoverPhase::kTransfer);
    ASSERT_TRUE(d.until(HandoverPhase::kRetreat, d.params.transfer_timeout + 1.0));
  }
  {  // the retreat cannot be planned: held (stuck) until the operator retries
    Driver d;
    drive_to(d, HandoverPhase::kHeld);
    EXPECT_TRUE(d.last.hold);
    d.in.operator_start = true;
    d.tick();
    EXPECT_EQ(d.phase(), HandoverPhase::kRetreat);
    EXPECT_TRUE(d.last.start_retreat);
  }
  {  // the person walks away during the approach
    Driver d;
    drive_to(d, HandoverPhase::kApproach);
    d.in.person_distance.reset();
    ASSERT_TRUE(d.until(HandoverPhase::kIdle, d.params.lost_timeout + 0.5));
    EXPECT_EQ(d.behavior.transitions().back().cause, TransitionCause::kPersonLeft);
  }
}

TEST(Behavior, AGiveThatTimedOutRetreatsWatchingTheWristOnly) {
  Driver d;
  d.in.robot_carries = true;
  approach_and_reach(d);
  EXPECT_TRUE(d.last.monitor);
  EXPECT_FALSE(d.last.wrist_only);  // during the reach every trigger counts
  ASSERT_TRUE(d.until(HandoverPhase::kRetreat, d.params.reach_timeout + 1.0));
  // still carrying: a person who took hold meanwhile is let go of, by the wrist's triggers only
  EXPECT_TRUE(d.last.monitor);
  EXPECT_TRUE(d.last.wrist_only);
  d.in.robot_carries = false;  // the hand opened: the person has it
  d.tick();
  EXPECT_FALSE(d.last.monitor);
  EXPECT_FALSE(d.last.wrist_only);
  // a receive that timed out retreats empty: nothing to watch
  Driver r;
  approach_and_reach(r);
  ASSERT_TRUE(r.until(HandoverPhase::kRetreat, r.params.reach_timeout + 1.0));
  EXPECT_FALSE(r.last.monitor);
}

TEST(Behavior, TheRetreatTimeoutCountsFromThePlannedEnd) {
  // a long retreat (8 s planned) is not stuck before its planned end plus the timeout
  Driver d;
  drive_to(d, HandoverPhase::kRetreat);
  d.in.retreat_planned = true;
  d.in.retreat_duration = 8.0;
  const Seconds entered = d.behavior.phase_since();
  while (d.in.now - entered < 8.0 + d.params.retreat_timeout - 0.05) {
    d.tick();
    ASSERT_EQ(d.phase(), HandoverPhase::kRetreat) << "at " << d.in.now - entered << " s";
  }
  ASSERT_TRUE(d.until(HandoverPhase::kHeld, 0.2));
  EXPECT_EQ(d.behavior.transitions().back().cause, TransitionCause::kTimeout);
}

TEST(Behavior, TurnsTheTorsoTowardsThePersonWithinItsLimits) {
  Driver d;
  d.in.person_distance = 2.0;
  d.in.person_bearing = 1.4;  // far to the side
  d.in.face_height = 1.2;     // a short person
  int commands = 0;
  for (int i = 0; i < 100; ++i) {
    d.tick();
    if (d.last.torso_yaw) {
      ++commands;
      EXPECT_NEAR(*d.last.torso_yaw, d.params.torso_yaw_limit, 1e-12);
      ASSERT_TRUE(d.last.torso_pitch);
      EXPECT_GT(*d.last.torso_pitch, 0.0) << "tilts down (positive pitch) to a lower face";
      EXPECT_LE(*d.last.torso_pitch, d.params.torso_pitch_max);
    }
  }
  EXPECT_NEAR(commands, static_cast<int>(1.0 * d.params.torso_rate), 1) << "at torso_rate for one second";
  d.in.person_engaged = true;
  d.tick();
  ASSERT_EQ(d.phase(), HandoverPhase::kBaseReach);
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(d.tick().torso_yaw) << "the torso stays still while the arm reaches";
}

TEST(Behavior, GazePhaseFollowsTheHandover) {
  Driver d;
  EXPECT_EQ(d.tick().gaze_phase, GazePhase::kIdle);
  drive_to(d, HandoverPhase::kApproach);
  EXPECT_EQ(d.last.gaze_phase, GazePhase::kApproach);
  d.in.person_distance = 1.0;
  d.in.person_engaged = true;
  d.until(HandoverPhase::kBaseReach, 0.1);
  EXPECT_EQ(d.last.gaze_phase, GazePhase::kReach);
  EXPECT_EQ(d.last.gaze_role, GazeRole::kReceiver);
  d.in.onset = true;
  d.in.reach_adapting = true;
  d.until(HandoverPhase::kAdapt, 0.1);
  EXPECT_EQ(d.last.gaze_phase, GazePhase::kReach) << "Adapt repeats the Base Reach pattern";
  d.in.reach_reached = true;
  d.tick();
  EXPECT_EQ(d.last.gaze_phase, GazePhase::kReachDone);
}

}  // namespace
}  // namespace hs

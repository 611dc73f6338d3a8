// One trial of `evaluate` (app/evaluate.hpp) on the simulator: the same seed gives the same record,
// the phase boundaries come in order, the outcome agrees with where the object ended, a trial
// stops at its time limit; and failure reasons group without their numbers.
#include "../unit/model/model_fixture.hpp"

#include "evaluate.hpp"

#include "hs/sim/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace hs::app {
namespace {

Trial task_trial(const std::string& file, PersonaChoice persona, std::uint64_t seed) {
  Trial t;
  t.scenario = load_scenario(std::filesystem::path(HS_SOURCE_DIR) / "config/scenarios" / file);
  t.scenario.persona = persona;
  t.seed = seed;
  return t;
}

EvaluationRecord run(const Trial& trial, const EvaluateLimits& limits = {}) {
  const Params params;
  return run_evaluation_trial(test::floka(), params, trial,
                              std::filesystem::path(HS_SOURCE_DIR) / params.motion.bt.directory, limits);
}

void expect_same(const EvaluationRecord& a, const EvaluationRecord& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.end, b.end);
  EXPECT_EQ(a.end_time, b.end_time);
  EXPECT_EQ(a.final_holder, b.final_holder);
  EXPECT_EQ(a.trigger, b.trigger);
  EXPECT_EQ(a.trigger_time, b.trigger_time);
  EXPECT_EQ(a.transfers, b.transfers);
  EXPECT_EQ(a.regrasps, b.regrasps);
  EXPECT_EQ(a.reach_start, b.reach_start);
  EXPECT_EQ(a.adapt_entry, b.adapt_entry);
  EXPECT_EQ(a.contact_time, b.contact_time);
  EXPECT_EQ(a.close_time, b.close_time);
  EXPECT_EQ(a.transfer_end, b.transfer_end);
  EXPECT_EQ(a.retreat_end, b.retreat_end);
  const bool both_nan = std::isnan(a.min_palm_distance) && std::isnan(b.min_palm_distance);
  if (!both_nan) {
    EXPECT_EQ(a.min_palm_distance, b.min_palm_distance);
  }
}

TEST(Evaluate, ATrialIsDeterministicAndConsistent) {
  const Trial trial = task_trial("task04_visual_take.yaml", PersonaChoice::kExpert, 12);
  const EvaluationRecord r = run(trial);
  expect_same(r, run(trial));

  EXPECT_TRUE(r.robot_gives) << "the person takes in task 4";
  EXPECT_LE(r.end_time, std::min(trial.scenario.duration, EvaluateLimits{}.max_duration) + 1e-9);
  EXPECT_FALSE(r.reason.empty());
  // the phase boundaries are in order wherever they exist
  const std::vector<std::optional<Seconds>> order = {r.base_reach_entry, r.reach_start, r.reach_end(), r.transfer_end,
                                                     r.retreat_end};
  std::optional<Seconds> before;
  for (const auto& t : order) {
    if (!t) continue;
    if (before) {
      EXPECT_LE(*before, *t + 1e-9);
    }
    before = t;
  }
  if (r.transfer_entry && r.reach_start) {
    EXPECT_LE(*r.reach_start, *r.transfer_entry + 1e-9);
  }
  if (r.in_motion) {
    EXPECT_TRUE(r.trigger.has_value());
  }
  if (r.adapt_entry) {
    ASSERT_TRUE(r.base_reach_entry.has_value());
    EXPECT_LE(*r.base_reach_entry, *r.adapt_entry);
  }
  // the outcome agrees with the object
  switch (r.outcome) {
    case TrialOutcome::kSuccess:
      EXPECT_EQ(r.final_holder, "human");
      EXPECT_TRUE(r.final_phase == HandoverPhase::kIdle || r.final_phase == HandoverPhase::kRetreat);
      EXPECT_FALSE(r.drop_time.has_value());
      break;
    case TrialOutcome::kDrop:
      EXPECT_TRUE(r.drop_time.has_value() || r.final_holder == "floor");
      break;
    case TrialOutcome::kStuck:
      EXPECT_TRUE(r.final_phase == HandoverPhase::kHeld || r.final_phase == HandoverPhase::kStopped ||
                  r.final_holder == "both");
      break;
    case TrialOutcome::kMissed:
      EXPECT_NE(r.final_holder, "human");
      break;
  }
  if (r.outcome == TrialOutcome::kSuccess && r.transfer_end && r.retreat_end) {
    EXPECT_GT(r.reach_s(), 0.0);
    EXPECT_GT(r.transfer_s(), 0.0);
    EXPECT_GT(r.retreat_s(), 0.0);
  }
}

// The reach ends when the hands meet — the person's hand shifted by its grip on the object (the
// object's centre while the person holds it) within 4.5 cm of the robot's handover frame — giving
// and receiving alike, and not later than the transfer's start.
TEST(Evaluate, TheReachEndsWhereTheHandsMeet) {
  for (const char* task : {"task03_visual_give.yaml", "task04_visual_take.yaml"}) {
    const EvaluationRecord r = run(task_trial(task, PersonaChoice::kSemi, 3));
    SCOPED_TRACE(std::string(task) + ": " + r.reason);
    ASSERT_EQ(r.outcome, TrialOutcome::kSuccess);
    EXPECT_TRUE(r.reach_end_by_palm);
    ASSERT_TRUE(r.close_time && r.transfer_entry);
    EXPECT_LE(*r.close_time, *r.transfer_entry);
    EXPECT_LT(r.min_palm_distance, EvaluateLimits{}.close_distance);
    EXPECT_EQ(r.reach_end(), r.close_time);
  }
}

// The in-motion trials of a task over seeds [first, end): every one succeeds, and an in-motion one
// (the transfer began in the base reach, straight from the base trajectory) is force-triggered.
std::vector<EvaluationRecord> in_motion_trials(const char* task, std::uint64_t first, std::uint64_t end) {
  std::vector<EvaluationRecord> out;
  for (std::uint64_t seed = first; seed < end; ++seed) {
    const EvaluationRecord r = run(task_trial(task, PersonaChoice::kSemi, seed));
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + r.reason);
    EXPECT_EQ(r.outcome, TrialOutcome::kSuccess);
    if (!r.in_motion) continue;
    EXPECT_TRUE(r.trigger && *r.trigger == TransitionCause::kForce) << "a push or pull on the moving hand";
    out.push_back(r);
  }
  return out;
}

// The early give (task 7): a person asked to hand over in motion steps in as the robot's hand
// comes and pushes the object into it, and the force trigger comes while the base trajectory still
// runs (the in-motion shortcut) in most trials; every one succeeds. Measured 21 of 30 in `evaluate`.
TEST(Evaluate, TheEarlyGiveIsTakenInMotion) {
  const auto moving = in_motion_trials("task07_early_give.yaml", 100, 106);
  EXPECT_GE(moving.size(), 3u) << "of 6";
  for (const EvaluationRecord& r : moving) {
    ASSERT_TRUE(r.transfer_entry && r.reach_start);
    // (the reach starts when the arm is seen moving, a tick or two after the BT was sent)
    EXPECT_LT(*r.transfer_entry - *r.reach_start, 1.55) << "before the 1.5 s base trajectory is over";
  }
}

// The early take (task 8): asked to take early, the person steps in and goes for the coming object
// (leaning in, the closing of the hand timed to meet it): some takes happen before the robot's base
// trajectory is over: those that pull hard enough for the force-derivative trigger (the thesis: in
// motion needs more force). Measured 8 of 30 in `evaluate`, 6 of the 30 `semi` trials from
// seed 100 (none of the first 12: since the tracker keeps to the taker's hanging hand, the robot
// sees the reach sooner and its base trajectory is over sooner).
TEST(Evaluate, TheEarlyTakeIsSometimesInMotion) {
  const auto moving = in_motion_trials("task08_early_take.yaml", 100, 124);
  EXPECT_GE(moving.size(), 2u) << "of 24";
  for (const EvaluationRecord& r : moving) {
    // the person had hold of the object before the trigger, and the adaption never took over
    ASSERT_TRUE(r.contact_time && r.trigger_time);
    EXPECT_LE(*r.contact_time, *r.trigger_time);
    EXPECT_TRUE(!r.adapt_entry || *r.adapt_entry >= *r.trigger_time);
  }
}

// The base trajectory is fitted to the predicted OTP: receiving reaches end about when the 1.5 s
// base trajectory does (the thesis's fixed BT end and 0.15 rad/s adaption took 2.2-2.3 s).
TEST(Evaluate, AReceivingReachEndsWithItsBaseTrajectory) {
  std::vector<double> reach;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const EvaluationRecord r = run(task_trial("task03_visual_give.yaml", PersonaChoice::kNaive, seed));
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + r.reason);
    ASSERT_EQ(r.outcome, TrialOutcome::kSuccess);
    reach.push_back(r.reach_s());
  }
  std::sort(reach.begin(), reach.end());
  EXPECT_LT(0.5 * (reach[1] + reach[2]), 1.7) << "median of 4";
}

TEST(Evaluate, ATrialStopsAtItsTimeLimit) {
  EvaluateLimits limits;
  limits.max_duration = 2.5;  // the person is still on the way: nothing can have changed hands
  const EvaluationRecord r = run(task_trial("task02_random_take.yaml", PersonaChoice::kNaive, 3), limits);
  EXPECT_EQ(r.end, TrialEnd::kDuration);
  EXPECT_NEAR(r.end_time, 2.5, 0.011);
  EXPECT_NE(r.outcome, TrialOutcome::kSuccess);
  EXPECT_FALSE(r.transfer_end.has_value());
  EXPECT_TRUE(std::isnan(r.retreat_s()));
}

TEST(Evaluate, ReasonsGroupWithoutTheirNumbers) {
  EXPECT_EQ(reason_group("adapt -> retreat: reach_failed (timeout: not within 0.045 m after 6 s (0.0964872 m left))"),
            "adapt -> retreat: reach_failed (timeout: not within # m after # s (# m left))");
  EXPECT_EQ(reason_group("collide (torso_upper - right_upper_arm), joint right_arm_j3 at -1.5e-3 rad"),
            "collide (torso_upper - right_upper_arm), joint right_arm_j3 at # rad");
  EXPECT_EQ(reason_group("released"), "released");
  EXPECT_EQ(reason_group("12"), "#");
  EXPECT_EQ(reason_group(""), "");
}

}  // namespace
}  // namespace hs::app

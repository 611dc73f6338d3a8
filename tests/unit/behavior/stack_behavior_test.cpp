// The behaviour in the whole stack against the simulator: each of the ten evaluation tasks, with a
// fixed person and seed, ends the way the task means it to — the object with the receiver, never
// dropped, the robot back in idle after its retreat — and the operator's emergency stop holds the
// arm and keeps the grasp in the middle of a handover.
#include "../stack_sim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <tuple>

namespace hs {
namespace {

struct TaskRun {
  std::vector<PhaseTransition> transitions;
  ObjectHolder holder = ObjectHolder::kRobot;
  bool robot_gave = false, dropped = false;
  bool free_arm_gesturing = false;  ///< at the end
  int readiness_motions = 0;
  int regrasps = 0;
  Side arm = Side::kRight;
  HandoverPhase phase = HandoverPhase::kIdle;

  bool visited(HandoverPhase from, HandoverPhase to) const {
    return std::any_of(transitions.begin(), transitions.end(),
                       [&](const PhaseTransition& t) { return t.from == from && t.to == to; });
  }
  std::string log() const {
    std::string s;
    for (const auto& t : transitions)
      s += std::to_string(t.t) + " " + std::string(to_string(t.from)) + " -> " + std::string(to_string(t.to)) + " (" +
           std::string(to_string(t.cause)) + (t.detail.empty() ? "" : ": " + t.detail) + ")\n";
    return s;
  }
};

/// Runs `task` until the robot is back in idle after a handover (or `until`); `hook` may press the
/// operator's buttons.
TaskRun run(const std::string& task, PersonaChoice persona, std::uint64_t seed, Seconds until,
            const std::function<OperatorInput(Seconds, const HandoverStack&)>& hook = {},
            Params params = Params{}) {
  test::StackSim sim(task, persona, seed, std::move(params));
  const HandoverStack& stack = sim.stack;
  TaskRun r;
  r.robot_gave = sim.robot_holds();
  while (sim.world.now() < until) {
    sim.tick(hook ? hook(sim.world.now(), stack) : OperatorInput{});
    r.dropped |= sim.dropped();
    const auto& ts = stack.behavior().transitions();
    if (!ts.empty() && ts.back().to == HandoverPhase::kIdle && ts.back().cause == TransitionCause::kAtReady) break;
  }
  r.transitions = stack.behavior().transitions();
  r.holder = sim.world.object().holder;
  r.regrasps = stack.behavior().regrasps();
  r.arm = stack.motion().arm();
  r.phase = stack.behavior().phase();
  r.free_arm_gesturing = stack.gestures().second_arm().has_value();
  r.readiness_motions = stack.gestures().readiness_sent();
  return r;
}

struct TaskCase {
  const char* file;
  PersonaChoice persona;
  std::uint64_t seed;
};

class EveryTask : public ::testing::TestWithParam<TaskCase> {};

TEST_P(EveryTask, EndsWithTheObjectAtTheReceiverAndTheRobotBackInIdle) {
  const TaskCase& c = GetParam();
  const TaskRun r = run(c.file, c.persona, c.seed, 40.0);
  SCOPED_TRACE(r.log());
  EXPECT_FALSE(r.dropped);
  EXPECT_EQ(r.holder, r.robot_gave ? ObjectHolder::kHuman : ObjectHolder::kRobot) << "the receiver has the object";
  EXPECT_EQ(r.phase, HandoverPhase::kIdle);
  EXPECT_TRUE(r.visited(HandoverPhase::kTransfer, HandoverPhase::kRetreat)) << "the transfer completed";
  EXPECT_TRUE(r.visited(HandoverPhase::kRetreat, HandoverPhase::kIdle)) << "the retreat arrived";
}

// One person and seed per task (the ten tasks of HANDOVER.md §11). Not every seed succeeds yet
// (`evaluate` measures the rate; the misses are mostly receiving regrasp loops): these pin a
// whole-chain success for each task.
INSTANTIATE_TEST_SUITE_P(
    Tasks, EveryTask,
    ::testing::Values(TaskCase{"task01_random_give.yaml", PersonaChoice::kNaive, 14},
                      TaskCase{"task02_random_take.yaml", PersonaChoice::kNaive, 2},
                      TaskCase{"task03_visual_give.yaml", PersonaChoice::kSemi, 3},
                      TaskCase{"task04_visual_take.yaml", PersonaChoice::kSemi, 4},
                      TaskCase{"task05_pushing_give.yaml", PersonaChoice::kExpert, 5},
                      TaskCase{"task06_pulling_take.yaml", PersonaChoice::kExpert, 6},
                      TaskCase{"task07_early_give.yaml", PersonaChoice::kExpert, 7},
                      TaskCase{"task08_early_take.yaml", PersonaChoice::kExpert, 8},
                      TaskCase{"task09_regrasp_give.yaml", PersonaChoice::kNaive, 15},
                      TaskCase{"task10_final_random_take.yaml", PersonaChoice::kNaive, 10}),
    [](const ::testing::TestParamInfo<TaskCase>& test) { return std::string(test.param.file).substr(0, 6); });

// The person offers with the right hand, to the robot's left: the left arm receives.
TEST(ArmChoice, ThePersonsRightHandIsReceivedByTheLeftArm) {
  const TaskRun r = run("task03_visual_give.yaml", PersonaChoice::kSemi, 3, 40.0);
  SCOPED_TRACE(r.log());
  EXPECT_EQ(r.arm, Side::kLeft);
  EXPECT_EQ(r.holder, ObjectHolder::kRobot);
}

// The regrasp task: the person pulls the object away as the hand closes, the closing meets
// nothing, the robot adapts again and gets it at the second offer.
TEST(Regrasp, TheRobotAdaptsAgainAfterAnEmptyClosing) {
  const TaskRun r = run("task09_regrasp_give.yaml", PersonaChoice::kNaive, 15, 40.0);
  SCOPED_TRACE(r.log());
  EXPECT_GE(r.regrasps, 1);
  EXPECT_TRUE(r.visited(HandoverPhase::kTransfer, HandoverPhase::kAdapt));
  EXPECT_EQ(r.holder, ObjectHolder::kRobot);
}

// A giver who reached out while walking in holds the hand out, still, by the time the person
// stops: there is no reach onset to see. The prediction stage counts the held-out hand as the
// onset (PredictionStage::presented), with the hand as the OTP, and the robot reaches for it and
// takes the object.
TEST(PresentedHand, AHandHeldOutBeforeTheReachCouldBeSeenCountsAsTheOnset) {
  Params params;
  params.sim.human.reach_while_walking = 1.0;  // every giver reaches while walking in
  int presented_runs = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    bool presented = false, hand_is_otp = false, reached_after = false;
    const TaskRun r = run(
        "task01_random_give.yaml", PersonaChoice::kNaive, seed, 30.0,
        [&](Seconds, const HandoverStack& stack) {
          const PredictionStage& pr = stack.prediction();
          if (pr.presented() && !presented) {
            presented = true;
            const OtpPrediction& o = pr.latest();
            hand_is_otp = !o.reaching && o.integrated_otp && (*o.integrated_otp - o.hand).norm() < 1e-9;
          }
          if (presented && stack.behavior().phase() == HandoverPhase::kBaseReach && stack.motion().reach().active())
            reached_after = true;
          return OperatorInput{};
        },
        params);
    SCOPED_TRACE("seed " + std::to_string(seed) + "\n" + r.log());
    if (!presented) continue;  // this giver was seen reaching after all (an ordinary onset)
    ++presented_runs;
    EXPECT_TRUE(hand_is_otp) << "the held-out hand is the OTP";
    EXPECT_TRUE(reached_after) << "the robot reaches for it";
    EXPECT_EQ(r.holder, ObjectHolder::kRobot);
  }
  EXPECT_GE(presented_runs, 3) << "of the four runs, the held-out hand was presented";
}

// A giver who stands and waits carries the object in front of the hip (18 cm forward, as far to
// the side): that still hand is no offer, the stack waits for the reach. (Taken for one, measured
// as a plain distance from the noisy person track, it sent the arm off to the hip in a third of
// the receives.)
TEST(PresentedHand, AnObjectCarriedAtTheHipIsNoOffer) {
  Params params;
  params.sim.human.reach_while_walking = 0.0;  // nobody reaches while walking in
  int watched = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    test::StackSim sim("task03_visual_give.yaml", seed % 2 ? PersonaChoice::kNaive : PersonaChoice::kSemi, seed, params);
    bool tracked_before_reach = false;
    while (sim.world.now() < 15.0 && sim.world.human().truth().reach_start < 0) {
      sim.tick();
      tracked_before_reach |= sim.stack.prediction().initiated();
      EXPECT_FALSE(sim.stack.prediction().presented())
          << "seed " << seed << " at " << sim.world.now() << " s: the carried object taken for an offer";
      if (sim.stack.prediction().presented()) break;
    }
    watched += tracked_before_reach ? 1 : 0;
  }
  EXPECT_GE(watched, 6) << "the hand was tracked while the person waited";
}

// A person who stops close (0.76 m) holds the object out only about presented_extent in front of
// the body, and the tracked hand wobbles across it. With the hand's out-time reset on every dip
// (tried at stop 28) the 0.6 s never passed, the robot's hand met the object nowhere and after six
// regrasps the person gave up (evaluate, task 5, naive, 1125).
TEST(PresentedHand, AHandHeldOutRightAtTheExtentIsAnOffer) {
  bool presented = false;
  const TaskRun r = run("task05_pushing_give.yaml", PersonaChoice::kNaive, 1125, 30.0,
                        [&](Seconds, const HandoverStack& stack) {
                          presented |= stack.prediction().presented();
                          return OperatorInput{};
                        });
  SCOPED_TRACE(r.log());
  EXPECT_TRUE(presented);
  EXPECT_EQ(r.holder, ObjectHolder::kRobot);
}

// A giver who waits with the object just inside presented_extent and then reaches crosses the
// extent while the hand has not yet moved presented_still (the first fifth of a minimum-jerk reach
// covers 6 % of it): judged where the hand is now, that read as an offer, and the OTP jumped
// 0.3-0.6 m to the hand and back as the reach set off (eval-otp, seed 1, task 3 semi 37; seeds
// 500-, task 5 expert 572). Where the hand rests is judged instead.
TEST(PresentedHand, AHandSettingOffFromJustInsideTheExtentIsNoOffer) {
  const auto offers_as_it_sets_off = [](const char* task, PersonaChoice persona, std::uint64_t seed, bool at_rest) {
    Params params;
    params.prediction.otp.presented_at_rest = at_rest;
    test::StackSim sim(task, persona, seed, params);
    while (sim.world.now() < 15.0) {
      sim.tick();
      const Seconds start = sim.world.human().truth().reach_start;
      if (start >= 0 && sim.world.now() > start + 0.5) return false;
      if (start >= 0 && sim.stack.prediction().presented()) return true;
    }
    return false;
  };
  for (const auto& [task, persona, seed] : {std::tuple{"task03_visual_give.yaml", PersonaChoice::kSemi, 37},
                                            std::tuple{"task05_pushing_give.yaml", PersonaChoice::kExpert, 572}}) {
    EXPECT_FALSE(offers_as_it_sets_off(task, persona, seed, true)) << task << " " << seed;
    // judged where the hand is, it was taken for an offer: the case is still the one it pins
    EXPECT_TRUE(offers_as_it_sets_off(task, persona, seed, false)) << task << " " << seed;
  }
}

// A giver a metre off carries the object 0.20-0.25 m in front of the body before reaching. The
// person track's noise (3 cm, 10 Hz) put one sample 6 cm behind the person as the reach set off:
// judged against that sample, the resting hand was 0.31 m out, an offer, and the OTP jumped 0.5 m
// to the hand for three frames (eval-otp, seed 1, trial 37). Judged against where the person stood
// while the hand rested, it stays 0.24 m out.
TEST(PresentedHand, OneNoisyPersonSampleMakesNoOffer) {
  test::StackSim sim("task03_visual_give.yaml", PersonaChoice::kSemi, 38);
  bool tracked = false;
  while (sim.world.now() < 15.0) {
    sim.tick();
    tracked |= sim.stack.prediction().initiated();
    const Seconds start = sim.world.human().truth().reach_start;
    if (start >= 0 && sim.world.now() > start + 0.5) break;
    ASSERT_FALSE(sim.stack.prediction().presented()) << "at " << sim.world.now() << " s: the carried object taken for an offer";
  }
  EXPECT_TRUE(tracked) << "the hand was tracked before the reach";
  EXPECT_GE(sim.world.human().truth().reach_start, 0.0) << "the giver reached";
}

// A person who reached while walking in and stopped close (0.75 m from the robot) holds the
// object 0.24-0.26 m out, no further than a giver a metre off carries it, but 0.5 m from the
// robot's torso: an offer (presented_near). With presented_extent alone only the person track's
// noise made it one now and then (evaluate, task 1, semi, 1127, which missed once the noise was
// averaged out).
TEST(PresentedHand, AHandHeldStillCloseToTheRobotIsAnOffer) {
  const auto presented_in = [](double near) {
    Params params;
    params.prediction.otp.presented_near = near;
    test::StackSim sim("task01_random_give.yaml", PersonaChoice::kSemi, 1127, params);
    while (sim.world.now() < 8.0) {
      sim.tick();
      if (sim.stack.prediction().presented()) return true;
    }
    return false;
  };
  EXPECT_TRUE(presented_in(Params{}.prediction.otp.presented_near));
  EXPECT_FALSE(presented_in(0.0)) << "without presented_near: the case is still the one it pins";
  const TaskRun r = run("task01_random_give.yaml", PersonaChoice::kSemi, 1127, 30.0);
  SCOPED_TRACE(r.log());
  EXPECT_EQ(r.holder, ObjectHolder::kRobot);
}

// A person who stops short of perception.start_distance (here 1.45 m) may reach as soon as they
// come to a halt. The tracking starts as they slow below start_standing_speed, so it is on when
// they stop. (Waiting for the noisy person track's speed to fall below 0.15 m/s, as until stop 29,
// it came 0.4-1 s after the stop: eval-otp's reaches then had no prediction at their start, 10-25 %
// into the reach.)
TEST(TrackingStart, APersonStoppingShortOfTheStartDistanceIsTrackedAsTheyHalt) {
  const auto in_time = [](double standing_speed) {
    Params params;
    params.sim.human.stop_distance_mean = 1.45;
    params.sim.human.stop_distance_sd = 0.0;
    params.sim.human.reach_while_walking = 0.0;
    params.perception.start_standing_speed = standing_speed;
    int n = 0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      test::StackSim sim("task03_visual_give.yaml", PersonaChoice::kNaive, seed, params);
      // until both happened: the tracking may start while the person slows down
      const auto both = [&] { return sim.stack.perception().started_at() && sim.world.human().truth().stop_time >= 0; };
      while (sim.world.now() < 10.0 && !both()) sim.tick();
      const auto started = sim.stack.perception().started_at();
      const Seconds stop = sim.world.human().truth().stop_time;
      EXPECT_TRUE(started) << "seed " << seed;
      EXPECT_GE(stop, 0) << "seed " << seed << ": the person stopped";
      if (!started) continue;
      EXPECT_GE(*started, stop - 0.5) << "seed " << seed << ": not while walking on";
      if (*started <= stop + 0.3) ++n;
    }
    return n;
  };
  EXPECT_EQ(in_time(Params{}.perception.start_standing_speed), 6) << "the default: within 0.3 s of the halt";
  EXPECT_LE(in_time(0.15), 3) << "waiting for the person to stand";
}

// The gestures in the whole handover: when the robot gives, its free arm presents below the
// object during the reach and is back in its neutral pose at the end; when it receives, the hand
// makes its grab in the air during the reach; the approach ends with the readiness motion.
TEST(Gestures, GivingTheFreeArmPresentsBelowTheObjectAndReturns) {
  bool presenting = false;
  std::optional<Side> free;
  const TaskRun r = run("task02_random_take.yaml", PersonaChoice::kNaive, 2, 40.0,
                        [&](Seconds, const HandoverStack& stack) {
                          if (const auto s = stack.gestures().second_arm()) {
                            free = s;
                            const SecondArmGesture& g = stack.gestures().second_arm_gesture(*s);
                            if (g.phase() == SecondArmPhase::kPresent) presenting = true;
                          }
                          return OperatorInput{};
                        });
  SCOPED_TRACE(r.log());
  ASSERT_TRUE(free.has_value()) << "the free arm's gesture ran";
  EXPECT_EQ(*free, other(r.arm));
  EXPECT_TRUE(presenting) << "C_low: the free hand heads below the object";
  // and gets there: 5 cm closer than it began, in most runs (in some the free arm is held back by
  // its clearance from the torso while the handing arm passes; noted in issue 9)
  int closer = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    double best = 1e9, start = -1;
    run("task02_random_take.yaml", PersonaChoice::kNaive, seed, 40.0, [&](Seconds, const HandoverStack& stack) {
      if (const auto s = stack.gestures().second_arm()) {
        const SecondArmGesture& g = stack.gestures().second_arm_gesture(*s);
        if (g.phase() == SecondArmPhase::kPresent) {
          if (start < 0) start = g.error();
          best = std::min(best, g.error());
        }
      }
      return OperatorInput{};
    });
    closer += start > 0 && best < start - 0.05;
  }
  EXPECT_GE(closer, 6) << "of 10 runs";
  EXPECT_EQ(r.holder, ObjectHolder::kHuman);
  EXPECT_EQ(r.phase, HandoverPhase::kIdle);
  EXPECT_FALSE(r.free_arm_gesturing) << "back in neutral at the end";
  EXPECT_GE(r.readiness_motions, 1) << "the approach ended with the readiness motion";
}

TEST(Gestures, ReceivingTheHandGrabsInTheAirDuringTheReach) {
  int grabs_before_transfer = 0;
  const TaskRun r = run("task03_visual_give.yaml", PersonaChoice::kSemi, 3, 40.0,
                        [&](Seconds, const HandoverStack& stack) {
                          if (stack.behavior().phase() != HandoverPhase::kTransfer)
                            grabs_before_transfer = std::max(grabs_before_transfer, stack.gestures().grabbing().grabs_done());
                          return OperatorInput{};
                        });
  SCOPED_TRACE(r.log());
  EXPECT_GE(grabs_before_transfer, 1);
  EXPECT_EQ(r.holder, ObjectHolder::kRobot) << "and still took the object";
}

// The operator stops the robot while it holds the object out to the person: the arm holds, the
// grasp stays, and after the release the handover is abandoned with the arm brought back.
TEST(EmergencyStop, HoldsTheArmAndKeepsTheGrasp) {
  const RobotModel& model = test::floka();
  std::optional<Seconds> stopped_at;
  VecX q_stop;
  double max_motion = 0;
  const auto hook = [&](Seconds now, const HandoverStack& stack) {
    OperatorInput op;
    const VecX& q = stack.perception().scene_builder().joint_positions();
    if (!stopped_at && stack.behavior().phase() == HandoverPhase::kAdapt) {
      op.emergency_stop = true;
      stopped_at = now;
    } else if (stopped_at && now < *stopped_at + 3.0) {
      // the arm holds: the controllers keep their setpoints; once the compliant joints caught up
      // with them (0.5 s) nothing moves any more
      const FrameNames frames;  // the default frame names
      const KinematicChain arm = model.chain(frames.torso_upper, handover_frame(frames, Side::kRight));
      if (now < *stopped_at + 0.5) q_stop = q;
      else max_motion = std::max(max_motion, (arm.extract(q) - arm.extract(q_stop)).cwiseAbs().maxCoeff());
    } else if (stopped_at && now < *stopped_at + 3.02) {
      op.release = true;
    }
    return op;
  };
  // (seed 4: a taker who pulls once the arm is out; seed 2 is an early taker, taking it in motion)
  const TaskRun r = run("task02_random_take.yaml", PersonaChoice::kNaive, 4, 30.0, hook);
  SCOPED_TRACE(r.log());
  ASSERT_TRUE(stopped_at.has_value()) << "the robot adapted";
  EXPECT_TRUE(r.visited(HandoverPhase::kAdapt, HandoverPhase::kStopped));
  EXPECT_LT(max_motion, 0.01) << "the arm held";
  EXPECT_FALSE(r.dropped) << "the grasp stayed";
  EXPECT_TRUE(r.visited(HandoverPhase::kStopped, HandoverPhase::kRetreat)) << "released: the arm comes back";
}

}  // namespace
}  // namespace hs

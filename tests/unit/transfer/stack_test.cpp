// The transfer in the whole stack (with the behaviour) against the simulator: a person taking the object gets
// it (no drop), and a closing that meets no object takes the regrasp path.
#include "../stack_sim.hpp"

#include <gtest/gtest.h>

namespace hs {
namespace {

struct StackRun {
  std::vector<TransferTrigger> triggers;
  int regrasps = 0, opens = 0, closes = 0;
  bool dropped = false;
  ObjectHolder holder = ObjectHolder::kRobot;
};

StackRun run(const std::string& task, PersonaChoice persona, std::uint64_t seed, Seconds until,
             std::optional<BehaviorInitiative> initiative = std::nullopt) {
  test::StackSim sim(task, persona, seed, Params{}, initiative);
  const HandoverStack& stack = sim.stack;
  StackRun r;
  while (sim.world.now() < until) {
    const Commands c = sim.tick();
    for (const auto& h : c.hands) (h.action == HandCommand::Action::kOpen ? r.opens : r.closes) += 1;
    r.dropped |= sim.world.object().holder == ObjectHolder::kFalling;
  }
  r.triggers = stack.transfer().logic().triggers();
  r.regrasps = stack.transfer().logic().regrasps();
  r.holder = sim.world.object().holder;
  return r;
}

TEST(TransferInTheStack, APersonTakingTheObjectGetsItWithoutADrop) {
  const StackRun r = run("task08_early_take.yaml", PersonaChoice::kNaive, 44, 9.0);
  ASSERT_FALSE(r.triggers.empty()) << "the transfer was triggered";
  EXPECT_EQ(r.opens, 1) << "the giving robot opened once";
  EXPECT_FALSE(r.dropped);
  EXPECT_EQ(r.holder, ObjectHolder::kHuman) << "the person has the object";
}

// The robot reaches out (its hand in the camera's view, the object in it) while the person still
// stands with the hands down: the tracker works on the self-filtered cloud, so the visual trigger
// never sees the robot's own hand near the handover frame.
TEST(TransferInTheStack, TheVisualTriggerIgnoresTheRobotsOwnHand) {
  int checked = 0;
  for (const std::uint64_t seed : {4u, 7u, 9u, 11u, 13u}) {
    // the robot reaches out first
    test::StackSim sim("task02_random_take.yaml", PersonaChoice::kNaive, seed, Params{}, BehaviorInitiative::kRobot);
    const HandoverStack& stack = sim.stack;
    bool reached_out = false;
    int tracked_updates = 0;
    while (sim.world.now() < 12.0) {
      const HumanTruth& truth = sim.world.human().truth();
      if (truth.reach_start >= 0 && sim.world.now() > truth.reach_start) break;  // the person starts to reach
      sim.tick();
      reached_out |= stack.motion().reach().active();
      if (stack.transfer().visual().distance()) ++tracked_updates;
    }
    // only seeds where the robot reached out and the tracker ran before the person reached count
    if (!reached_out || tracked_updates == 0) continue;
    ++checked;
    EXPECT_FALSE(stack.transfer().visual().triggered_at()) << "seed " << seed;
    EXPECT_FALSE(stack.transfer().visual().distance() && *stack.transfer().visual().distance() < 0.04)
        << "seed " << seed << ": the tracked hand is the person's, not the robot's";
  }
  EXPECT_GE(checked, 2) << "the robot reached out before the person in some of the seeds";
}

TEST(TransferInTheStack, AClosingThatMeetsNoObjectTakesTheRegraspPath) {
  // the person pulls the object away as the (left) hand closes, then offers it elsewhere
  const StackRun r = run("task09_regrasp_give.yaml", PersonaChoice::kNaive, 15, 20.0);
  ASSERT_GE(r.regrasps, 1);
  EXPECT_GE(r.closes, 1);
  EXPECT_GE(r.opens, r.regrasps) << "the hand reopens after every empty closing";
  EXPECT_GE(r.triggers.size(), static_cast<std::size_t>(r.regrasps)) << "each new closing had its own trigger";
}

}  // namespace
}  // namespace hs

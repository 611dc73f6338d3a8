// The whole stack in closed loop with the simulator, for the tests that run a task: the world
// advances 10 ms, the stack steps on its sensors (and on the object the robot holds), the world
// receives the commands.
#pragma once

#include "model/model_fixture.hpp"

#include "hs/sim/scenario.hpp"
#include "hs/sim/world.hpp"
#include "hs/stack/handover_stack.hpp"

#include <optional>
#include <string>

namespace hs::test {

struct StackSim {
  /// `task`: a file of config/scenarios; the initiative is the task's unless `initiative` is given.
  StackSim(const std::string& task, PersonaChoice persona, std::uint64_t seed, Params p = {},
           std::optional<BehaviorInitiative> initiative = std::nullopt)
      : scenario(scenario_of(task, persona)),
        params(with_initiative(std::move(p), scenario, initiative)),
        world(floka(), params, scenario, seed),
        stack(floka(), params, std::filesystem::path(HS_SOURCE_DIR) / params.motion.bt.directory) {}
  StackSim(const StackSim&) = delete;
  StackSim& operator=(const StackSim&) = delete;

  /// One tick; returns the commands the stack sent.
  Commands tick(const OperatorInput& op = {}) {
    const SensorBatch b = world.advance(world.now() + 0.01);
    std::optional<Iso3> carried;
    if (robot_holds()) carried = world.object().pose;
    Commands c = stack.step(world.now(), b, carried, op);
    if (!c.empty()) world.send(c);
    return c;
  }
  bool robot_holds() const {
    return world.object().holder == ObjectHolder::kRobot || world.object().holder == ObjectHolder::kBoth;
  }
  bool dropped() const {
    return world.object().holder == ObjectHolder::kFalling || world.object().holder == ObjectHolder::kFloor;
  }

  Scenario scenario;  // (before params: the initiative comes from it)
  Params params;
  SimWorld world;
  HandoverStack stack;

 private:
  static Scenario scenario_of(const std::string& task, PersonaChoice persona) {
    Scenario s = load_scenario(std::filesystem::path(HS_SOURCE_DIR) / "config/scenarios" / task);
    s.persona = persona;
    return s;
  }
  static Params with_initiative(Params p, const Scenario& s, std::optional<BehaviorInitiative> initiative) {
    p.behavior.initiative = initiative.value_or(behavior_initiative(s.initiative));
    return p;
  }
};

}  // namespace hs::test

#include "sim_fixture.hpp"

#include "hs/params/yaml.hpp"

#include <gtest/gtest.h>

namespace hs {
namespace {

TEST(Scenario, TheTenTasksLoadInOrder) {
  const auto files = task_scenarios(std::filesystem::path(HS_SOURCE_DIR) / "config/scenarios");
  ASSERT_EQ(files.size(), 10u);
  const char* names[] = {"random_give", "random_take", "visual_give", "visual_take", "pushing_give",
                         "pulling_take", "early_give", "early_take", "regrasp_give", "final_random_take"};
  for (int i = 0; i < 10; ++i) {
    const Scenario s = load_scenario(files[static_cast<std::size_t>(i)]);
    EXPECT_EQ(s.task, i + 1);
    EXPECT_EQ(s.name, names[i]);
    EXPECT_FALSE(s.description.empty());
    // odd tasks: the person gives; even: the robot gives, and task 9 gives
    EXPECT_EQ(s.giver, (i + 1) % 2 == 1 ? Giver::kHuman : Giver::kRobot) << s.name;
  }
}

std::string problem_of(const std::string& text) {
  const ScenarioSchema schema;
  Scenario s;
  try {
    apply_yaml(text, "bad.yaml", schema, s, "scenario field");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Scenario, MistakesFailWithFileLineAndTheExpectedForm) {
  EXPECT_EQ(problem_of("task: 3\npersona: guru\n"), "bad.yaml:2:10: persona: expected one of: naive semi expert mix, got 'guru'");
  EXPECT_EQ(problem_of("task: 3\nstart_distanse: 2\n"),
            "bad.yaml:2:1: unknown scenario field 'start_distanse' (did you mean start_distance?)");
  EXPECT_EQ(problem_of("start_distance: 0.2\n"),
            "bad.yaml:1:17: start_distance out of range: expected a number in [1, 8] (m), got '0.2'");
  EXPECT_EQ(problem_of("task: 2.5\n"), "bad.yaml:1:7: task: expected an integer in [0, 10], got '2.5'");
  EXPECT_NE(problem_of("giver: [human\n").find("broken YAML"), std::string::npos);
}

}  // namespace
}  // namespace hs

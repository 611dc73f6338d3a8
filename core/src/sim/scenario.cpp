#include "hs/sim/scenario.hpp"

#include "hs/params/yaml.hpp"

#include <algorithm>

namespace hs {

Scenario load_scenario(const std::filesystem::path& file) {
  const ScenarioSchema schema;
  return load_yaml_file(file, schema, Scenario{}, "scenario field");
}

std::vector<std::filesystem::path> task_scenarios(const std::filesystem::path& scenario_dir) {
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::is_directory(scenario_dir))
    throw InputError({scenario_dir.string()}, "scenario folder not found");
  for (const auto& entry : std::filesystem::directory_iterator(scenario_dir)) {
    const auto name = entry.path().filename().string();
    if (entry.is_regular_file() && name.starts_with("task") && name.ends_with(".yaml")) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace hs
